# Tuned by cueing tune (optimal_langley), objective.score: threshold
# = threshold score (RMS cue error / perception threshold, RMS over the six axes; dimensionless): 4.261
# (mean over takeoff, landing, turn, turbulence, engine_failure, pitch_doublet), no limiter intervention, stroke margin >= 0.02 m, at most 0 false rotational-cue frames on each.
# Paste the washout section into a run config.
# Not the shipped defaults of cueing.washout.optimal: with these weights feedback through a
# 2 Hz servo raises the engine failure's p and q errors (docs/washout.md, "Weights and
# bandwidths"); `python -m cueing.bench.washout_table --washouts optimal_tuned` runs them.
washout:
  type: optimal
  params:
    surge_pitch:
      gain: 1.0114814382714112
      limit: 3.724591985928931
      w_w: 52.29516830399165
      r_w: 1341.4419815202439
      b_f: 0.009045037463654782
      w_x: 0.26727737785405886
      r_a: 0.6366696376198511
    sway_roll:
      gain: 0.6577806039058758
      w_w: 14.530925658308814
      r_w: 102.63860061586675
      b_f: 0.0406522119287002
      w_x: 0.001057212319895932
      limit: 3.1613564879316347
    heave:
      gain: 0.3592760868535639
      limit: 5.3094642398529786
      w_x: 0.010864842386790358
      w_v: 0.00910126122377576
      r_a: 0.0835972856183353
      b_f: 0.022494557501611615
    yaw:
      w_x: 0.036997784336524724
      r_a: 0.325822746845542
