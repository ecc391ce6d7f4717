"""The cost of calling the mu evaluator from Python, arrays included.

The query of del-mu's criterion benchmark (benches/benches/mu.rs): mu Z. dock | (free | bay &
kopen) & <>Z on its 310 x 510 floors with 3 worlds. For each floor, alternately: the whole
Python call (numpy atoms in, checked and packed; the region and stage arrays out, which
are made on first access, so the timing reads both) and the same
evaluation timed inside Rust on a domain built once (`delkit._lib.mu._time_rust_evaluate`), both in
this process, so that both see the same machine load. Prints the minimum and the median of
each and the ratio of the minima (the least disturbed by other processes).

    .venv/bin/python bindings-python/bench/mu_overhead.py [runs]

On a loaded machine wall times are noise; instruction counts are not. Run one call under
callgrind, collecting only inside the bindings' mu module, and compare the program total
(the call: atoms in, evaluation, both arrays out) with the inclusive count of
`del_mu::eval::Evaluator::evaluate` (the same call in Rust):

    valgrind --tool=callgrind --collect-atstart=no --toggle-collect='delkit_python::mu::*' \
        .venv/bin/python bindings-python/bench/mu_overhead.py --once warehouse
    callgrind_annotate --inclusive=yes callgrind.out.* | grep -E 'TOTALS|Evaluator::evaluate'
"""

import statistics
import sys
import time
from pathlib import Path

import numpy as np

import delkit

WIDTH, HEIGHT = 310, 510
FORMULA = "mu Z. dock | (free | bay & kopen) & <>Z"
REPO = Path(__file__).resolve().parents[2]


def dock():
    d = np.zeros((HEIGHT, WIDTH), dtype=bool)
    d[HEIGHT - 4 :, :4] = True
    return d


def open_floor():
    return dock(), np.ones((HEIGHT, WIDTH), dtype=bool), np.zeros((HEIGHT, WIDTH), dtype=bool)


def maze_floor():
    y, x = np.mgrid[0:HEIGHT, 0:WIDTH]
    wall_row = (y % 30 == 28) | (y % 30 == 29)
    gap = np.where((y // 30) % 2 == 0, x >= WIDTH - 6, x < 6)
    return dock(), ~wall_row | gap, np.zeros((HEIGHT, WIDTH), dtype=bool)


def warehouse_floor():
    y, x = np.mgrid[0:HEIGHT, 0:WIDTH]
    block = (y >= 240) & (y < 280)
    in_bay = block & (((x >= 40) & (x < 66)) | ((x >= 142) & (x < 168)) | ((x >= 244) & (x < 270)))
    lane = (x >= 140) & (x < 170)
    storage = ~((y >= 220) & (y <= 300)) & (y % 24 < 6) & (x >= 10) & (x < WIDTH - 10) & ~lane
    shelving = block & ((y - 240) % 10 < 7)
    rack = storage | (shelving & ~in_bay)
    return dock(), ~rack & ~in_bay, in_bay


def main(runs):
    epddl = REPO / "examples" / "pass-through" / "epddl"
    task = delkit.load(epddl / "domain.epddl", epddl / "problem.epddl")
    state = task.initial_state()
    for action, event in [("survey_east_t3", "e-shut"), ("share-shut_east_carrier_t3", None),
                          ("survey_west_t1", "e-shut"), ("share-shut_west_carrier_t1", None)]:
        state = state.apply(action, event)
    assert state.worlds == 3
    epistemic = {"kopen": "K carrier open(t2)"}
    print(f"mu query on {WIDTH} x {HEIGHT} x {state.worlds} worlds, {runs} alternating runs; "
          "minimum (median) in ms")
    print(f"{'floor':<10} {'iters':>6} {'python':>15} {'(no arrays)':>15} {'rust':>15} "
          f"{'python/rust':>12}")
    ratios = []
    for name, make in [("open", open_floor), ("maze", maze_floor), ("warehouse", warehouse_floor)]:
        d, free, bay = make()
        atoms = {"dock": d, "free": free, "bay": bay}
        python_times, bare_times, rust_times = [], [], []
        result = delkit.mu.evaluate(FORMULA, atoms, state=state, epistemic=epistemic)
        for _ in range(runs):
            start = time.perf_counter()
            result = delkit.mu.evaluate(FORMULA, atoms, state=state, epistemic=epistemic)
            bare = time.perf_counter() - start
            region, stage = result.region, result.stage
            python_times.append(time.perf_counter() - start)
            bare_times.append(bare)
            assert region.shape == stage.shape == (state.worlds, HEIGHT, WIDTH)
            del result, region, stage
            rust_times.append(
                delkit._lib.mu._time_rust_evaluate(FORMULA, atoms, state=state, epistemic=epistemic, runs=1)
            )
        cell = lambda times: f"{min(times) * 1e3:.3f} ({statistics.median(times) * 1e3:.3f})"
        ratio = min(python_times) / min(rust_times)
        ratios.append(ratio)
        print(f"{name:<10} {delkit.mu.evaluate(FORMULA, atoms, state=state, epistemic=epistemic).iterations:>6} "
              f"{cell(python_times):>15} {cell(bare_times):>15} {cell(rust_times):>15} {ratio:>12.3f}")
    return ratios


def once(name):
    """One evaluation and both arrays, for callgrind."""
    epddl = REPO / "examples" / "pass-through" / "epddl"
    task = delkit.load(epddl / "domain.epddl", epddl / "problem.epddl")
    state = task.state_after(["survey_east_t3:e-shut", "share-shut_east_carrier_t3",
                              "survey_west_t1:e-shut", "share-shut_west_carrier_t1"])
    d, free, bay = {"open": open_floor, "maze": maze_floor, "warehouse": warehouse_floor}[name]()
    result = delkit.mu.evaluate(FORMULA, {"dock": d, "free": free, "bay": bay}, state=state,
                                epistemic={"kopen": "K carrier open(t2)"})
    print(name, result.iterations, result.region.shape, result.stage.dtype)


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--once":
        once(sys.argv[2])
    else:
        main(int(sys.argv[1]) if len(sys.argv) > 1 else 31)
