import numpy as np
import pytest

from f1exp.envs.actions import ActionScaler


def test_action_scaling_matches_contract():
    a = ActionScaler(steer_max=0.4189, v_min=0.5, v_max=5.0)
    assert a.to_command([1.0, -1.0]) == pytest.approx((0.4189, 0.5))
    assert a.to_command([-0.5, 1.0]) == pytest.approx((-0.20945, 5.0))
    assert a.to_command([0.0, 0.0]) == pytest.approx((0.0, 2.75))


def test_out_of_range_and_nan_actions_are_safe():
    a = ActionScaler(steer_max=0.4, v_min=-1.0, v_max=4.0)
    assert a.to_command([3.0, 2.0]) == pytest.approx((0.4, 4.0))
    assert a.to_command([np.nan, np.nan]) == pytest.approx((0.0, 0.0))


def test_round_trip():
    a = ActionScaler(steer_max=0.4, v_min=0.5, v_max=5.0)
    steer, speed = a.to_command(a.to_action(0.1, 3.0))
    assert (steer, speed) == pytest.approx((0.1, 3.0), abs=1e-6)


def test_invalid_limits_name_the_key():
    with pytest.raises(ValueError, match="env.action.v_min"):
        ActionScaler(steer_max=0.4, v_min=3.0, v_max=1.0)
