# The hand-written mutants of tools/mutation.py, per target (docs/testing.md).
#
# Each mutant is one change a real bug would look like (an operator or sign flipped, a term
# dropped, an off-by-one, a comparison inverted, a wrong constant, a block bypassed): in
# `file` (relative to the repository root), the `original` fragment, which must occur exactly
# once there (tests/test_mutation.py checks every one against the current sources), is
# replaced by `replacement`; `bug` says what the change breaks, in words.  When the code
# changes, update the fragment so the mutant still describes the same bug.
#
# A target names the test files that should catch its mutants (run with -x).  The list is
# fixed on purpose: the score is comparable from one run to the next, and a survivor is a
# concrete bug the tests let through.
kinematics:
  tests:
  - tests/test_kinematics.py
  - tests/test_inverse.py
  - tests/test_rotation.py
  - tests/test_platform.py
  mutants:
  - id: kin-01
    file: cueing/platform/kinematics.py
    bug: 'newton_step_single: sign of dT33/dphi in eq. (9) flipped'
    original: T13 * cph, -T21, -T22, -T23,
    replacement: T13 * cph, -T21, -T22, T23,
  - id: kin-02
    file: cueing/platform/kinematics.py
    bug: 'newton_step_single: sign of dT13/dtheta flipped'
    original: -cps * sth, -sps * sth, -cth,
    replacement: -cps * sth, -sps * sth, cth,
  - id: kin-03
    file: cueing/platform/kinematics.py
    bug: 'newton_step_single: J taken as J/2 (the factor 2 of eq. 9 dropped)'
    original: '    step = 0.5 * delta '
    replacement: '    step = delta '
  - id: kin-04
    file: cueing/platform/kinematics.py
    bug: 'eq. (3): + B_i in place of - B_i'
    original: return A + pose[..., None, :3] - lower
    replacement: return A + pose[..., None, :3] + lower
  - id: kin-05
    file: cueing/platform/kinematics.py
    bug: 'eq. (9): z + b_i3 in place of z - b_i3'
    original: dx, dy, dz = x - b1, y - b2, z - b3
    replacement: dx, dy, dz = x - b1, y - b2, z + b3
  - id: kin-06
    file: cueing/platform/kinematics.py
    bug: 'eq. (9e): sign of the z term flipped'
    original: '- dz * (a1 * cth + a23 * sth))'
    replacement: + dz * (a1 * cth + a23 * sth))
  - id: kin-07
    file: cueing/platform/kinematics.py
    bug: 'eq. (9f): sign of the a_i,m3 term flipped'
    original: (a2 * T31 - a3 * T21)
    replacement: (a2 * T31 + a3 * T21)
  - id: kin-08
    file: cueing/platform/kinematics.py
    bug: 'newton_step: the Newton step doubled'
    original: delta = 0.5 * np.linalg.solve
    replacement: delta = np.linalg.solve
  - id: kin-09
    file: cueing/platform/kinematics.py
    bug: 'leg_lengths_single: + B_i in place of - B_i'
    original: '    l -= lower                                           # eq. (3)'
    replacement: '    l += lower                                           # eq. (3)'
  - id: kin-10
    file: cueing/platform/inverse.py
    bug: 'quadratic predictor: coefficients exact only for linear motion'
    original: '"quadratic": (3.0, -3.0, 1.0)'
    replacement: '"quadratic": (2.5, -2.0, 0.5)'
  - id: kin-11
    file: cueing/platform/inverse.py
    bug: 'linear predictor: half the extrapolation'
    original: '"linear": (2.0, -1.0)'
    replacement: '"linear": (1.5, -0.5)'
  - id: kin-12
    file: cueing/platform/inverse.py
    bug: 'reset(rate=...): history seeded backwards'
    original: self._history = [pose - k * step for k in range(n)]
    replacement: self._history = [pose + k * step for k in range(n)]
  - id: kin-13
    file: cueing/rotation.py
    bug: '[T]: sign of T23 flipped'
    original: sps * sth * sph + cps * cph, cth * sph,
    replacement: sps * sth * sph + cps * cph, -cth * sph,
  - id: kin-14
    file: cueing/rotation.py
    bug: '[T]: sign of a term of T31 flipped'
    original: cps * sth * cph + sps * sph,
    replacement: cps * sth * cph - sps * sph,
  - id: kin-15
    file: cueing/platform/inverse.py
    bug: divergence bound on the angle step ten times too loose
    original: _MAX_ANGLE_STEP = 0.5 * math.pi
    replacement: _MAX_ANGLE_STEP = 5.0 * math.pi
