import os
import signal

import pytest

from f1exp.training.stop import StopOnSignal


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_the_first_signal_asks_to_stop(signum):
    with StopOnSignal() as stop:
        assert not stop
        os.kill(os.getpid(), signum)
        assert stop and stop.signum == signum and stop.name == signal.Signals(signum).name


def test_a_second_ctrl_c_stops_at_once():
    with StopOnSignal() as stop:
        os.kill(os.getpid(), signal.SIGINT)
        assert stop
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)


def test_the_handlers_are_put_back():
    before = signal.getsignal(signal.SIGTERM)
    with StopOnSignal():
        assert signal.getsignal(signal.SIGTERM) != before
    assert signal.getsignal(signal.SIGTERM) == before
