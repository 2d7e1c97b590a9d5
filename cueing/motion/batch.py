"""The Figure 6 loop for B cases at once: one frame of every case as one pass of arrays.

``BatchLoop(loops).run(t, F, W)`` takes B :class:`~cueing.motion.loop.Figure6Loop` s of
the same structure (one washout type with a batched form, one platform geometry, the
real-time inverse with one iteration count and predictor, noise-free sensors, feedback
on or off for all) and B cue histories of one length, and returns B
:class:`~cueing.motion.loop.LoopRecord` s equal to what each loop's own :meth:`run` gives
(to rounding: ``tests/test_batch.py`` checks 1e-12).  Each loop is first started by its
own code (trim, limiter, servo, inverse), so a case whose start fails raises there, as
alone; a case whose frame fails is recorded (``error``, ``completed``) and parked while
the others go on.  The kinematics (eq. 3, eq. 10) are the vectorized forms of
:mod:`cueing.platform.kinematics`.  The poses of limited lengths, which the per-case
loop solves in their own frame, are solved one Newton step per frame inside the next
frames' inverse step (:mod:`cueing.motion.batch_poses`) and written into the record when
done; a solve that fails stops its case at its own frame, as alone.
:func:`batch_reason` says why loops cannot batch.
"""

from __future__ import annotations

import mmap
import time

import numpy as np

from ..constants import G
from ..platform.batch import converge_batch, leg_lengths_batch
from ..platform.inverse import _max_steps
from ..washout.registry import batch_reason as washout_reason
from ..washout.registry import batch_washouts
from .batch_blocks import BatchInverse, BatchLimiter, BatchServo, BatchServoRate
from .batch_poses import PendingPoses
from .loop import LoopRecord, limited_pose_error

__all__ = ["BatchLoop", "batch_reason"]

_REST = np.array([0.0, 0.0, -G])          # the cues a parked case is given (at rest)
_CHUNK = 64                               # frames of cues made contiguous at a time
_POPULATE = getattr(mmap, "MAP_POPULATE", None)


def _record_table(shape):
    """An uninitialised float table (n, B, width) for the whole batch record.

    It is large (about 1 GB for 1000 cases of 3600 frames), and every byte of it is
    written.  Where Linux offers ``MAP_POPULATE`` the table is mapped with its pages
    faulted in by one call instead of page by page as the frames first touch them: on the
    reference machine (a virtual machine, where fresh memory is dear) that measured 0.3-0.4
    us per case-frame faster in interleaved ``cueing bench sweep`` runs (``docs/sweeps.md``).
    Elsewhere, and for small tables, np.empty.
    """
    nbytes = int(np.prod(shape)) * 8
    if _POPULATE is None or nbytes < (16 << 20):
        return np.empty(shape)
    buf = mmap.mmap(-1, nbytes, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS | _POPULATE)
    return np.frombuffer(buf, dtype=float).reshape(shape)


def _same_geometry(a, b) -> bool:
    return a is b or (np.array_equal(a.upper_points, b.upper_points)
                      and np.array_equal(a.lower_points, b.lower_points)
                      and np.array_equal(a.neutral_pose, b.neutral_pose)
                      and np.array_equal(a.length_limits, b.length_limits))


def batch_reason(loops) -> str | None:
    """Why these Figure 6 loops cannot run as one batch (None: they can)."""
    first = loops[0]
    if any(not _same_geometry(first.platform, lp.platform) for lp in loops):
        return "different platforms"
    if any(lp.inverse is None for lp in loops):
        return "a converged inverse (inverse.converged) has no batched form"
    if len({(lp.inverse.iterations, lp.inverse.predictor) for lp in loops}) != 1:
        return "different inverse iterations or predictors"
    if any(lp.sensors is not None and lp.sensors.noise_std > 0 for lp in loops):
        return "sensor noise (each case draws its own random stream)"
    if len({lp.servo is None for lp in loops}) != 1 or len({lp.feedback for lp in loops}) != 1:
        return "ideal and modelled servos, or feedback on and off, mixed"
    return washout_reason([lp.washout for lp in loops])


