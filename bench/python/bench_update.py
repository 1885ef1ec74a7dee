"""The cost of one PassivityController.update call from Python (issue 14: overhead <= 2 µs).

    PYTHONPATH=build/python python3 bench/python/bench_update.py [calls]

Each row is the median over REPEATS runs of `calls` calls (default 200000) in a plain for loop,
timed with time.perf_counter, in ns per call including the loop. The floors: the loop itself, an
empty Python function and visforce's no-op pybind11 function with update()'s five arguments. The
C++ row is PassivityController::update alone, timed in C++; "overhead" is update() from Python
minus the loop and minus that.
"""

import pathlib
import statistics
import sys
import time

import numpy as np

import visforce
from visforce import _visforce

REPEATS = 7


def per_call_ns(call, args, calls):
    """(median, min) ns per call(*args) over REPEATS loops of `calls` calls."""
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(calls):
            call(*args)
        times.append((time.perf_counter() - start) / calls * 1e9)
    return statistics.median(times), min(times)


def empty_loop_ns(calls):
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(calls):
            pass
        times.append((time.perf_counter() - start) / calls * 1e9)
    return statistics.median(times), min(times)


def python_empty(q, dq, F, f, t):
    pass


def main():
    calls = int(sys.argv[1]) if len(sys.argv) > 1 else 200_000
    sc = visforce.Scenario.load(pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "paper_stability.yaml")
    ctrl = visforce.PassivityController(sc)
    arm = visforce.TwoLinkArm.from_scenario(sc)
    # A measurement off the equilibrium, so that no term of (19) is zero.
    q, dq = np.array([1.5, -1.4]), np.array([0.1, -0.2])
    F, f, t = np.array([12.0, 0.0]), np.array([-40.0, 250.0]), 0.25
    arrays = (q, dq, F, f, t)
    lists = tuple(x.tolist() if isinstance(x, np.ndarray) else x for x in arrays)
    tuples = tuple(tuple(x) if isinstance(x, list) else x for x in lists)
    float32 = tuple(x.astype(np.float32) if isinstance(x, np.ndarray) else x for x in arrays)

    loop = empty_loop_ns(calls)
    cxx_times = [ctrl._time_update(*arrays, calls) for _ in range(REPEATS)]
    cxx = statistics.median(cxx_times), min(cxx_times)
    rows = [
        ("empty for loop", loop),
        ("empty Python function, 5 args", per_call_ns(python_empty, arrays, calls)),
        ("pybind11 no-op (_noop), 5 args", per_call_ns(_visforce._noop, arrays, calls)),
        ("update, float64 arrays", per_call_ns(ctrl.update, arrays, calls)),
        ("update, lists", per_call_ns(ctrl.update, lists, calls)),
        ("update, tuples", per_call_ns(ctrl.update, tuples, calls)),
        ("update, float32 arrays (converted)", per_call_ns(ctrl.update, float32, calls)),
        ("update, keywords", per_call_ns(lambda: ctrl.update(q=q, dq=dq, force=F, image=f, t=t), (), calls)),
        ("output (dict of 7 arrays)", per_call_ns(ctrl.output, arrays, calls)),
        ("TwoLinkArm.mass_matrix", per_call_ns(arm.mass_matrix, (q,), calls)),
        ("C++ PassivityController::update alone", cxx),
    ]
    update_ns = rows[3][1]
    overhead = tuple(u - l - c for u, l, c in zip(update_ns, loop, cxx))
    floor = tuple(n - l for n, l in zip(rows[2][1], loop))
    rows += [("overhead of update from Python", overhead), ("... of which the pybind11 floor", floor)]
    width = max(len(name) for name, _ in rows)
    print(f"visforce {visforce.__version__}: {calls} calls x {REPEATS} repeats, ns per call (loop included)")
    print(f"  {'':<{width}}  {'median':>8}  {'min':>8}")
    for name, (median, least) in rows:
        print(f"  {name:<{width}}  {median:8.1f}  {least:8.1f}")
    print("  (overhead: update with float64 arrays - empty loop - C++ update; floor: no-op - empty loop)")
    print(f"issue 14 asks for an overhead <= 2000 ns: {'met' if overhead[0] <= 2000 else 'NOT met'} (median)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
