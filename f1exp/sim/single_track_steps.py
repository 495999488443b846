"""The physics steps of one control period of sim=single_track, compiled (numba) as one call.

Per physics step, as SingleTrackBackend.step describes: the steering delay, both controllers
(f1exp.sim.controllers), one RK4 step of the ST model (f1exp.sim.dynamics), then the contact
prefilter (f1exp.sim.wall_proximity) at the new base_link pose. Interpreted, those calls cost
about 2.5 us per physics step in call overhead, against a tenth of that compiled; the loop stops
where the prefilter finds a wall near, so that MuJoCo's contact test (which cannot run here)
decides that step.

Not cached (no `cache=True`): numba's cache would not notice a change to the functions compiled in
here from other files (controllers, dynamics, wall_proximity) and run their old code; compiling
takes about 0.4 s at a process's first step.
"""

from __future__ import annotations

import math

import numba

from f1exp.sim.controllers import acceleration, delayed, steering_rate
from f1exp.sim.dynamics import _rk4
from f1exp.sim.wall_proximity import near_wall


@numba.njit
def advance(s, steer, speed, count, dt, lr, ring, head, steer_p, speed_p, model_p, walls):
    """Up to `count` physics steps from state `s` holding the targets (steer, speed):
    (state, steps taken, whether a wall is near after the last of them). `ring`, `head`: the
    steering delay (advanced in place); *_p: the controllers' and the model's params; walls:
    WallProximity.arrays."""
    footprint, grid, keys, start, items, boxes = walls
    for i in range(count):
        target = delayed(ring, head, steer)
        sv = steering_rate(steer_p, target, s[2])
        a = acceleration(speed_p, speed, s[3])
        s = _rk4(s, sv, a, dt, model_p)
        c, sn = math.cos(s[4]), math.sin(s[4])
        if near_wall(
            s[0] - lr * c, s[1] - lr * sn, c, sn, footprint, grid, keys, start, items, boxes
        ):
            return s, i + 1, True
    return s, count, False
