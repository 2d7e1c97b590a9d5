# The optimal (LQ) washout's weights tuned by the threshold score (issue 21, item 2): each
# axis's RMS cue error in multiples of its perception threshold, combined as the RMS over the
# six axes (dimensionless), averaged over the profiles; no limiter intervention, a stroke
# margin of at least 0.02 m and no false rotational cue on every profile.  Modelled on
# classical_langley_threshold.yaml.
#   cueing tune configs/tune/optimal_langley.yaml --workers 2   (needs the tune extra)
# 1057 s on the 2-core machine; its best is optimal_langley_best.yaml (trial 424), shipped as
# a set, not as the defaults: docs/washout.md ("Tuned by the threshold score") says why.
name: optimal_langley
base:
  name: optimal_langley
  dt: 0.016666666666666666      # s (60 Hz), as ../runs/default.yaml
  platform: langley
  aircraft:
    profile: takeoff
  washout:
    type: optimal
  inverse:
    iterations: 1
  feedback: true
profiles:
  takeoff: takeoff
  landing: landing
  turn: turn
  turbulence: turbulence
  engine_failure: engine_failure
  pitch_doublet: pitch_doublet
params:
  washout.params.surge_pitch.gain: {uniform: [0.5, 1.5]}
  washout.params.surge_pitch.limit: {uniform: [1.0, 6.0]}
  washout.params.surge_pitch.w_w: {log_uniform: [1.0, 100.0]}
  washout.params.surge_pitch.r_w: {log_uniform: [100.0, 10000.0]}
  washout.params.surge_pitch.b_f: {log_uniform: [0.001, 0.1]}
  washout.params.surge_pitch.w_x: {log_uniform: [0.001, 0.3]}
  washout.params.surge_pitch.r_a: {log_uniform: [0.01, 10.0]}
  washout.params.sway_roll.gain: {uniform: [0.3, 1.5]}
  washout.params.sway_roll.w_w: {log_uniform: [1.0, 100.0]}
  washout.params.sway_roll.r_w: {log_uniform: [100.0, 10000.0]}
  washout.params.sway_roll.b_f: {log_uniform: [0.0003, 0.1]}
  washout.params.sway_roll.w_x: {log_uniform: [0.001, 0.3]}
  washout.params.sway_roll.limit: {uniform: [1.0, 6.0]}
  washout.params.heave.gain: {uniform: [0.3, 1.5]}
  washout.params.heave.limit: {uniform: [1.0, 6.0]}
  washout.params.heave.w_x: {log_uniform: [0.01, 10.0]}
  washout.params.heave.w_v: {log_uniform: [0.001, 1.0]}
  washout.params.heave.r_a: {log_uniform: [0.01, 10.0]}
  washout.params.heave.b_f: {log_uniform: [0.02, 2.0]}
  washout.params.yaw.w_x: {log_uniform: [0.01, 1.0]}
  washout.params.yaw.r_a: {log_uniform: [0.01, 1.0]}
objective:
  score: threshold
  min_stroke_margin: 0.02       # m; and no limiter intervention (max_interventions: 0)
  max_false_rotation: 0         # false rotational-cue frames (p, q, r summed) per run
trials: 448
batch: 16
seed: 0
check:
  jsbsim_c172p_takeoff: ../runs/jsbsim_c172p_takeoff.yaml
executor:
  batch_size: 16
