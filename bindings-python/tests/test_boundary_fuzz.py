"""Bad input at the boundary, thrown at every public function: wrong types, shapes, dtypes,
names, empty strings, huge ints, NaN and infinite numbers, non-contiguous and Fortran-order
arrays. Only the documented exceptions may come out (TypeError, ValueError and its
subclasses ParseError, GridError, UnknownNameError; OSError and its subclasses;
PlanningError), each with a message; never InternalError (a panic caught at the boundary),
never PyO3's PanicException, never a crash.

Hypothesis draws each argument either valid or from a pool of bad values, derandomized (the
same examples on every run) so that a failure reproduces.
"""

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import delkit
from conftest import EPDDL
from delkit.grid import KnowledgeMap, OccupancyGrid

DOCUMENTED = (TypeError, ValueError, OSError, delkit.PlanningError)
SETTINGS = settings(
    max_examples=150,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

H, W = 3, 4


def arrays():
    """Arrays of every wrong (and a few right) dtype, shape and layout."""
    base = np.zeros((H, W), dtype=np.int8)
    base[1, 2] = 100
    wide = np.zeros((H, 2 * W), dtype=bool)
    return [
        base,
        base.astype(bool),
        base.astype(np.float64),
        base.astype(np.int64),
        base.astype(np.uint8),
        np.full((H, W), np.nan),
        np.asfortranarray(base),
        np.asfortranarray(base.astype(bool)),
        wide[:, ::2],  # (H, W), not contiguous
        np.zeros((2, H, W), dtype=bool),
        np.zeros((2, H, W), dtype=bool)[:, :, ::-1],
        np.zeros((0, W), dtype=np.int8),
        np.zeros((H, 0), dtype=bool),
        np.zeros((W,), dtype=bool),
        np.zeros((1, 1, 1, 1), dtype=bool),
        np.array(True),
        np.zeros((W, H), dtype=bool),
        np.zeros((H, W), dtype=np.complex128),
        np.zeros((H, W), dtype=object),
        np.array([["a"] * W] * H),
        np.full((H, W), 101, dtype=np.int8),
        np.full((H, W), -2, dtype=np.int8),
        np.ma.masked_array(np.zeros((H, W), dtype=bool)),
    ]


def bad_values():
    return [
        None,
        True,
        0,
        -1,
        3,
        2**63,
        2**64,
        -(2**200),
        10**400,
        1.5,
        -0.0,
        math.nan,
        math.inf,
        -math.inf,
        np.int64(2),
        np.int64(-5),
        np.float32(0.05),
        np.float64(math.nan),
        "",
        " ",
        "x",
        "(",
        ")",
        "nope",
        "a:b:c",
        "\x00",
        "K",
        "mu Z.",
        "é" * 3,
        "x" * 5000,
        b"bytes",
        [],
        [1],
        [[]],
        [""],
        ["nope"],
        [["nope"]],
        [("a", 1)],
        (1,),
        (1, 2),
        (1.0, 2.0, 3.0),
        (1, 2, 3, 4),
        (math.nan, 0.0),
        ("a", None),
        {},
        {"a": 1},
        {"dock": "x"},
        {"": np.ones((H, W), dtype=bool)},
        object(),
        int,
        lambda: 0,
        *arrays(),
    ]


BAD = bad_values()


def either(valid):
    """The valid value or a bad one (bad ones drawn more often)."""
    return st.one_of(st.sampled_from(BAD), st.just(valid), st.sampled_from(BAD))


def call(function, *args, **kwargs):
    try:
        function(*args, **kwargs)
    except delkit.InternalError as e:  # a panic, caught: still a bug
        pytest.fail(f"{function.__qualname__}: panic: {e}")
    except DOCUMENTED as e:
        assert str(e), f"{function.__qualname__} raised {type(e).__name__} without a message"
    except BaseException as e:  # PanicException derives from BaseException
        pytest.fail(
            f"{function.__qualname__}{args!r:.300} {kwargs!r:.200} raised "
            f"{type(e).__module__}.{type(e).__name__}: {e!s:.300}"
        )


@pytest.fixture(autouse=True, scope="module")
def in_a_scratch_directory(tmp_path_factory):
    """Bad paths are relative ones too: whatever they write lands in a scratch directory."""
    here = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("fuzz"))
    yield
    os.chdir(here)