limiter:
  tests:
  - tests/test_limiter.py
  mutants:
  - id: lim-01
    file: cueing/motion/limiter.py
    bug: stop rate of the continuous stop, without the frames
    original: return r / ((m + 1.0) * dt) + 0.5 * a * dt * m
    replacement: return np.sqrt(2.0 * a * r)
  - id: lim-02
    file: cueing/motion/limiter.py
    bug: 'admissibility: braking distance a frame''s rate change short (lets through a request it cannot
      stop from)'
    original: stop = m * dt * (speed - 0.5 * dv_max * (m + 1.0))
    replacement: stop = m * dt * (speed - 0.5 * dv_max * (m + 2.0))
  - id: lim-03
    file: cueing/motion/limiter.py
    bug: 'admissibility: direction of the upper stroke check inverted'
    original: (vr > 0 and Lr + stop > hi)
    replacement: (vr < 0 and Lr + stop > hi)
  - id: lim-04
    file: cueing/motion/limiter.py
    bug: lower stop rate from the room to the upper end (copy-paste)
    original: -self._stop_rate(L - self.lo)
    replacement: -self._stop_rate(self.hi - L)
  - id: lim-05
    file: cueing/motion/limiter.py
    bug: upward acceleration limit without dt
    original: np.minimum(v + self.amax * dt, self.vmax)
    replacement: np.minimum(v + self.amax, self.vmax)
  - id: lim-06
    file: cueing/motion/limiter.py
    bug: downward acceleration limit halved (over-cautious)
    original: np.maximum(v - self.amax * dt, -self.vmax)
    replacement: np.maximum(v - 0.5 * self.amax * dt, -self.vmax)
  - id: lim-07
    file: cueing/motion/limiter.py
    bug: intervention times not advanced
    original: self.t = self.t + self.dt if t is None else float(t)
    replacement: self.t = self.t if t is None else float(t)
  - id: lim-08
    file: cueing/motion/limiter.py
    bug: margin ignored at the lower end
    original: self.lo, self.hi = lo + margin, hi - margin
    replacement: self.lo, self.hi = lo, hi - margin
  - id: lim-09
    file: cueing/motion/limiter.py
    bug: 'admissibility: acceleration not checked'
    original: 'if speed > vmax or abs(vr - vp) > dv_max:'
    replacement: 'if speed > vmax:'
  - id: lim-10
    file: cueing/motion/limiter.py
    bug: where the bounds cross, the acceleration limit wins over stopping
    original: |-
      v_new = np.clip(np.clip(v_req, dn, up), -self._stop_rate(L - self.lo),
                              self._stop_rate(self.hi - L))
    replacement: |-
      v_new = np.clip(np.clip(v_req, -self._stop_rate(L - self.lo),
                              self._stop_rate(self.hi - L)), dn, up)
