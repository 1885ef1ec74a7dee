"""The long calls release the GIL: Python threads run while visforce computes."""

import threading

import visforce


def scenario(scenarios):
    # Long enough (about half a second) that thread start-up is noise beside it.
    return visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml", overrides={"simulation.duration": 60.0})


def test_a_python_thread_runs_while_run_computes(scenarios):
    sc = scenario(scenarios)
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        visforce.run(sc)
    finally:
        done.set()
        counter.join()
    # A call that held the GIL would let the counter run only in the interpreter's switch interval
    # before it (a few thousand ticks at most); released, it counts through the whole run.
    assert ticks > 100_000, ticks
