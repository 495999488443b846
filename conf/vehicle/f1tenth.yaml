# The F1TENTH car: f1tenth_gym defaults = CommonRoad single-track parameters.
_target_: f1exp.sim.vehicle.VehicleParams
mu: 1.0489
C_Sf: 4.718
C_Sr: 5.4562
lf: 0.15875
lr: 0.17145
h: 0.074
m: 3.74
I: 0.04712
s_min: -0.4189
s_max: 0.4189
sv_min: -3.2
sv_max: 3.2
v_switch: 7.319
a_max: 9.51
v_min: -5.0
v_max: 20.0
width: 0.31
length: 0.58
body_offset: 0.1651  # m, rear axle to the body centre: half the wheelbase (lf + lr) / 2
