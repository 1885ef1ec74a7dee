"""The progress= keyword of visforce.tune, certify, margins and run_many: progress(done, total) after
each unit of work, done counting up (by one, except tune's last call) to total at the last call; the
results are the same with it as without."""

import pytest

import visforce


def recorded():
    calls = []
    return calls, lambda done, total: calls.append((done, total))


def assert_counts_up_to_total(calls, total=None, by_one=True):
    assert calls, "progress was never called"
    done = [d for d, _ in calls]
    if by_one:
        assert done == list(range(1, len(calls) + 1)), "done counts up by one"
    else:
        assert done[0] >= 1 and all(a <= b for a, b in zip(done, done[1:])), "done never decreases"
    assert calls[-1][0] == calls[-1][1], "the last call has done == total"
    assert all(d <= t for d, t in calls)
    if total is not None:
        assert calls[-1][1] == total


def test_margins_reports_every_cell_of_the_map(scenarios):
    sc = visforce.Scenario.load(scenarios / "camera_30hz.yaml",
                                overrides={"analysis.margins.n_rates": 3, "analysis.margins.n_latencies": 4})
    calls, progress = recorded()
    got = visforce.margins(sc, progress=progress)
    assert_counts_up_to_total(calls, total=len(got.map["rho"]))
    assert got == visforce.margins(sc)


def test_certify_reports_both_loops_probes(scenarios):
    # 2 frequencies x 3 channels per loop, the known loop's then the unknown's, of 2 s each (the
    # default family's 0.01 Hz probes last 300 s).
    sc = visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml",
                                overrides={"analysis.worst_case.frequencies": 2,
                                           "analysis.worst_case.frequency_range": [1, 10],
                                           "analysis.worst_case.cycles": 1, "analysis.region.n": [5, 5],
                                           "simulation.duration": 1.0})
    calls, progress = recorded()
    got = visforce.certify(sc, progress=progress)
    assert_counts_up_to_total(calls, total=2 * 2 * 3)
    assert got == visforce.certify(sc)


def test_tune_reports_every_evaluation(scenarios):
    sc = visforce.Scenario.load(scenarios / "paper_l2_gain_a.yaml", overrides={"analysis.region.n": [5, 5]})
    calls, progress = recorded()
    got = visforce.tune(sc, progress=progress)
    # The last call may repeat the last evaluation's done, with total brought down to it (NLopt
    # stopped before the evaluations planned).
    assert_counts_up_to_total(calls, total=got.evaluations, by_one=False)
    assert calls[-1][0] == calls[-2][0] or calls[-1][0] == calls[-2][0] + 1
    assert got.to_dict() == visforce.tune(sc).to_dict()


def test_run_many_reports_every_run(scenarios):
    runs = [visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides={"simulation.duration": d})
            for d in (0.1, 0.2, 0.3)]
    calls, progress = recorded()
    got = visforce.run_many(runs, threads=2, progress=progress)
    assert_counts_up_to_total(calls, total=3)
    assert [len(r.t) for r in got] == [len(r.t) for r in visforce.run_many(runs)]


def test_an_exception_in_progress_is_raised_after_the_work(scenarios):
    def fail(done, total):
        raise RuntimeError("stop")

    sc = visforce.Scenario.load(scenarios / "paper_stability.yaml", overrides={"simulation.duration": 0.1})
    with pytest.raises(RuntimeError, match="stop"):
        visforce.run_many([sc, sc], progress=fail)


def test_progress_must_be_callable(scenarios):
    with pytest.raises(TypeError, match="progress"):
        visforce.margins(scenarios / "camera_30hz.yaml", progress=3)
