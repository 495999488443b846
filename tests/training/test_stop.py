import os
import signal
import time

import pytest

from f1exp.training.stop import StopOnSignal


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_the_first_signal_asks_to_stop(signum):
    with StopOnSignal() as stop:
        assert not stop
        os.kill(os.getpid(), signum)
        assert stop and stop.signum == signum and stop.name == signal.Signals(signum).name


def test_a_second_ctrl_c_stops_at_once():
    with StopOnSignal(repeat_after=0.05) as stop:
        os.kill(os.getpid(), signal.SIGINT)
        assert stop
        time.sleep(0.1)
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)


def test_one_ctrl_c_delivered_twice_still_stops_cleanly():
    """Under `uv run` one Ctrl-C arrives twice within milliseconds (the terminal's to the
    process group and uv's forwarded copy): the pair asks to stop once, it does not abort."""
    with StopOnSignal(repeat_after=60.0) as stop:
        os.kill(os.getpid(), signal.SIGINT)
        os.kill(os.getpid(), signal.SIGINT)
        assert stop.signum == signal.SIGINT


def test_a_negative_repeat_window_names_the_key():
    with pytest.raises(ValueError, match="trainer.second_ctrl_c_after"):
        StopOnSignal(repeat_after=-1.0)


def test_the_handlers_are_put_back():
    before = signal.getsignal(signal.SIGTERM)
    with StopOnSignal():
        assert signal.getsignal(signal.SIGTERM) != before
    assert signal.getsignal(signal.SIGTERM) == before
