from f1exp.training.schedule import Every


def test_due_once_per_period_from_the_start_step():
    due = Every(1000, start=0)
    steps = range(4, 3001, 4)  # four envs: the counter moves by 4
    fired = [s for s in steps if due(s)]
    assert fired == [1000, 2000, 3000]


def test_a_resumed_run_keeps_counting_from_where_it_resumed():
    due = Every(5000, start=12000)
    assert not due(16996) and due(17000) and not due(17004) and due(22000)


def test_zero_period_is_never_due():
    due = Every(0)
    assert not any(due(s) for s in range(0, 100))


def test_minutes_are_counted_from_the_last_time_due():
    from f1exp.training.schedule import EveryMinutes

    now = [0.0]
    due = EveryMinutes(2.0, clock=lambda: now[0])
    now[0] = 119.0
    assert not due()
    now[0] = 120.0
    assert due() and not due()
    now[0] = 239.0
    assert not due()
    assert not any(EveryMinutes(None)() for _ in range(3))
