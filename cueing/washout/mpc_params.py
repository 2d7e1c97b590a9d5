"""Typed, validated parameters of the MPC washout (``washout.type: mpc``).

Every field has a default; pydantic rejects unknown keys, wrong types and values out of
range with the key and the allowed range.  Weights are per second of horizon (the cost
integrates over time, each block weighted by its duration).  See ``docs/mpc.md``.
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["MPCParams", "SOLVERS"]

SOLVERS = ("qpoases", "daqp", "osqp", "ipopt")
"""``qpoases``, ``daqp``, ``osqp``: one real-time-iteration QP per frame (CasADi ``conic``);
``ipopt``: the full nonlinear problem with CasADi Opti (the baseline; not real time)."""

_W = Annotated[float, Field(ge=0.0, le=1e6)]
Vec3 = tuple[_W, _W, _W]
Vec6 = tuple[_W, _W, _W, _W, _W, _W]


class MPCParams(BaseModel):
    """Parameters of :class:`cueing.washout.mpc.MPCWashout` (SI units)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    #: Keys that act only in real time, with why an offline run refuses them when given
    #: (:func:`cueing.runs.build.build_loop`; ``cueing live`` accepts them).
    REALTIME_ONLY: ClassVar[dict[str, str]] = {"deadline_ms": (
        "acts only in real time (cueing live, cueing bench mpc); an offline run never looks "
        "at the clock and counts its budget in iterations (max_iterations)")}

    horizon: float = Field(2.4, ge=0.2, le=10.0, description=(
        "prediction horizon, s (the sum of the block durations)"))
    knots: int = Field(12, ge=2, le=60, description=(
        "number of input blocks over the horizon (move blocking): the first lasts one frame "
        "dt, the others grow geometrically; dimensionless"))
    weight_f: Vec3 = Field((30.0, 30.0, 30.0), description=(
        "weight on the perceived specific-force error (fx, fy, fz), 1/((m/s^2)^2 s); each "
        "value in [0, 1e6]"))
    weight_w: Vec3 = Field((1000.0, 1000.0, 1000.0), description=(
        "weight on the perceived angular-velocity error (p, q, r), 1/((rad/s)^2 s)"))
    weight_cue_f: Vec3 = Field((252.0, 308.0, 42.0), description=(
        "weight on the specific-force error itself (simulator minus aircraft, unfiltered, "
        "at the block midpoints), 1/((m/s^2)^2 s)"))
    weight_cue_w: Vec3 = Field((789.0, 767.0, 1457.0), description=(
        "weight on the angular-velocity error itself (p, q, r), 1/((rad/s)^2 s)"))
    weight_pose: Vec6 = Field((0.3, 0.3, 1.0, 0.3, 0.01, 0.01), description=(
        "washout towards neutral: weight on the excursion [x, y, z, psi, theta, phi], "
        "1/(m^2 s) and 1/(rad^2 s)"))
    weight_velocity: Vec6 = Field((0.3, 0.3, 0.3, 0.3, 0.3, 0.3), description=(
        "weight on the pose rate, 1/((m/s)^2 s) and 1/((rad/s)^2 s)"))
    weight_acceleration: Vec6 = Field((0.01, 0.01, 0.01, 0.01, 0.01, 0.01), description=(
        "effort: weight on the pose acceleration, 1/((m/s^2)^2 s) and 1/((rad/s^2)^2 s)"))
    weight_jerk: Vec6 = Field((1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4), description=(
        "effort rate: weight on the change of acceleration between blocks, per s of the "
        "mean block duration, s/(m/s^2)^2 and s/(rad/s^2)^2"))
    stroke_margin: float = Field(0.03, ge=0.0, le=0.3, description=(
        "distance kept from each end of the actuator stroke in the predictions, m (covers "
        "linearisation error and the motion between grid points)"))
    stroke_margin_far: float = Field(0.03, ge=0.0, le=0.3, description=(
        "extra margin at the end of the horizon, m, growing linearly from 0 at the start: "
        "the far blocks are long and their linearisation the least accurate"))
    rate_margin: float = Field(0.1, ge=0.0, le=0.9, description=(
        "fraction kept below every rate and acceleration limit (Table I and actuators), "
        "dimensionless"))
    solver: Literal["qpoases", "daqp", "osqp", "ipopt"] = Field("daqp", description=(
        "QP solver of the real-time iteration (qpoases, daqp, osqp), or ipopt for the full "
        "nonlinear program (CasADi Opti, the slow baseline)"))
    deadline_ms: float = Field(8.0, gt=0.0, le=1e4, description=(
        "in real time (cueing live, cueing bench mpc) a solve taking longer than this (ms, "
        "the whole step: cues in, command out; a preparation made between frames is not "
        "counted) is discarded and counted as late, and the fallback plan is "
        "executed; offline runs never look at the clock (their records do not depend on "
        "the machine's speed or load) and refuse the key when a run config gives it"))
    reference_decay: Vec6 = Field((0.0, 0.0, 1.0, 2.0, 2.0, 0.0), description=(
        "rate at which the aircraft cue the MPC tracks fades over the horizon, per cue axis "
        "[fx, fy, fz, p, q, r], 1/s: block i tracks c(t_i) exp(-rate tau_i), tau_i its start "
        "in the horizon; 0 tracks the cue unfaded (held, or previewed). A specific force "
        "no platform can sustain (heave) held over the horizon leaves the plan nothing to "
        "gain from an onset (the terminal rest fixes the mean acceleration), docs/mpc.md"))
    preview: bool = Field(False, description=(
        "use the oracle preview of set_preview over the horizon (offline profiles); "
        "False holds the current cue over the horizon; both faded by reference_decay"))
    feedback_gain: float = Field(0.0, ge=0.0, le=1.0, description=(
        "weight of the measured pose in the initial state: x0 = predicted + gain * "
        "(measured - predicted); 1 starts every plan at the measured pose, dimensionless"))
    canal: Literal["chalmers", "telban_cardullo", "observer_2009"] = Field(
        "chalmers", description="semicircular-canal parameter set (cueing.perception.CANAL_SETS)")
    otolith: Literal["chalmers", "ormsby"] = Field("chalmers", description=(
        "otolith parameter set (cueing.perception.OTOLITH_SETS); 'ormsby' perceives in "
        "impulses/s, so weight_f is then per (impulses/s)^2 s"))
    cue_linearisation: Literal["current", "plan"] = Field("current", description=(
        "where the platform's cues (gravity through the attitude, Euler rates to body rates) "
        "are linearised: at the current state for the whole horizon, or along the shifted "
        "previous plan"))
    max_iterations: int = Field(2, ge=1, le=10, description=(
        "SQP iterations per frame: the first is always done; another (relinearised about "
        "the new plan) only while the plan's true predicted lengths leave the stroke (and, "
        "in real time, 30 % of the deadline is left); dimensionless"))
    tilt_rate_limit: float = Field(0.0524, gt=0.0, le=1.0, description=(
        "tilt-rate threshold, rad/s (default the classical 3 deg/s; what the pilot feels "
        "of the tilt is bounded by false_rotation_fraction): the attitude rates stay below "
        "it or, the aircraft's way, no faster than the aircraft (a bound at every block "
        "end, docs/mpc.md)"))
    false_rotation_fraction: float = Field(0.9, gt=0.0, le=10.0, description=(
        "bound on the platform's perceived rotation (the canal model's p, q, r at every "
        "block end) as a fraction of the perception threshold (2.04, 2.07, 1.5 deg/s), "
        "wherever the aircraft's perceived rotation is below the threshold or beyond it "
        "the other way: no false rotational cue; an exact-penalty soft constraint, "
        "dimensionless (values above 1 allow false cues up to that multiple)"))
    servo_spec_fraction: float = Field(0.9, gt=0.0, le=10.0, description=(
        "bound on the servo's predicted tracking error at every block end, as a fraction "
        "of the paper's position specification (3.074 mm, 0.8726 mrad; the servo model of "
        "the run, cueing/washout/mpc_servo.py), dimensionless"))
    brake_time: float = Field(2.0, gt=0.05, le=60.0, description=(
        "time constant of the fallback braking path back towards neutral, s"))
