"""The ST model against published CommonRoad / f1tenth_gym numbers and closed forms.

Reference values: CommonRoad's vehicle-model unit tests as kept by f1tenth_gym
(tests/test_dynamics.py: `test_derivatives`, `test_zeroinit_*`), vehicle parameters 1 of
CommonRoad (Ford Escort) given there in imperial-derived units.
"""

import math

import pytest

from f1exp.sim.dynamics import GRAVITY, SingleTrackModel
from f1exp.sim.vehicle import VehicleParams

FORD = VehicleParams(
    mu=1.0489,
    C_Sf=21.92 / 1.0489,
    C_Sr=21.92 / 1.0489,
    lf=0.3048 * 3.793293,
    lr=0.3048 * 4.667707,
    h=0.3048 * 2.01355,
    m=4.4482216152605 / 0.3048 * 74.91452,
    I=4.4482216152605 * 0.3048 * 1321.416,
    s_min=-1.066,
    s_max=1.066,
    sv_min=-0.4,
    sv_max=0.4,
    v_switch=7.319,
    a_max=11.5,
    v_min=-13.6,
    v_max=50.8,
    width=1.674,  # unused by the dynamics
    length=4.298,
    body_offset=0.3048 * 4.667707,  # unused by the dynamics
)
U = (0.15, 0.63 * GRAVITY)  # the published tests' input: steering rate, acceleration


def test_st_derivative_matches_commonroad():
    x_st = (2.0233348142065677, 0.0041907137716636, 0.0197545248559617, 15.7216236334290116,
            0.0025857914776859, 0.0529001056654038, 0.0033012170610298)  # fmt: skip
    expected = (15.7213512030862397, 0.0925527979719355, 0.1500000000000000, 5.3536773276413925,
                0.0529001056654038, 0.6435589397748606, 0.0313297971641291)  # fmt: skip
    f = SingleTrackModel(FORD, kinematic_below=0.5).derivatives(x_st, *U)
    assert f == pytest.approx(expected, abs=1e-12)
    # the acceleration derivative is the power limit a_max v_switch / v, not the input 6.18
    assert f[3] == pytest.approx(FORD.a_max * FORD.v_switch / x_st[3])


def test_kinematic_form_at_cog_moves_the_rear_axle_like_commonroad_ks():
    """CommonRoad's KS model is referred to the rear axle; ours to the CoG. Same motion."""
    x_ks = (3.9579422297936526, 0.0391650102771405, 0.0378491427211811, 16.3546957860883566,
            0.0294717351052816)  # (x, y, delta, v, psi) of the rear axle  # fmt: skip
    expected = (16.3475935934250209, 0.4819314886013121, 0.15, 5.1464424102339752,
                0.2401426578627629)  # fmt: skip
    model = SingleTrackModel(FORD, kinematic_below=0.5)
    delta, v_rear, psi = x_ks[2], x_ks[3], x_ks[4]
    beta, _ = model.kinematic_slip_and_yaw_rate(delta, 0.0)
    v_cog = v_rear / math.cos(beta)  # every point of the axis shares the longitudinal speed
    f = model.kinematic((0.0, 0.0, delta, v_cog, psi, 0.0, beta), U[0], 0.0)
    # rear axle = CoG - lr (cos psi, sin psi): its velocity adds lr psi' (sin psi, -cos psi)
    rear_dx = f[0] + FORD.lr * f[4] * math.sin(psi)
    rear_dy = f[1] - FORD.lr * f[4] * math.cos(psi)
    assert (rear_dx, rear_dy, f[2], f[4]) == pytest.approx(
        (expected[0], expected[1], expected[2], expected[4]), abs=1e-12
    )


def _integrate(model, u, t_end, dt):
    s = (0.0,) * 7
    for _ in range(round(t_end / dt)):
        s = model.rk4(s, *u, dt)
    return s


def test_from_rest_accelerating_and_steering_matches_commonroad():
    # CommonRoad switches to kinematics below 0.1 m/s; below that the car moves < 1 mm here.
    # At 0.1 m/s this car's lateral dynamics need a step well below f1tenth_gym's 0.01 s.
    model = SingleTrackModel(FORD, kinematic_below=0.1)
    s = _integrate(model, U, 1.0, 1e-3)
    expected = (3.0731976046859715, 0.2869835398304389, 0.1500000000000000, 6.1802999999999999,
                0.1097747074946325, 0.3248268063223301, 0.0697547542798040)  # fmt: skip
    assert s == pytest.approx(expected, abs=1e-4)


