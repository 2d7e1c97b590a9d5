"""The adaptive washout's batch form: B :class:`AdaptiveWashout` cases stepped together,
one frame for all of them as arrays (its registry entry, ``WASHOUTS["adaptive"].batch``).

The frame is the per-case code itself: :class:`AdaptiveWashout` is written once over
"numbers" (its four channels' :class:`~cueing.washout.adaptive._Channel` and the frame of
:class:`~cueing.washout.adaptive._Frame`), and here every number is a (B,) row, one value
per case: the states ``x``, ``x'``, their sensitivities, ``th_q``, ``th_k``, ``sigma``; the
gains ``p``, ``q``, ``k`` (each case adapts its own, Parrish et al. 1975); and every
parameter (``d``, ``e``, the weights, the gains' floors, ceilings and rates, the recovery
``lambda``, the exact discretisation ``Phi``, ``Gamma``, ``exp(-c dt)``).  Only the
branches that depend on a value are written again, elementwise (:class:`_BatchChannel`):

* the projected gain step and its recovery ``clip(clip(g - dt G dJ/dg) + dt lambda
  (g_0 - g))`` to ``[low, high]`` (:func:`_gain_update`);
* the tilt rate's limit and the hold at the largest tilt (:meth:`_BatchChannel._tilt`);
* the saturated tilt: its sensitivity held, ``d th_k' / dk = 0``, and the angle moved at
  the limited rate (:meth:`_BatchChannel._tilt_drate`, :meth:`_BatchChannel._advance_tilt`).

Each operation is the per-case one in its order, so the batch equals B separate
:meth:`AdaptiveWashout.step` calls to the last bit (``tests/test_washout_batch.py`` checks
1e-12 on whole loop runs).  As in the per-case washout the feedback is accepted and unused
(``docs/washout.md``, Feedback).  Shapes: cues ``f``, ``w`` (B, 3), the feedback (B, 6) or
None, poses (B, 6).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from .adaptive import AdaptiveWashout, _Channel, _Frame

__all__ = ["AdaptiveBatch"]


def _row(values):
    """One value per case as a (B,) float row."""
    return np.array(values, dtype=float)


def _rows(objects, names):
    """The attributes ``names`` of B objects (parameter models) as (B,) rows."""
    return SimpleNamespace(**{n: _row([getattr(o, n) for o in objects]) for n in names})


def _gain_update(g, spec, grad, recovery, dt):
    """:func:`cueing.washout.adaptive._gain_update` over (B,) rows: the projected
    steepest-descent step, then the recovery, each clipped to ``[low, high]``."""
    step = np.minimum(np.maximum(g - dt * spec.rate * grad, spec.low), spec.high)
    return np.minimum(np.maximum(step + dt * recovery * (spec.initial - g), spec.low),
                      spec.high)


class _BatchChannel(_Channel):
    """One channel of B cases: the per-case :class:`_Channel` with (B,) rows for its
    numbers (the module docstring), built from B per-case channels of one kind."""

    _update = staticmethod(_gain_update)

    def __init__(self, channels):
        chs = list(channels)
        c0 = chs[0]
        self.dt, self.sign, self.g = c0.dt, c0.sign, c0.g      # one per batch and channel
        self.rec = _row([c.rec for c in chs])
        self.tr = None if c0.tr is None else _rows([c.tr for c in chs], ("d", "e", "W_v", "W_x"))
        self.rot = None if c0.rot is None else _rows(
            [c.rot for c in chs], ("c", "W_theta", "W_a")
            + (("tilt_rate_limit", "tilt_max_angle") if c0.sign else ()))
        self.specs = [_rows([c.specs[j] for c in chs], ("initial", "low", "high", "rate"))
                      for j in range(len(c0.specs))]
        if c0.tr is not None:
            self.Phi = [[_row([c.Phi[i][j] for c in chs]) for j in range(2)] for i in range(2)]
            self.Gam = [_row([c.Gam[i] for c in chs]) for i in range(2)]
        if c0.rot is not None:
            self.a, self.b = _row([c.a for c in chs]), _row([c.b for c in chs])
        self.load(chs)

    def load(self, channels):
        """Read the B per-case channels' states (each after its washout's reset)."""
        chs = list(channels)
        for name in ("gains", "x", "s", "sig", "grad"):
            setattr(self, name, [_row(v) for v in zip(*(getattr(c, name) for c in chs))])
        for name in ("th_q", "th_k", "tilt_rate", "_tilt_r", "J"):
            setattr(self, name, _row([getattr(c, name) for c in chs]))
        self._sat = np.array([c._sat for c in chs], dtype=bool)

    def park(self, mask):
        """Cases ``mask`` (bool (B,)) at rest: states 0, gains at their initial values."""
        def rest(v, to=0.0):
            return np.where(mask, to, v)
        self.gains = [rest(g, spec.initial) for g, spec in zip(self.gains, self.specs)]
        self.x, self.s, self.sig = ([rest(v) for v in vs] for vs in (self.x, self.s, self.sig))
        self.th_q, self.th_k = rest(self.th_q), rest(self.th_k)
        self.tilt_rate, self._tilt_r = rest(self.tilt_rate), rest(self._tilt_r)
        self._sat = np.where(mask, False, self._sat)

    def _tilt(self, f):
        """:meth:`_Channel._tilt` elementwise: ``(th_k', saturated)``, (B,) each."""
        if not self.sign:
            return 0.0, False
        rot, th_k = self.rot, self.th_k
        u = self.sign * self.gains[-1] * f - rot.c * th_k
        r = np.minimum(np.maximum(u, -rot.tilt_rate_limit), rot.tilt_rate_limit)
        r = np.where((np.abs(th_k) >= rot.tilt_max_angle) & (r * th_k > 0.0), 0.0, r)
        return r, r != u

    def _tilt_drate(self, f):
        """:meth:`_Channel._tilt_drate` elementwise (0 where the tilt saturates)."""
        return np.where(self._sat, 0.0, self.sign * f - self.rot.c * self.sig[1])

    def _advance_tilt(self, f, k):
        """:meth:`_Channel._advance_tilt` elementwise: where saturated, the angle moves at
        the limited rate and its sensitivity holds; elsewhere the exact ZOH."""
        a, b, lim, sat = self.a, self.b, self.rot.tilt_max_angle, self._sat
        self.tilt_rate = self._tilt_r
        th_k = np.where(sat, self.th_k + self.tilt_rate * self.dt,
                        a * self.th_k + b * self.sign * k * f)
        self.sig[1] = np.where(sat, self.sig[1], a * self.sig[1] + b * self.sign * f)
        self.th_k = np.minimum(np.maximum(th_k, -lim), lim)


class AdaptiveBatch(_Frame):
    """B :class:`AdaptiveWashout` cases stepped as arrays (the module docstring).

    Parameters
    ----------
    washouts : sequence of AdaptiveWashout
        Each already reset at its trim; parameters may differ from case to case, ``dt``
        may not.
    """

    signals = AdaptiveWashout.signals

    def __init__(self, washouts):
        ws = list(washouts)
        self.B, self.dt = len(ws), ws[0].dt
        self.channels = {name: _BatchChannel([w.channels[name] for w in ws])
                         for name in ws[0].channels}
        self.load(ws)

    def load(self, washouts):
        """Read the per-case states (after each case's :meth:`AdaptiveWashout.reset`)."""
        ws = list(washouts)
        for name, ch in self.channels.items():
            ch.load([w.channels[name] for w in ws])
        self._f0 = _row([w._f0 for w in ws]).T                           # (3, B)
        self._w0 = _row([w._w0 for w in ws]).T
        self._rate_prev = list(_row([w._rate_prev for w in ws]).T)      # 3 rows (B,)
        self.tilt_rate = list(_row([w.tilt_rate for w in ws]).T)        # 2 rows (B,)

    def frame_signals(self):
        """The declared :attr:`signals` of the last step, (B, 10): the gains after it in
        the order of ``signals["gain"]`` (8), then the tilt rates theta', phi' (rad/s)."""
        return np.stack(self.gains + list(self.tilt_rate), axis=1)

    def park(self, mask):
        """Put failed cases (bool (B,)) at rest, so their rows stay finite and harmless."""
        for ch in self.channels.values():
            ch.park(mask)
        self._rate_prev = [np.where(mask, 0.0, r) for r in self._rate_prev]
        self.tilt_rate = [np.where(mask, 0.0, r) for r in self.tilt_rate]

    def step(self, f, w, feedback=None):
        """One frame for all cases: specific forces ``f`` (B, 3) m/s^2 and angular
        velocities ``w`` (B, 3) rad/s at the pilot station -> the commanded pose excursions
        ``[x, y, z, psi, theta, phi]`` (B, 6), m and rad.  ``feedback`` (B, 6) is accepted
        and unused, as in :meth:`AdaptiveWashout.step`."""
        pose, _, _ = self._advance(np.asarray(f, dtype=float).T, np.asarray(w, dtype=float).T)
        return np.stack(np.broadcast_arrays(*pose), axis=1)
