"""visforce.run of paper_stability from Python against the same run in C++ (run_scenario).

    PYTHONPATH=build-bench/python python3 bench/python/bench_run.py [bench/results.json]

The C++ figure is BM_PaperStabilityRunScenario's median from Google Benchmark's JSON output (make
bench writes it first); the Python figure is the median of visforce.run over 150 calls. The
difference is what the package adds: the GIL's release, one pass over the samples (−0 to +0), the
Run object and its read-only numpy views of the C++ samples (strided, nothing copied). No per-sample Python object is made. Then two Python threads each
calling visforce.run (paper_l2_gain_a, 60 s) against the two calls one after the other, best of
three each: about 0.5 on two idle cores when the calls compute in parallel, 1 or more when they
are serialised (tests/python/test_gil.py checks that the GIL is released, without timing).
"""

import json
import pathlib
import statistics
import sys
import threading
import time

import visforce

SOURCE = pathlib.Path(__file__).resolve().parents[2]


def median_seconds(call, repeats=150):
    call()  # warm: the first call loads and allocates
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def two_threads_ratio():
    sc = visforce.Scenario.load(SOURCE / "scenarios" / "paper_l2_gain_a.yaml", overrides={"simulation.duration": 60.0})
    visforce.run(sc)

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

    return min(parallel() for _ in range(3)) / min(sequential() for _ in range(3))


def main():
    results = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else SOURCE / "bench" / "results.json"
    sc = visforce.Scenario.load(SOURCE / "scenarios" / "paper_stability.yaml")
    python_s = median_seconds(lambda: visforce.run(sc))
    cxx_ms = None
    if results.is_file():
        for b in json.loads(results.read_text())["benchmarks"]:
            if b["name"] == "BM_PaperStabilityRunScenario_median":
                cxx_ms = b["real_time"] if b["time_unit"] == "ms" else None
    print(f"visforce.run(paper_stability) from Python: {python_s * 1e3:.3f} ms (median of 150)")
    print(f"two threads calling visforce.run / the two calls one after the other: {two_threads_ratio():.3f}")
    if cxx_ms is None:
        print(f"  C++ run_scenario: no BM_PaperStabilityRunScenario_median in {results}; run make bench")
        return 0
    print(f"run_scenario(paper_stability) in C++:     {cxx_ms:.3f} ms (Google Benchmark, median)")
    print(f"Python / C++: {python_s * 1e3 / cxx_ms:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