def test_from_rest_braking_reverses_kinematically():
    model = SingleTrackModel(FORD, kinematic_below=0.5)
    s = _integrate(model, (0.0, -0.7 * GRAVITY), 1.0, 0.01)
    assert s == pytest.approx((-3.4335, 0.0, 0.0, -6.867, 0.0, 0.0, 0.0), abs=1e-9)


def test_rolling_left_at_rest_only_turns_the_wheels():
    model = SingleTrackModel(FORD, kinematic_below=0.5)
    s = _integrate(model, (0.15, 0.0), 1.0, 0.01)
    # CommonRoad's state keeps slip 0 here; ours carries the kinematic slip of the steered car
    # (the direction the CoG will move in), so the ST model takes over consistently.
    kinematic_slip = math.atan(FORD.lr / FORD.wheelbase * math.tan(0.15))
    assert s == pytest.approx((0.0, 0.0, 0.15, 0.0, 0.0, 0.0, kinematic_slip), abs=1e-12)


def test_input_constraints():
    model = SingleTrackModel(FORD, kinematic_below=0.5)
    assert model.accel_limit(5.0, 100.0) == FORD.a_max  # below v_switch: a_max
    assert model.accel_limit(2 * FORD.v_switch, 100.0) == pytest.approx(FORD.a_max / 2)  # power
    assert model.accel_limit(10.0, -100.0) == -FORD.a_max  # braking is not power-limited
    assert model.accel_limit(FORD.v_max, 1.0) == 0.0
    assert model.accel_limit(FORD.v_min, -1.0) == 0.0
    assert model.steer_rate_limit(0.0, 5.0) == FORD.sv_max
    assert model.steer_rate_limit(FORD.s_max, 0.1) == 0.0
    assert model.steer_rate_limit(FORD.s_max, -0.1) == -0.1


@pytest.mark.parametrize(
    "delta,v,sv,a",
    [(0.0, 5.0, 5.0, 100.0), (1.066, 20.0, 0.1, 100.0), (-1.066, -13.6, -0.1, -1.0),
     (0.2, 0.3, -1.0, -100.0), (0.1, 50.8, 0.0, 1.0)],
)  # fmt: skip
def test_right_hand_side_applies_the_same_constraints(delta, v, sv, a):
    model = SingleTrackModel(FORD, kinematic_below=0.5)
    f = model.derivatives((0.0, 0.0, delta, v, 0.0, 0.0, 0.0), sv, a)
    assert f[2] == model.steer_rate_limit(delta, sv)
    assert f[3] == model.accel_limit(v, a)


def _lateral_acceleration(model, s, a=0.0):
    """v (r + beta'): the CoG's acceleration across its velocity."""
    f = model.dynamic(s, 0.0, a)
    return s[3] * (s[5] + f[6])


def test_saturating_tyres_are_the_linear_model_below_the_cap():
    x_st = (2.0233348142065677, 0.0041907137716636, 0.0197545248559617, 15.7216236334290116,
            0.0025857914776859, 0.0529001056654038, 0.0033012170610298)  # fmt: skip
    linear = SingleTrackModel(FORD, kinematic_below=0.5).derivatives(x_st, *U)
    saturating = SingleTrackModel(FORD, 0.5, tyres="saturating").derivatives(x_st, *U)
    assert saturating == linear


@pytest.mark.parametrize("a", [-5.0, 0.0, 3.0])
def test_saturating_tyres_hold_the_lateral_acceleration_to_mu_g(a):
    """Both axles sliding (C_S alpha > 1 front and rear): m a_y = mu (F_zf + F_zr) = mu m g,
    whatever the load transfer; the linear tyres ask for several times that."""
    delta, beta, v = 0.3, -0.2, 15.0  # alpha_f = 0.5 rad, alpha_r = 0.2 rad (r = 0)
    s = (0.0, 0.0, delta, v, 0.0, 0.0, beta)
    assert FORD.C_Sr * 0.2 > 1.0 and FORD.C_Sf * 0.5 > 1.0
    capped = _lateral_acceleration(SingleTrackModel(FORD, 0.5, tyres="saturating"), s, a)
    assert capped == pytest.approx(FORD.mu * GRAVITY, rel=1e-12)
    assert _lateral_acceleration(SingleTrackModel(FORD, 0.5), s, a) > 3.0 * FORD.mu * GRAVITY


def test_unknown_tyres_are_refused():
    with pytest.raises(ValueError, match="sim.tyres"):
        SingleTrackModel(FORD, 0.5, tyres="pacejka")
