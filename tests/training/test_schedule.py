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
