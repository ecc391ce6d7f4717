"""delkit.mu from Python: the fast evaluator agrees with the reference Kleene iteration on
random floors, routes follow decreasing stages, and the report's route appears exactly when
the carrier knows its bay is open."""

import gc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import delkit

REACH = "mu Z. dock | safe & <>Z"


def test_stages_on_a_line():
    dock = np.array([[True, False, False]])
    safe = np.ones((1, 3), dtype=bool)
    r = delkit.mu.evaluate(REACH, {"dock": dock, "safe": safe})
    assert r.region.shape == (1, 1, 3) and r.region.dtype == np.bool_
    assert r.stage.dtype == np.int32 and r.stage.tolist() == [[[1, 2, 3]]]
    assert (r.iterations, r.kind, r.designated) == (3, "mu", [0])
    assert r.route(0, (2, 0)) == [(2, 0), (1, 0), (0, 0)]
    assert repr(r) == "MuResult(worlds=1, height=1, width=3, iterations=3, cells=[3])"


def test_results_are_read_only():
    r = delkit.mu.evaluate(REACH, {"dock": np.ones((2, 2), bool), "safe": np.ones((2, 2), bool)})
    with pytest.raises(ValueError):
        r.region[0, 0, 0] = False
    assert r.region is r.region  # the same array each time, hence read-only
    # The arrays are views of buffers that were the evaluator's vectors (handed over without a
    # copy); the buffers are read-only too, so no view of them can change what `route` reads.
    for array in (r.region, r.stage):
        assert array.base is not None and not array.base.flags.writeable
        with pytest.raises(ValueError):
            array.base[0] = array.base[0]


def test_arrays_outlive_their_result():
    dock = np.zeros((3, 40), bool)
    dock[0, 0] = True
    r = delkit.mu.evaluate(REACH, {"dock": dock, "safe": np.ones((3, 40), bool)})
    region, stage = r.region, r.stage
    expected = stage.copy()
    del r
    gc.collect()
    # Buffers of the same size made now must not land in the arrays' memory.
    for _ in range(3):
        delkit.mu.evaluate(REACH, {"dock": dock, "safe": np.ones((3, 40), bool)}).stage
    assert np.array_equal(stage, expected) and region.all()
    assert stage[0, 2, 39] == 1 + 2 + 39


def assert_same(fast, slow):
    assert np.array_equal(fast.region, slow.region)
    assert np.array_equal(fast.stage, slow.stage)
    assert fast.iterations == slow.iterations and fast.kind == slow.kind


FORMULAS = [
    REACH,
    "mu Z. dock | (free | bay & kopen) & <>Z",
    "nu Y. safe & <>Y",
    "mu Z. dock | safe & []Z",
    "nu Y. (mu Z. dock | safe & <>Z) & (free | <>Y)",
    "K[carrier] (mu Z. dock | safe & <>Z)",
]


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    height=st.integers(1, 14),
    width=st.integers(1, 14),
    formula=st.sampled_from(FORMULAS),
    connectivity=st.sampled_from([4, 8]),
)
def test_fast_equals_reference_on_random_floors(task, seed, height, width, formula, connectivity):
    rng = np.random.default_rng(seed)
    state = task.initial_state().apply("survey_east_t3", "e-shut").apply("share-shut_east_carrier_t3")
    worlds = state.worlds
    atoms = {
        "dock": rng.random((height, width)) < 0.1,
        "free": rng.random((height, width)) < 0.6,
        "bay": rng.random((height, width)) < 0.2,
        # Safe differs per world, as a map read in each world would.
        "safe": rng.random((worlds, height, width)) < 0.7,
    }
    kwargs = dict(state=state, epistemic={"kopen": "K carrier !open(t3)"}, connectivity=connectivity)
    fast = delkit.mu.evaluate(formula, atoms, **kwargs)
    slow = delkit.mu.evaluate_reference(formula, atoms, **kwargs)
    assert_same(fast, slow)
    assert fast.region.shape == (worlds, height, width)
    if fast.kind == "mu":
        for w in range(worlds):
            ys, xs = np.nonzero(fast.region[w])
            for x, y in list(zip(xs.tolist(), ys.tolist()))[:3]:
                route = fast.route(w, (x, y))
                stages = [int(fast.stage[w, cy, cx]) for cx, cy in route]
                assert stages == list(range(stages[0], 0, -1))


def report_floor():
    """A 9 x 7 floor: the carrier at the bottom, the dock at the top, a wall across row 3 with
    one bay (x = 4) that no map shows free: only K_carrier open(t2) makes it safe."""
    height, width = 7, 9
    free = np.ones((height, width), dtype=bool)
    free[3, :] = False
    bay = np.zeros((height, width), dtype=bool)
    bay[3, 4] = True
    dock = np.zeros((height, width), dtype=bool)
    dock[6, :] = True
    return {"dock": dock, "free": free, "bay": bay}


def test_route_exists_exactly_when_the_carrier_knows(task):
    formula = "mu Z. dock | (free | bay & kopen) & <>Z"
    epistemic = {"kopen": "K carrier open(t2)"}
    s = task.initial_state()
    steps = [("survey_east_t3", "e-shut"), ("share-shut_east_carrier_t3", None),
             ("survey_west_t1", "e-shut"), ("share-shut_west_carrier_t1", None)]
    known = []
    for action, event in steps:
        s = s.apply(action, event)
        r = delkit.mu.evaluate(formula, report_floor(), state=s, epistemic=epistemic)
        carrier_reaches = bool(r.designated_region()[0, 4])
        assert carrier_reaches == s.holds("K carrier open(t2)")
        known.append(carrier_reaches)
    assert known == [False, False, False, True]
    route = r.route(r.designated[0], (4, 0))
    assert route[0] == (4, 0) and (4, 3) in route and route[-1][1] == 6
    assert len(route) == 7  # straight up through the bay: a shortest path