servo:
  tests:
  - tests/test_servo.py
  mutants:
  - id: servo-01
    file: cueing/motion/servo.py
    bug: 'cushion: v^2 <= 2 a d with d at the frame''s start, one frame late (upper end)'
    original: stop_rate(a, dt, room_hi - 0.5 * v * dt)
    replacement: np.sqrt(2.0 * a * np.maximum(room_hi, 0.0))
  - id: servo-02
    file: cueing/motion/servo.py
    bug: 'cushion: the frame''s own travel not counted (lower end)'
    original: room_lo + 0.5 * v * dt
    replacement: room_lo
  - id: servo-03
    file: cueing/motion/servo.py
    bug: 'limited step: Euler in place of the trapezoid'
    original: L + 0.5 * (v + v_new) * self.dt
    replacement: L + v_new * self.dt
  - id: servo-04
    file: cueing/motion/servo.py
    bug: end stop does not stop the actuator
    original: v_new = np.where(hit, 0.0, v_new)
    replacement: v_new = v_new
  - id: servo-05
    file: cueing/platform/actuators.py
    bug: exact discretisation replaced by Euler
    original: Phi = scipy.linalg.expm(M * dt)
    replacement: Phi = np.eye(4) + M * dt
  - id: servo-06
    file: cueing/motion/servo.py
    bug: fractional delay dropped
    original: frac = max(delay_frames - n, 0.0)
    replacement: frac = 0.0
  - id: servo-07
    file: cueing/motion/servo.py
    bug: acceleration limit doubled
    original: np.clip(S_lin[1], v - self._dv_max, v + self._dv_max)
    replacement: np.clip(S_lin[1], v - 2 * self._dv_max, v + 2 * self._dv_max)
  - id: servo-08
    file: cueing/motion/servo.py
    bug: 'fast path: the rate limit downwards not checked'
    original: and min(v_lin) >= -vmax and self.params.cushion == 0.0
    replacement: and self.params.cushion == 0.0
  - id: servo-09
    file: cueing/motion/servo.py
    bug: 'fast path: the deceleration limit not checked'
    original: if (max(dv) <= dvmax and min(dv) >= -dvmax and
    replacement: if (max(dv) <= dvmax and
  - id: servo-10
    file: cueing/motion/servo.py
    bug: 'fast path: the lower end stop not checked'
    original: and min(L_lin) >= self._lo and max(L_lin) <= self._hi
    replacement: and max(L_lin) <= self._hi
  - id: servo-11
    file: cueing/motion/servo.py
    bug: fast path taken inside a cushion (the cushion bypassed)
    original: and min(v_lin) >= -vmax and self.params.cushion == 0.0
    replacement: and min(v_lin) >= -vmax
  - id: servo-12
    file: cueing/motion/servo.py
    bug: lower cushion from the room to the upper end (copy-paste)
    original: np.where(in_lo, stop_rate(a, dt, room_lo + 0.5 * v * dt), np.inf)
    replacement: np.where(in_lo, stop_rate(a, dt, room_hi + 0.5 * v * dt), np.inf)
  - id: servo-13
    file: cueing/motion/servo.py
    bug: 'cushion: a linear step that ends where the leg cannot stop is kept'
    original: return v_out, limited | late | (v_out != v_new)
    replacement: return v_out, limited | (v_out != v_new)
washout:
  tests:
  - tests/test_classical_washout.py
  - tests/test_optimal_washout.py
  - tests/test_adaptive_washout.py
  - tests/test_lti.py
  - tests/test_washout_feedback.py
  mutants:
  - id: wash-01
    file: cueing/washout/classical.py
    bug: 'classical: roll tilt coordination sign flipped'
    original: ph = 0.0 - math.asin(
    replacement: ph = 0.0 + math.asin(
  - id: wash-02
    file: cueing/washout/classical.py
    bug: 'classical: tilt rate limit comparison inverted'
    original: 'if abs(d) > self._dtilt:'
    replacement: 'if abs(d) < self._dtilt:'
  - id: wash-03
    file: cueing/washout/classical.py
    bug: 'classical: tilt rate dropped from the angular rates'
    original: rate = [y[10], y[12] + tilt_rate[0], y[14] + tilt_rate[1]]
    replacement: rate = [y[10], y[12], y[14]]
  - id: wash-04
    file: cueing/washout/classical.py
    bug: 'classical: Euler-rate relation sign flipped'
    original: q * cph - r * sph, p +
    replacement: q * cph + r * sph, p +
  - id: wash-05
    file: cueing/washout/classical.py
    bug: 'classical: feedback attitude ignored'
    original: |2-
              if feedback is not None:
                  att =
    replacement: |2-
              if False:
                  att =
  - id: wash-06
    file: cueing/washout/classical.py
    bug: 'classical: the pitch tilt''s cos dropped from the roll tilt'
    original: fly / (g * math.cos(th))
    replacement: fly / g
  - id: wash-07
    file: cueing/lti.py
    bug: 'lti: zero-order hold replaced by Euler'
    original: Phi = scipy.linalg.expm(M * dt)
    replacement: Phi = np.eye(n + m) + M * dt
  - id: wash-08
    file: cueing/washout/optimal.py
    bug: 'optimal: rest specific force +g'
    original: self._f_rest = (0.0, 0.0, -G)
    replacement: self._f_rest = (0.0, 0.0, G)
  - id: wash-09
    file: cueing/washout/optimal.py
    bug: 'optimal: measured pitch and roll swapped in the feedback'
    original: return [dp[0], dv[0], dp[4], dp[1], dv[1], dp[5],
    replacement: return [dp[0], dv[0], dp[5], dp[1], dv[1], dp[4],
  - id: wash-10
    file: cueing/washout/optimal.py
    bug: 'optimal: sway-roll tilt gravity sign flipped'
    original: ("sway_roll", can[0], -g)
    replacement: ("sway_roll", can[0], g)
  - id: wash-11
    file: cueing/washout/optimal.py
    bug: 'optimal: measured rate dropped'
    original: dv = [(dp[i] - self._delta_prev[i]) / self.dt
    replacement: dv = [0.0 * (dp[i] - self._delta_prev[i]) / self.dt
  - id: wash-12
    file: cueing/washout/adaptive.py
    bug: 'adaptive: steepest ascent in place of descent'
    original: g - dt * spec.rate * grad
    replacement: g + dt * spec.rate * grad
  - id: wash-13
    file: cueing/washout/adaptive.py
    bug: 'adaptive: tilt''s gravity dropped from the simulator cue'
    original: f_s = acc + self.sign * self.g * self.th
    replacement: f_s = acc
  - id: wash-14
    file: cueing/washout/adaptive.py
    bug: 'adaptive: upper gain bound dropped from the projection'
    original: step = min(max(g - dt * spec.rate * grad, spec.low), spec.high)
    replacement: step = max(g - dt * spec.rate * grad, spec.low)
  - id: wash-15
    file: cueing/washout/adaptive.py
    bug: 'adaptive: roll tilt sign flipped'
    original: '"sway_roll": _Channel(dt, p.sway, p.roll, -1.0, G, r)'
    replacement: '"sway_roll": _Channel(dt, p.sway, p.roll, 1.0, G, r)'
  - id: wash-16
    file: cueing/washout/adaptive.py
    bug: 'adaptive: sensitivity input off by one row'
    original: P[1][0] * s[0] + P[1][1] * s[1] + Gm[1] * f]
    replacement: P[1][0] * s[0] + P[1][1] * s[1] + Gm[0] * f]
  - id: wash-17
    file: cueing/washout/adaptive.py
    bug: 'adaptive: tilt rate not limited'
    original: r = min(max(u, -rot.tilt_rate_limit), rot.tilt_rate_limit)
    replacement: r = u
  - id: wash-18
    file: cueing/washout/adaptive.py
    bug: 'adaptive: the tilt-rate signal is the whole angle rate'
    original: self.tilt_rate = [c["surge_pitch"].tilt_rate, c["sway_roll"].tilt_rate]
    replacement: self.tilt_rate = [rth, rph]
  - id: wash-19
    file: cueing/washout/classical.py
    bug: 'classical: the tilt bound''s angle used where its sine belongs'
    original: self._sin_max = math.sin(tilt.max_angle)
    replacement: self._sin_max = tilt.max_angle
loop:
  tests:
  - tests/test_loop.py
  - tests/test_simulation.py
  - tests/test_washout_feedback.py
  mutants:
  - id: loop-01
    file: cueing/motion/loop.py
    bug: the feedback never reaches the washout
    original: out = self.washout.step(f, w, est if self.feedback else None)
    replacement: out = self.washout.step(f, w, None)
  - id: loop-02
    file: cueing/motion/loop.py
    bug: the inverse reads the true lengths, not the sensors
    original: pose_est = self.inverse.step(L_meas)
    replacement: pose_est = self.inverse.step(L_act)
  - id: loop-03
    file: cueing/motion/loop.py
    bug: sensors bypassed
    original: L_meas = L_act if self.sensors is None else self.sensors.measure(L_act)
    replacement: L_meas = L_act
  - id: loop-04
    file: cueing/motion/loop.py
    bug: the recorded command is the request even when limited
    original: pose_cmd = self._command_pose(pose_req, L_cmd) if self.limiter.limited else pose_req
    replacement: pose_cmd = pose_req
  - id: loop-05
    file: cueing/motion/loop.py
    bug: ideal base moves to the request, not the limited command
    original: '            self._L_act = L_cmd'
    replacement: '            self._L_act = L_req'
  - id: loop-06
    file: cueing/motion/loop.py
    bug: servo driven by the request, not the limited command
    original: self.servo.step(L_cmd)
    replacement: self.servo.step(L_req)
  - id: loop-07
    file: cueing/motion/loop.py
    bug: inverse started at neutral, not at the trim
    original: '            self.inverse.reset(trim)'
    replacement: '            self.inverse.reset()'
  - id: loop-08
    file: cueing/motion/loop.py
    bug: feedback relative to the last command, not to neutral
    original: est = pose_est - neutral
    replacement: est = pose_est - self._last_cmd
metrics:
  tests:
  - tests/test_metrics.py
  mutants:
  - id: met-01
    file: cueing/perception/metrics.py
    bug: tilt rate from yaw and pitch, not pitch and roll
    original: np.diff(exc[:, 4:6], axis=0)
    replacement: np.diff(exc[:, 3:5], axis=0)
  - id: met-02
    file: cueing/perception/metrics.py
    bug: downward travel normalised by the full stroke
    original: np.maximum(neutral - L.min(0), 0.0) / (neutral - lo))
    replacement: np.maximum(neutral - L.min(0), 0.0) / (hi - lo))
  - id: met-03
    file: cueing/perception/metrics.py
    bug: false cue counted when the aircraft cue is zero
    original: mask = (sig * ref < 0.0)
    replacement: mask = (sig * ref <= 0.0)
  - id: met-04
    file: cueing/perception/metrics.py
    bug: delay off by one sample
    original: out[j] = lags[window][i] * dt
    replacement: out[j] = lags[window][i - 1] * dt
  - id: met-05
    file: cueing/perception/metrics.py
    bug: tilt exceedance only when both axes exceed
    original: over = np.any(np.abs(rate) > limit
    replacement: over = np.all(np.abs(rate) > limit
  - id: met-06
    file: cueing/perception/metrics.py
    bug: workspace margin 1 cm optimistic at the top
    original: margin_t = np.minimum(L - lo, hi - L)
    replacement: margin_t = np.minimum(L - lo, hi - L + 0.01)
batch:
  tests:
  - tests/test_batch.py
  - tests/test_sweep_resume.py
  - tests/test_washout_batch.py
  mutants:
  - id: batch-01
    file: cueing/platform/batch.py
    bug: batched converged pose left unpolished
    original: out[polish] = new[polish]
    replacement: out[polish] = pose[polish]
  - id: batch-02
    file: cueing/motion/loop.py
    bug: per-case command pose left unpolished
    original: return polished if np.isfinite(polished).all() else pose
    replacement: return pose
  - id: batch-03
    file: cueing/motion/batch.py
    bug: a late-found failure keeps the interventions after its frame
    original: ivs[:] = [iv for iv in ivs if iv.t <= cut]
    replacement: ivs[:] = ivs
  - id: batch-04
    file: cueing/motion/batch_blocks.py
    bug: inverse geometry not in the lengths' leg order
    original: self._geom = (upper_h[order], lower[order])
    replacement: self._geom = (upper_h, lower)
  - id: batch-05
    file: cueing/motion/batch_poses.py
    bug: limited-pose solves ride along unpolished
    original: pose = np.where((done & ok)[:, None], new, self.x)
    replacement: pose = self.x.copy()
  - id: batch-06
    file: cueing/motion/batch.py
    bug: a finished pose written into the frame before its own
    original: self._table[frames[keep], cases[keep], self._command]
    replacement: self._table[frames[keep] - 1, cases[keep], self._command]
  - id: batch-07
    file: cueing/motion/batch_blocks.py
    bug: batched limiter misses an overrun of the upper end
    original: |2
              bad |= end > hi
    replacement: ''
  - id: batch-08
    file: cueing/motion/batch_poses.py
    bug: limited-pose solves give up after one step
    original: go_on = ~done & ok & (self.used < self.max_iterations)
    replacement: go_on = ~done & ok & (self.used < 1)
  - id: batch-09
    file: cueing/motion/batch_blocks.py
    bug: batched limiter without the stop rate towards the lower end
    original: '        np.maximum(v_new, -rate[1], out=v_new)'
    replacement: '        pass'
  - id: batch-10
    file: cueing/runs/batch.py
    bug: 'grouping: cases of different frame counts share a batch'
    original: round(cfg.dt, 12), len(cues[0]),
    replacement: round(cfg.dt, 12),
  - id: batch-11
    file: cueing/runs/batch.py
    bug: 'grouping: cases of different frame times share a batch'
    original: key = (batch_reason([loop]), round(cfg.dt, 12),
    replacement: key = (batch_reason([loop]),
  - id: batch-12
    file: cueing/runs/batch.py
    bug: 'grouping: a case lost between two batches of max_batch'
    original: for j in range(0, len(members), max_batch)]
    replacement: for j in range(0, len(members), max_batch + 1)]
  - id: batch-13
    file: cueing/sweeps/sweep.py
    bug: 'resume: a saved task reused after its runs changed'
    original: return data["rows"] if data.get("signature") == signature else None
    replacement: return data["rows"]
  - id: batch-14
    file: cueing/sweeps/sweep.py
    bug: 'resume: a task that died saved as done'
    original: |2
              elif path is not None:
    replacement: |2
              if path is not None:
  - id: batch-opt-01
    file: cueing/washout/optimal_batch.py
    bug: 'optimal batch: the yaw pose discrepancy and its rate swapped in the feedback'
    original: _DELTA = [0, 6, 4, 1, 7, 5, 2, 8, 3, 9]
    replacement: _DELTA = [0, 6, 4, 1, 7, 5, 2, 8, 9, 3]
  - id: batch-opt-02
    file: cueing/washout/optimal_batch.py
    bug: 'optimal batch: the input limiter''s linear band below the knee dropped'
    original: s = np.where(self._linear | (a <= kl), u, soft)
    replacement: s = np.where(self._linear, u, soft)
  - id: batch-reg-01
    file: cueing/washout/registry.py
    bug: the optimal washout's batch form not in its registry entry (its sweeps run per case)
    original: '"optimal": WashoutEntry(OptimalWashout, OptimalParams, batch=OptimalBatch),'
    replacement: '"optimal": WashoutEntry(OptimalWashout, OptimalParams, per_case="none"),'
  - id: batch-ada-01
    file: cueing/washout/adaptive_batch.py
    bug: 'adaptive batch: the gains'' ceiling dropped from the projection'
    original: step = np.minimum(np.maximum(g - dt * spec.rate * grad, spec.low), spec.high)
    replacement: step = np.maximum(g - dt * spec.rate * grad, spec.low)
  - id: batch-ada-02
    file: cueing/washout/adaptive_batch.py
    bug: 'adaptive batch: at the largest tilt the return is blocked, the way out open'
    original: (np.abs(th_k) >= rot.tilt_max_angle) & (r * th_k > 0.0)
    replacement: (np.abs(th_k) >= rot.tilt_max_angle) & (r * th_k < 0.0)
  - id: batch-ada-03
    file: cueing/washout/adaptive_batch.py
    bug: 'adaptive batch: the saturated tilt''s sensitivity not held'
    original: return np.where(self._sat, 0.0, self.sign * f - self.rot.c * self.sig[1])
    replacement: return self.sign * f - self.rot.c * self.sig[1]
  - id: batch-ada-04
    file: cueing/washout/adaptive_batch.py
    bug: 'adaptive batch: the saturated tilt moved by the ZOH, not at its limited rate'
    original: th_k = np.where(sat, self.th_k + self.tilt_rate * self.dt,
    replacement: th_k = np.where(False, self.th_k + self.tilt_rate * self.dt,
optimal:
  tests:
  - tests/test_optimal_washout.py
  - tests/test_washout_axes.py
  - tests/test_washout_feedback.py
  mutants:
  - id: opt-01
    file: cueing/washout/optimal.py
    bug: roll and pitch rates conditioned with each other's channel gain and limit
    original: (sr.rate_gain, sr.rate_limit), (sp.rate_gain, sp.rate_limit),
    replacement: (sp.rate_gain, sp.rate_limit), (sr.rate_gain, sr.rate_limit),
  - id: opt-02
    file: cueing/washout/optimal.py
    bug: every rate limited with the roll channel's rate limit
    original: p, q, r = (_soft(c[3 + i][0] * w[i], c[3 + i][1], k)
    replacement: p, q, r = (_soft(c[3 + i][0] * w[i], c[3][1], k)
  - id: opt-03
    file: cueing/washout/optimal.py
    bug: pitch angular acceleration from the roll rate
    original: (rate[1] - self._rate_prev[1]) / self.dt,
    replacement: (rate[2] - self._rate_prev[2]) / self.dt,
  - id: opt-04
    file: cueing/washout/optimal.py
    bug: pitch and roll rates swapped in the output velocity
    original: rate = [y[14], y[4], y[9]]
    replacement: rate = [y[14], y[9], y[4]]
  - id: opt-05
    file: cueing/washout/optimal_design.py
    bug: feedback reaches the control law only, not the simulator cues
    original: E_delta[:m.n_v] = A[:m.n_v][:, idx]
    replacement: E_delta[:m.n_v] = 0.0 * A[:m.n_v][:, idx]
  - id: opt-06
    file: cueing/washout/optimal_design.py
    bug: 'heave: measured platform states out of the model''s order'
    original: ("int_z", "z", "z_dot"), (1, 2))
    replacement: ("int_z", "z", "z_dot"), (2, 1))
  - id: opt-07
    file: cueing/washout/optimal_design.py
    bug: 'coupled channels: measured position and velocity out of order'
    original: ("int_x", "x", "x_dot", "theta"), (1, 2, 3))
    replacement: ("int_x", "x", "x_dot", "theta"), (2, 1, 3))
  - id: opt-08
    file: cueing/washout/optimal.py
    bug: the acceleration output ignores the measured states
    original: D[2, m.n_d:] = -K_f[0, idx]
    replacement: D[2, m.n_d:] = 0.0 * K_f[0, idx]
  - id: opt-09
    file: cueing/washout/optimal.py
    bug: heave feedback delta handed over as [z', z]
    original: dp[2], dv[2], dp[3], dv[3]]
    replacement: dv[2], dp[2], dp[3], dv[3]]
  - id: opt-10
    file: cueing/washout/optimal_design.py
    bug: feedback reaches the simulator cues only, not the control law
    original: E_delta -= B_f @ K_f[:, idx]
    replacement: E_delta -= 0.0 * B_f @ K_f[:, idx]
adaptive:
  tests:
  - tests/test_adaptive_washout.py
  - tests/test_washout_axes.py
  - tests/test_washout_feedback.py
  mutants:
  - id: ada-01
    file: cueing/washout/adaptive.py
    bug: 'at the tilt limit: the return is blocked, the way out open'
    original: 'if abs(self.th_k) >= rot.tilt_max_angle and r * self.th_k > 0.0:'
    replacement: 'if abs(self.th_k) >= rot.tilt_max_angle and r * self.th_k < 0.0:'
  - id: ada-02
    file: cueing/washout/adaptive.py
    bug: recovery pulls the gains to their lower bound
    original: dt * recovery * (spec.initial - g)
    replacement: dt * recovery * (spec.low - g)
  - id: ada-03
    file: cueing/washout/adaptive.py
    bug: recovery pulls only the first gain of each channel
    original: update(g, spec, gr, rec, dt)
    replacement: update(g, spec, gr, rec * (spec is self.specs[0]), dt)
  - id: ada-04
    file: cueing/washout/adaptive.py
    bug: sway-roll channel driven by the pitch rate
    original: c["sway_roll"].advance(f[1] - f0[1], w[0] - w0[0])
    replacement: c["sway_roll"].advance(f[1] - f0[1], w[1] - w0[1])
  - id: ada-05
    file: cueing/washout/adaptive.py
    bug: yaw channel driven by the roll rate
    original: c["yaw"].advance(0.0, w[2] - w0[2])
    replacement: c["yaw"].advance(0.0, w[0] - w0[0])
  - id: ada-06
    file: cueing/washout/adaptive.py
    bug: tilt not clipped at its limit (one frame beyond)
    original: self.th_k = min(max(self.th_k, -lim), lim)
    replacement: self.th_k = self.th_k
  - id: ada-07
    file: cueing/washout/adaptive.py
    bug: saturated tilt integrated without dt
    original: self.th_k += self.tilt_rate * self.dt
    replacement: self.th_k += self.tilt_rate
  - id: ada-08
    file: cueing/washout/adaptive.py
    bug: 'recovery inside the projection (issue 21: a gain pushed onto a bound stays there)'
    original: step = min(max(g - dt * spec.rate * grad, spec.low), spec.high)
    replacement: step = g - dt * (spec.rate * grad + recovery * (g - spec.initial)); recovery = 0.0
  - id: ada-09
    file: cueing/washout/adaptive.py
    bug: a floor of 0 accepted
    original: 'if self.low <= 0.0 and self.high > self.low:'
    replacement: 'if self.low < 0.0 and self.high > self.low:'
mpc:
  tests:
  - tests/test_washout_axes.py
  - tests/test_mpc_washout.py
  - tests/test_mpc_prepare.py
  - tests/test_mpc_qp.py
  mutants:
  - id: mpc-01
    file: cueing/washout/mpc.py
    bug: roll trim sign flipped
    original: ph = -math.asin(min(max(f0[1] / (self.g * math.cos(th)), -s), s))
    replacement: ph = math.asin(min(max(f0[1] / (self.g * math.cos(th)), -s), s))
  - id: mpc-02
    file: cueing/washout/mpc.py
    bug: roll trim without the pitch trim's cos
    original: f0[1] / (self.g * math.cos(th))
    replacement: f0[1] / self.g
  - id: mpc-03
    file: cueing/washout/mpc.py
    bug: previous plan warm-starts the next solve unshifted
    original: start = g.tau - g.h + self.dt
    replacement: start = g.tau - g.h
  - id: mpc-04
    file: cueing/washout/mpc.py
    bug: previous plan shifted by two frames
    original: start = g.tau - g.h + self.dt
    replacement: start = g.tau - g.h + 2 * self.dt
  - id: mpc-05
    file: cueing/washout/mpc_model.py
    bug: 'model cues: sign of the yaw term of the roll rate'
    original: ca.vertcat(dph - dpsi * ca.sin(th),
    replacement: ca.vertcat(dph + dpsi * ca.sin(th),
  - id: mpc-06
    file: cueing/washout/mpc_solver.py
    bug: 'no terminal rest: the plan may end moving'
    original: hi[-6:] = lo[-6:] = 0.0
    replacement: pass
  - id: mpc-07
    file: cueing/washout/mpc_fallback.py
    bug: shifted-plan fallback executes the re-planned first block, not the old plan's
    original: |2
              U[0] = u[0]
    replacement: ''
  - id: mpc-08
    file: cueing/washout/mpc.py
    bug: feedback correction of the initial pose with the wrong sign
    original: p0 = p0 + self.params.feedback_gain * (fb - p0)
    replacement: p0 = p0 + self.params.feedback_gain * (p0 - fb)
  - id: mpc-09
    file: cueing/washout/mpc.py
    bug: a preparation served to the step whatever the state it was made for (stale after feedback)
    original: 'if ahead is not None and ahead[0] == self._k and ahead[1] is p0:'
    replacement: 'if ahead is not None:'
  - id: mpc-10
    file: cueing/washout/mpc_qp.py
    bug: the rows of the solve with every row kept from an earlier frame's preparation
    original: self._every_written = False
    replacement: 'self._every_written = getattr(self, "_every_written", False)'
  - id: mpc-11
    file: cueing/washout/mpc_solver.py
    bug: the preparation's gradient without the state part (washout, rate, jerk terms)
    original: prep.g_const + prep.Mt.T @ mt
    replacement: prep.Mt.T @ mt
config:
  tests:
  - tests/test_configtypes.py
  - tests/test_config.py
  - tests/test_schema.py
  - tests/test_platform_yaml.py
  mutants:
  - id: cfg-01
    file: cueing/configtypes.py
    bug: an open lower bound admits its end
    original: (out <= lo if lo_open else out < lo)
    replacement: (out < lo if lo_open else out < lo)
  - id: cfg-02
    file: cueing/configtypes.py
    bug: a closed upper bound refuses its end
    original: (out >= hi if hi_open else out > hi)
    replacement: (out >= hi if hi_open else out >= hi)
  - id: cfg-03
    file: cueing/configtypes.py
    bug: -inf admitted as 'no limit'
    original: 'isinstance(value, float) and value == math.inf:'
    replacement: 'isinstance(value, float) and abs(value) == math.inf:'
  - id: cfg-04
    file: cueing/configtypes.py
    bug: 'schema: open and closed lower bounds swapped'
    original: schema["exclusiveMinimum" if lo_open else "minimum"] = lo
    replacement: schema["minimum" if lo_open else "exclusiveMinimum"] = lo
  - id: cfg-05
    file: cueing/yamlio.py
    bug: 'YAML nesting limit: lists not counted'
    original: (yaml.MappingStartEvent, yaml.SequenceStartEvent)
    replacement: (yaml.MappingStartEvent,)
  - id: cfg-06
    file: cueing/yamlio.py
    bug: YAML nesting limit one level too deep
    original: 'if depth > LIMITS["depth"]:'
    replacement: 'if depth > LIMITS["depth"] + 1:'
  - id: cfg-07
    file: cueing/yamlio.py
    bug: YAML merge keys refused
    original: _KEY_TAGS = (_STR_TAG, "tag:yaml.org,2002:merge")
    replacement: _KEY_TAGS = (_STR_TAG,)
  - id: cfg-08
    file: cueing/budget.py
    bug: 'size units: G as 10^9, not 2^30'
    original: '"G": 1024**3'
    replacement: '"G": 1000**3'
  - id: cfg-09
    file: cueing/budget.py
    bug: 'memory budget: the environment wins over the command line'
    original: |2-
          if _override is not None:
              return _override
          env = os.environ.get(ENV_VAR)
          return parse_size(env) if env else DEFAULT_BUDGET
    replacement: |2-
          env = os.environ.get(ENV_VAR)
          if env:
              return parse_size(env)
          return DEFAULT_BUDGET if _override is None else _override
  - id: cfg-10
    file: cueing/budget.py
    bug: a memory size of 0 admitted
    original: 1 <= size < 2**63
    replacement: 0 <= size < 2**63
  - id: cfg-11
    file: cueing/budget.py
    bug: a run of exactly the budget refused
    original: n * per_frame > budget
    replacement: n * per_frame >= budget
live:
  tests:
  - tests/test_live_operator.py
  - tests/test_live_frameclock.py
  - tests/test_live_session.py
  - tests/test_live_safety.py
  mutants:
  - id: live-01
    file: cueing/live/operator.py
    bug: engage ignores the engage checks (a start-up transient engages)
    original: |-
      if ready is not None:
                      return Reply(False, f"engage: {ready}")
    replacement: |-
      if False:
                      return Reply(False, f"engage: {ready}")
  - id: live-02
    file: cueing/live/operator.py
    bug: auto_engage again after any park (re-engages by itself)
    original: if self.state != "parked" or self.engages or self.lost_park or ready
    replacement: if self.state != "parked" or self.lost_park or ready
  - id: live-03
    file: cueing/live/operator.py
    bug: a loss while paused never parks
    original: |-
      if state in ("engaging", "engaged", "paused"):
                      self.lost_park
    replacement: |-
      if state in ("engaging", "engaged"):
                      self.lost_park
  - id: live-04
    file: cueing/live/operator.py
    bug: reset accepted while still braking
    original: 'if not at_rest:'
    replacement: 'if False:'
  - id: live-05
    file: cueing/live/readiness.py
    bug: engage on the first packet (no window of steady telemetry)
    original: 'if span < 0.8 * need:'
    replacement: 'if span < 0.0 * need:'
  - id: live-06
    file: cueing/live/readiness.py
    bug: cues far from rest judged by their closest sample
    original: '- F_REST, axis=1).max())'
    replacement: '- F_REST, axis=1).min())'
  - id: live-07
    file: cueing/live/frameclock.py
    bug: phase lock on the window's edge (jitter flips packets between windows)
    original: self._open = arrival - self.period // 4
    replacement: self._open = arrival
  - id: live-08
    file: cueing/live/frameclock.py
    bug: the phase never relocks after a silence (a restarted source lands on a window edge)
    original: 'if self._quiet >= self.relock:'
    replacement: 'if self._quiet >= 10 ** 9:'
  - id: live-09
    file: cueing/live/moves.py
    bug: a paused simulation's frozen cues are not faded out
    original: target = 1.0 if s._fresh and not s._paused and not parking else 0.0
    replacement: target = 1.0 if s._fresh and not parking else 0.0
  - id: live-10
    file: cueing/live/moves.py
    bug: parked declared at the ramp's end, before the legs are on the stops
    original: np.array_equal(s.guard.length, s.L_settled) and not s.guard.limited
    replacement: 'True'
  - id: live-11
    file: cueing/live/moves.py
    bug: after an E-stop the park resumes the stale Figure 6 loop
    original: 'self._looping = False                        # the loop''s state is void now'
    replacement: pass
  - id: live-12
    file: cueing/live/session.py
    bug: a lost source is taken for a paused one
    original: self._paused = silent < inp.timeout and age >= inp.pause_after
    replacement: self._paused = age >= inp.pause_after
  - id: live-13
    file: cueing/live/session.py
    bug: park on loss ten times later than configured
    original: 'if self._lost_for >= max(inp.park_after, inp.timeout):'
    replacement: 'if self._lost_for >= 10 * max(inp.park_after, inp.timeout):'
  - id: live-14
    file: cueing/live/intensity.py
    bug: intensity scales gravity too
    original: return F_REST + m * g[:3] * (np.asarray(f, float) - F_REST)
    replacement: return m * g[:3] * np.asarray(f, float)
  - id: live-15
    file: cueing/live/engage.py
    bug: E-stop brakes at half the acceleration limit (not the fastest stop)
    original: v_new = v - np.clip(v, -dv, dv)
    replacement: v_new = v - np.clip(v, -0.5 * dv, 0.5 * dv)
  - id: live-16
    file: cueing/live/session.py
    bug: telemetry loss never parks
    original: op.safety("telemetry_lost", self.t, f"no packet for {self._lost_for:.2f} s")
    replacement: pass