class BatchLoop:
    """B Figure 6 loops stepped together (see the module docstring).

    Parameters
    ----------
    loops : sequence of Figure6Loop
        Of one structure (:func:`batch_reason` is None); they are started by :meth:`run`
        and hold each case's limiter interventions afterwards.
    """

    def __init__(self, loops):
        self.loops = list(loops)
        reason = batch_reason(self.loops)
        if reason is not None:
            raise ValueError(f"these loops cannot run as one batch: {reason}")
        first = self.loops[0]
        self.platform = first.platform
        self.feedback = first.feedback
        self.B = len(self.loops)
        self._bounds = _max_steps(self.platform)

    def _start(self, F, W):
        """Start every loop with its own code; the batch blocks then read their states."""
        for b, lp in enumerate(self.loops):
            lp._start(F[b, 0], W[b, 0])
        lps = self.loops
        self.washout = batch_washouts([lp.washout for lp in lps])
        self.rate = BatchServoRate([lp.servo_rate for lp in lps], [lp._last_cmd for lp in lps])
        self.limiter = BatchLimiter([lp.limiter for lp in lps])
        self.servo = None if lps[0].servo is None else BatchServo([lp.servo for lp in lps])
        self.inverse = BatchInverse([lp.inverse for lp in lps])
        self._quantum = np.array([0.0 if lp.sensors is None else lp.sensors.quantum
                                  for lp in lps])[:, None]
        self._exact_sensors = not (self._quantum > 0).any()
        self._L_act = np.array([lp._L_act for lp in lps], dtype=float)
        self._last_cmd = np.array([lp._last_cmd for lp in lps], dtype=float)
        self._pending = PendingPoses(self.inverse.order, self._bounds)

    def run(self, t, F, W):
        """Run all cases over times t (N,) and cues F, W (B, N, 3); returns B LoopRecords.

        Raises what a case's own start raises (the washout's trim outside the stroke);
        failures inside the run are recorded per case.
        """
        t = np.asarray(t, dtype=float)
        F, W = np.asarray(F, dtype=float), np.asarray(W, dtype=float)
        B, n = self.B, t.size
        if F.shape != (B, n, 3) or W.shape != (B, n, 3):
            raise ValueError(f"F, W: expected shape ({B}, {n}, 3), found {F.shape}, {W.shape}")
        self._start(F, W)
        signals = self.washout.signals
        layout = LoopRecord.allocate(t[:1], signals)
        columns, self._labels = layout.slices, layout.signal_columns
        width = max(sl.stop for sl in columns.values())
        self._signal_start = columns["est"].stop if width > columns["est"].stop else None
        table = _record_table((n, B, width))           # frame-major: case b is table[:, b]
        self._table, self._t, self._command = table, t, columns["cmd"]
        self._k = 0                                    # the frame being stepped
        frame_ns = np.zeros(n, dtype=np.int64)
        self._done = np.full(B, n, dtype=int)          # frames completed per case
        self._errors = {}
        finite = np.isfinite(F).all(2) & np.isfinite(W).all(2)        # (B, N)
        all_finite = finite.all(axis=0)                                # (N,)
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            for k in range(n):
                self._k = k
                t0 = time.perf_counter_ns()
                if k % _CHUNK == 0:                    # cues frame-major, a chunk at a time
                    Fc = np.ascontiguousarray(F[:, k:k + _CHUNK].transpose(1, 0, 2))
                    Wc = np.ascontiguousarray(W[:, k:k + _CHUNK].transpose(1, 0, 2))
                if not all_finite[k]:
                    for b in np.flatnonzero(~finite[:, k] & (self._done == n)):
                        self._fail(b, k, ValueError(f"non-finite aircraft cues at frame {k}"))
                f_k, w_k = Fc[k % _CHUNK], Wc[k % _CHUNK]
                if self._errors:                       # parked cases: the cues of rest
                    dead = (self._done <= k)[:, None]
                    f_k, w_k = np.where(dead, _REST, f_k), np.where(dead, 0.0, w_k)
                self._frame(k, t[k], f_k, w_k, table[k], columns)
                frame_ns[k] = time.perf_counter_ns() - t0
            self._finish_poses()
        return self._records(columns, frame_ns // max(B, 1))

    def _records(self, columns, share):
        """The B LoopRecords, views of the table; frames from a case's failure on are NaN."""
        recs = []
        for b in range(self.B):
            done = int(self._done[b])
            self._table[done:, b] = np.nan
            recs.append(LoopRecord.from_table(self._t.copy(), self._table[:, b], columns,
                                              self._labels, share.copy(), done,
                                              self._errors.get(b)))
        return recs

    def _fail(self, b, k, exc):
        """Case ``b`` failed in frame ``k``: keep frames before it, park it.

        ``k`` may be an earlier frame than the current one (a limited-pose solve ends a
        few frames after its own): the earliest failure stands, and the interventions
        after frame ``k`` are dropped, as the case alone would have stopped there.
        """
        if b in self._errors and self._done[b] <= k:
            return
        parked = b in self._errors
        self._done[b] = k
        self._errors[b] = exc
        self._pending.drop(b, k)
        if k < self._k:
            cut = round(float(self._t[k]), 9)
            for block in (self.loops[b].limiter, self.loops[b].servo_rate):
                ivs = [] if block is None else block.interventions
                ivs[:] = [iv for iv in ivs if iv.t <= cut]
        if parked:
            return
        mask = np.zeros(self.B, dtype=bool)
        mask[b] = True
        neutral = self.platform.neutral_pose
        L0 = self.platform.neutral_lengths
        self.washout.park(mask)
        self.limiter.park(mask, L0)
        self.rate.park(mask, neutral)
        if self.servo is not None:
            self.servo.park(mask, L0[None])
        self.inverse.park(mask, neutral)
        self._L_act[mask] = L0
        self._last_cmd[mask] = neutral

    def _frame(self, k, t, f, w, row, columns):
        """One frame for all cases (:meth:`Figure6Loop._frame` on arrays), written into the
        table rows ``row`` (B, width) by column name."""
        neutral = self.platform.neutral_pose
        L_act = self._L_act if self.servo is None else self.servo.length
        q = self._quantum
        L_meas = L_act if self._exact_sensors else \
            np.where(q > 0, np.round(L_act / np.where(q > 0, q, 1.0)) * q, L_act)
        pose_est, failed, errors, ride = self.inverse.step(L_meas, self._pending.rows())
        for b, exc in errors.items():
            self._fail(b, k, exc)
        if ride is not None:
            self._advance_poses(k, ride)
        est = pose_est - neutral
        pose = self.washout.step(f, w, est if self.feedback else None)
        pose_req = self.rate.step(neutral + pose, t)
        L_req = leg_lengths_batch(*self.platform.frame_arrays, pose_req)          # eq. (3)
        bad = ~np.isfinite(L_req).all(1) & (self._done > k)
        for b in np.flatnonzero(bad):
            self._fail(b, k, ValueError(f"limiter: expected six finite requested lengths (m) "
                                        f"at t = {t:.4f} s, found {L_req[b].tolist()}"))
            L_req[b] = self.platform.neutral_lengths
        L_cmd, limited = self.limiter.step(L_req, t)
        pose_cmd = pose_req.copy()
        if limited.any():                  # solved over the next frames (batch_poses)
            idx = np.flatnonzero(limited)
            self._pending.add(idx, k, L_cmd[idx], self._last_cmd[idx])
            pose_cmd[idx] = self._last_cmd[idx]       # until then: the solve's iterate
        self._last_cmd = pose_cmd
        if self.servo is None:
            self._L_act = L_cmd
        else:
            self.servo.step(L_cmd)
        for name, value in (("req", pose), ("cmd", pose_cmd - neutral), ("cmd_L", L_cmd),
                            ("act_L", L_act), ("meas_L", L_meas), ("est", est)):
            row[:, columns[name]] = value
        if self._signal_start is not None:
            row[:, self._signal_start:] = self.washout.frame_signals()

    def _advance_poses(self, k, ride):
        """Take this frame's Newton step of the limited-pose solves: write the finished
        poses into the record, fail the cases whose solve failed, and give the solves of
        the last frame's commands (the next guesses) their new iterates."""
        done, failed = self._pending.advance(*ride)
        self._write_poses(*done)
        if failed[0].size:
            self._fail_poses(*failed)
        cases, x = self._pending.latest(k - 1)
        self._last_cmd[cases] = x
        last = done[1] == k - 1
        self._last_cmd[done[0][last]] = done[2][last]

    def _write_poses(self, cases, frames, poses):
        """The command column (excursions) of the finished solves."""
        keep = self._done[cases] > frames
        self._table[frames[keep], cases[keep], self._command] = \
            poses[keep] - self.platform.neutral_pose

    def _fail_poses(self, cases, frames, poses, L):
        """Fail the cases whose limited-pose solve failed, at the solve's frame."""
        residual = np.abs(leg_lengths_batch(*self.platform.frame_arrays, poses) - L).max(axis=1)
        for j in range(cases.size):
            self._fail(int(cases[j]), int(frames[j]), limited_pose_error(L[j], residual[j]))

    def _finish_poses(self):
        """After the last frame: converge the solves still in progress (:func:`converge_batch`)."""
        if not len(self._pending):
            return
        cases, frames, L, x = self._pending.take_all()
        pose, residual, converged = converge_batch(*self.platform.frame_arrays, x, L, 1e-12,
                                                   self._bounds)
        self._write_poses(cases[converged], frames[converged], pose[converged])
        for j in np.flatnonzero(~converged):
            self._fail(int(cases[j]), int(frames[j]), limited_pose_error(L[j], residual[j]))
