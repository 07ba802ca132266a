"""The GIL is released: two solvers in two Python threads give what they give one after the other;
a solver reused 100 times does not grow the process; a C-contiguous float64 density is not copied."""
import threading
import time
import tracemalloc

import numpy as np

import diskgrav
from conftest import random_density


def make_and_solve(n, sigma, results, key):
    s = diskgrav.CartesianSolver(n, n, 1.0 / n, 1.0 / n, planner="estimate", threads=1)
    phi = None
    for _ in range(5):
        phi = s.solve(sigma)
    results[key] = (phi, s.accelerations())


def test_two_solvers_in_two_threads_equal_one_after_the_other():
    sigmas = {"a": random_density(96, 96, 1), "b": random_density(80, 80, 2)}
    sequential, parallel = {}, {}
    for key, sigma in sigmas.items():
        make_and_solve(sigma.shape[0], sigma, sequential, key)
    threads = [threading.Thread(target=make_and_solve, args=(s.shape[0], s, parallel, k)) for k, s in sigmas.items()]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for key in sigmas:
        assert np.array_equal(parallel[key][0], sequential[key][0])
        assert np.array_equal(parallel[key][1][0], sequential[key][1][0])


def test_the_gil_is_released_while_planning_and_solving():
    # With the GIL held, no main-thread bytecode runs in the middle third of a construction or a solve
    # (the switches into and out of C take up to ~20 ms on a loaded machine: a GIL-holding builtin such
    # as sum(range(10**7)) leaves ticks only there); released, the main thread runs throughout.
    n, intervals = 2048, []
    sigma = random_density(n, n)

    def work():
        t = time.perf_counter()
        s = diskgrav.CartesianSolver(n, n, 1.0 / n, 1.0 / n, planner="estimate")
        intervals.append((t, time.perf_counter()))
        for _ in range(2):
            t = time.perf_counter()
            s.solve(sigma)
            intervals.append((t, time.perf_counter()))

    ticks = []
    worker = threading.Thread(target=work)
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    ticks = np.array(ticks)
    long_calls = [(a, b) for a, b in intervals if b - a > 0.06]
    assert long_calls, "the calls were too short to tell"
    inside = sum(int(np.sum((ticks > a + (b - a) / 3) & (ticks < b - (b - a) / 3))) for a, b in long_calls)
    assert inside > 0


def resident_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def test_a_solver_reused_100_times_does_not_grow():
    n = 128
    s = diskgrav.CartesianSolver(n, n, 1.0 / n, 1.0 / n, planner="estimate")
    sigma = random_density(n, n)
    for _ in range(10):
        s.solve(sigma)
        s.accelerations()
    before = resident_bytes()
    for _ in range(100):
        s.solve(sigma)  # a new 128 KiB result each time, released by Python
        s.accelerations()
        s.interpolate(np.full(10, 0.5), np.full(10, 0.5))
    growth = resident_bytes() - before
    assert growth < 2 * 2**20, f"resident set grew by {growth} bytes over 100 solves"


def test_a_float64_density_is_read_in_place():
    n = 256
    s = diskgrav.CartesianSolver(n, n, 1.0 / n, 1.0 / n, planner="estimate")
    sigma, out = random_density(n, n), np.empty((n, n))
    s.solve(sigma, out=out)
    tracemalloc.start()
    s.solve(sigma, out=out)
    in_place = tracemalloc.get_traced_memory()[1]
    tracemalloc.reset_peak()
    s.solve(sigma.astype(np.float32), out=out)  # converted once: one 512 KiB float64 copy
    converted = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert in_place < 64 * 1024
    assert converted >= n * n * 8


def test_a_float32_density_is_read_in_place_by_a_single_precision_solver():
    n = 256
    s = diskgrav.CartesianSolver(n, n, 1.0 / n, 1.0 / n, precision="single", planner="estimate")
    sigma32, out = random_density(n, n).astype(np.float32), np.empty((n, n))
    ref = s.solve(sigma32.astype(np.float64))  # the float64 path: the same values, widened
    s.solve(sigma32, out=out)
    tracemalloc.start()
    s.solve(sigma32, out=out)
    in_place = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert in_place < 64 * 1024, f"{in_place} bytes allocated: the float32 array was copied"
    assert np.array_equal(out, ref)  # float32 values load into the float32 transform unchanged
