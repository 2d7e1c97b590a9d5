"""A longitudinal profile gives the MPC a longitudinal plan at the shipped weights.

The Langley base is mirror-symmetric about its x-z plane and the landing's cues have no
lateral part (sway, roll, yaw exactly 0), so the MPC's optimum is mirror-symmetric too unless
the symmetric plan is a saddle of the problem posed.  It becomes one when rotating the
platform's rate vector pays: a soft pitch-rate row violated at the slack price of 1e6, or a
pitch-rate weight far above the yaw one, makes a little roll and yaw (which turn part of the
Euler pitch rate into body yaw rate) worth more than the sway, roll and yaw errors they cost;
the real-time iteration then grows the solver's lateral residue (about 1e-6 in the plan's
accelerations) by orders of magnitude per frame (docs/mpc.md, "The per-axis targets against
each other").  With the pitch-rate weights doubled this run reaches 0.097 m of sway
(measured); at the shipped weights it stays at the residue (5.5e-8 m), and this test keeps
it there with a margin of 180x.
"""

from __future__ import annotations

import numpy as np

from cueing.bench.mpc import profile_cues
from cueing.platform import Platform
from cueing.washout.mpc import MPCWashout

DT = 0.01
FRAMES = 1500      # through the flare (12.6 s), where the doubled pitch-rate weight breaks


def test_the_landing_plans_no_lateral_motion():
    t, f, w = (a[:FRAMES] for a in profile_cues("landing", DT))
    assert not np.any(f[:, 1]) and not np.any(w[:, [0, 2]])       # a longitudinal profile
    run = MPCWashout(DT, platform=Platform.langley(), realtime=False).run(t, f, w)
    lateral = np.abs(run.pose[:, [1, 3, 5]]).max()                 # y, psi, phi
    longitudinal = np.abs(run.pose[:, [0, 2, 4]]).max()            # x, z, theta
    assert longitudinal > 1.0                                      # the landing does move it
    assert lateral < 1e-5
