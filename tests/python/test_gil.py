"""The long calls release the GIL: Python threads run while visforce computes."""

import threading
import time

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


def test_two_threads_run_in_less_time_than_one_after_the_other(scenarios):
    sc = scenario(scenarios)
    visforce.run(sc)  # warm: the first call pays for loading

    def sequential():
        start = time.perf_counter()
        visforce.run(sc)
        visforce.run(sc)
        return time.perf_counter() - start

    def parallel():
        threads = [threading.Thread(target=visforce.run, args=(sc,)) for _ in range(2)]
        start = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        return time.perf_counter() - start

    # The best of three of each, so that one disturbed measurement does not decide. This test runs
    # alone (RUN_SERIAL): on two cores, the ratio of two threads to one after the other is about
    # 0.5 when the GIL is released and 1 or more when it is held.
    ratio = min(parallel() for _ in range(3)) / min(sequential() for _ in range(3))
    print(f"two threads / one after the other: {ratio:.3f}")
    assert ratio < 1.0, ratio
