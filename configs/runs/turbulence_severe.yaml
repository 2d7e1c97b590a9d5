# yaml-language-server: $schema=../schema/run.schema.json
# Aggressive: severe low-altitude turbulence through an unwashed, high-gain washout, so the
# limiter has to keep every actuator inside the stroke (see summary.json: limiter).
name: turbulence_severe
aircraft:
  profile: turbulence
  params: {sigma_w: 2.3, duration: 40.0, seed: 3}
washout:
  type: classical
  params:
    surge: {gain: 1.0, wn: 0.3}
    sway: {gain: 1.0, wn: 0.3}
    heave: {gain: 1.0, wn: 0.3, wb: 0.0}
    roll: {gain: 1.0}
    pitch: {gain: 1.0}
    yaw: {gain: 1.0}
limiter:
  margin: 0.02
servo:
  # a safety net on the actual legs (docs/servo.md): the servo overshoots the limiter's stop
  # by about 10 mm, inside the 0.02 m margin, so on this run it never acts (closest 10.4 mm)
  cushion: 0.05