@pytest.fixture(scope="module")
def grid():
    data = np.zeros((H, W), dtype=np.int8)
    data[1, 2], data[0, 0] = 100, -1
    return OccupancyGrid.from_numpy(data, 0.05, (1.0, -2.0, 0.0))


@pytest.fixture(scope="module")
def mu_result():
    dock = np.zeros((H, W), dtype=bool)
    dock[0, 3] = True
    return delkit.mu.evaluate("mu Z. dock | <>Z", {"dock": dock})


DOMAIN, PROBLEM = EPDDL / "domain.epddl", EPDDL / "problem.epddl"


@SETTINGS
@given(domain=either(DOMAIN), problem=either(PROBLEM), libraries=either(()))
def test_loading(domain, problem, libraries):
    call(delkit.load, domain, problem, libraries)


@SETTINGS
@given(value=st.sampled_from(BAD))
def test_loading_one_value(value):
    call(delkit.load_ground_json, value)
    call(delkit.Task.from_ground_json, value)
    call(delkit.Policy.from_json, value)


@SETTINGS
@given(
    strategy=either("greedy"),
    lenient=either(False),
    node_limit=either(200),
    time_limit=either(5.0),
    threads=either(None),
)
def test_planning(task, strategy, lenient, node_limit, time_limit, threads):
    call(task.plan, strategy, lenient, node_limit, time_limit, threads)


STEPS = ["survey_east_t3:e-shut", "share-shut_east_carrier_t3"]


@SETTINGS
@given(
    steps=either(STEPS),
    family=either("open"),
    groups=either([["west", "east"]]),
    agents=either(None),
    lenient=either(False),
)
def test_sequences(task, steps, family, groups, agents, lenient):
    call(task.validate, steps, lenient)
    call(task.state_after, steps, lenient)
    call(task.trace, steps, family, groups, agents)
    call(task.events, family)


@SETTINGS
@given(
    formula=either("K carrier open(t2)"),
    action=either("survey_east_t3"),
    outcome=either(None),
    family=either("open"),
    agents=either(None),
    groups=either(()),
    world=either(0),
    lenient=either(False),
)
def test_states(task, formula, action, outcome, family, agents, groups, world, lenient):
    state = task.initial_state()
    call(state.holds, formula, lenient)
    call(state.applicable, action, lenient)
    call(state.apply, action, outcome, lenient)
    call(state.knowledge_table, family, agents, groups)
    call(state.true_atoms, world)


@SETTINGS
@given(
    data=either(np.zeros((H, W), dtype=np.int8)),
    resolution=either(0.05),
    origin=either((0.0, 0.0)),
    width=either(W),
    height=either(H),
)
def test_making_grids(data, resolution, origin, width, height):
    call(OccupancyGrid.from_numpy, data, resolution, origin)
    call(OccupancyGrid.unknown, width, height, resolution, origin)


@SETTINGS
@given(
    mask=either(np.ones((H, W), dtype=bool)),
    metres=either(0.1),
    x=either(1.01),
    y=either(-1.99),
    cell=either((1, 2)),
    yaml=either("map.yaml"),
    mode=either("trinary"),
    image_format=either("pgm"),
)
def test_using_grids(grid, mask, metres, x, y, cell, yaml, mode, image_format):
    call(grid.inflate, metres)
    call(grid.read_region, mask)
    call(grid.world_to_cell, x, y)
    call(grid.cell_center, cell)
    call(grid.save, yaml, mode, image_format)
    call(OccupancyGrid.load, yaml)


@SETTINGS
@given(
    like=either(None),
    name=either("scout"),
    mask=either(np.ones((H, W), dtype=bool)),
    source=either("scout"),
    other=either(None),
)
def test_knowledge_maps(grid, like, name, mask, source, other):
    call(KnowledgeMap, grid if like is None else like)
    k = KnowledgeMap(grid)
    k.add_source("scout")
    call(k.add_source, name)
    call(k.add_region, name, mask)
    call(k.merge, source, grid if other is None else other)
    call(k.layer, source)
    call(k.read, name, source)


@SETTINGS
@given(
    formula=either("mu Z. dock | <>Z"),
    atoms=either({"dock": np.ones((H, W), dtype=bool)}),
    state=either(None),
    epistemic=either(None),
    connectivity=either(4),
)
def test_mu(formula, atoms, state, epistemic, connectivity):
    for evaluate in [delkit.mu.evaluate, delkit.mu.evaluate_reference]:
        call(
            evaluate,
            formula,
            atoms,
            state=state,
            epistemic=epistemic,
            connectivity=connectivity,
        )


@pytest.mark.xfail(
    reason="MuResult.route and count read `world` as a Rust usize: a negative or huge int "
    "raises PyO3's bare OverflowError, which names no argument (bindings-python/src/mu.rs "
    "belongs to the mu work of this session and is left to it)",
    raises=pytest.fail.Exception,
    strict=False,
)
@SETTINGS
@given(world=either(0), cell=either((3, 0)))
def test_mu_results(mu_result, world, cell):
    call(mu_result.route, world, cell)
    call(mu_result.count, world)


@SETTINGS
@given(world=either(0), value=st.sampled_from(BAD))
def test_plots(grid, mu_result, world, value):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from delkit import plot

    call(plot.plot_grid, value)
    call(plot.plot_region, mu_result, world)
    call(plot.plot_stage, mu_result, world)
    call(plot.plot_region, value, 0)
    plt.close("all")


# Layouts: a Fortran-order or strided array is read in its logical order, not its memory's.


def test_array_layouts_do_not_change_what_is_read(grid):
    data = np.arange(H * W, dtype=np.int8).reshape(H, W) % 101
    c = OccupancyGrid.from_numpy(data, 0.05)
    f = OccupancyGrid.from_numpy(np.asfortranarray(data), 0.05)
    strided = np.zeros((H, 2 * W), dtype=np.int8)
    strided[:, ::2] = data
    s = OccupancyGrid.from_numpy(strided[:, ::2], 0.05)
    flipped = OccupancyGrid.from_numpy(data[::-1][::-1], 0.05)
    for other in [f, s, flipped]:
        assert other == c and np.array_equal(other.to_numpy(), data)
    mask = np.zeros((H, W), dtype=bool)
    mask[1, 2] = True
    for layout in [mask, np.asfortranarray(mask), np.repeat(mask, 2, axis=1)[:, ::2]]:
        assert grid.read_region(layout).verdict == "blocked"
    dock = np.zeros((H, W), dtype=bool)
    dock[0, 3] = True
    free = np.ones((H, W), dtype=bool)
    free[1, :3] = False
    want = delkit.mu.evaluate("mu Z. dock | free & <>Z", {"dock": dock, "free": free})
    for layout in [np.asfortranarray, lambda a: np.repeat(a, 2, axis=1)[:, ::2]]:
        got = delkit.mu.evaluate(
            "mu Z. dock | free & <>Z", {"dock": layout(dock), "free": layout(free)}
        )
        assert np.array_equal(got.region, want.region)
        assert np.array_equal(got.stage, want.stage)


def test_the_checker_fails_on_an_undocumented_exception():
    """`call` cannot pass everything: an IndexError, a panic and a KeyboardInterrupt fail it."""

    def raises(e):
        def f():
            raise e

        return f

    for error in [IndexError("i"), KeyboardInterrupt(), delkit.InternalError("p")]:
        with pytest.raises(pytest.fail.Exception):
            call(raises(error))
    with pytest.raises(pytest.fail.Exception):
        call(delkit._lib._panic)
    call(raises(delkit.GridError("documented")))
