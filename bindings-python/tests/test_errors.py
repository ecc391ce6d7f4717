"""Every error mapping: each bad input raises the documented exception with a message that
says what was expected, and nothing of the Rust side panics (a panic would surface as
delkit.InternalError, or as PyO3's PanicException, and fail these tests)."""

import json

import numpy as np
import pytest

import delkit
from conftest import EPDDL
from delkit.grid import KnowledgeMap, OccupancyGrid

PROBLEM = EPDDL / "problem.epddl"

BAD_DOMAIN = """(define (domain bad)
  (:requirements :typing)
  (:predicates (open ?t - tunnel)
  (:action go :parameters (?t) 42))
"""


def test_exception_hierarchy():
    assert issubclass(delkit.ParseError, ValueError)
    assert issubclass(delkit.PlanningError, RuntimeError)
    assert issubclass(delkit.GridError, ValueError)
    assert issubclass(delkit.UnknownNameError, ValueError)
    assert issubclass(delkit.InternalError, RuntimeError)


def test_malformed_epddl_file(tmp_path):
    path = tmp_path / "bad.epddl"
    path.write_text(BAD_DOMAIN)
    with pytest.raises(delkit.ParseError) as raised:
        delkit.load(path, PROBLEM)
    e = raised.value
    # `:action` on line 4, column 4, where the unclosed predicates list expects a name.
    assert (e.file, e.line, e.column) == (str(path), 4, 4)
    assert f"{path}:4:4: error:" in str(e) and "predicate name" in str(e)
    assert e.diagnostics and e.diagnostics[0].startswith(f"{path}:4:4")


def test_malformed_epddl_text():
    with pytest.raises(delkit.ParseError) as raised:
        delkit.load(BAD_DOMAIN, PROBLEM)
    e = raised.value
    assert (e.file, e.line, e.column) == (None, 4, 4) and str(e).startswith("<domain>:4:4")


def test_type_errors_in_epddl(tmp_path):
    # Parses, but names an undeclared type: the type check's error, with its place.
    text = (EPDDL / "domain.epddl").read_text().replace("?t - tunnel", "?t - tunel", 1)
    path = tmp_path / "domain.epddl"
    path.write_text(text)
    with pytest.raises(delkit.ParseError) as raised:
        delkit.load(path, PROBLEM)
    assert raised.value.file == str(path) and raised.value.line >= 1
    assert "tunel" in str(raised.value)


def test_missing_files(tmp_path):
    with pytest.raises(FileNotFoundError) as raised:
        delkit.load(tmp_path / "nope.epddl", PROBLEM)
    assert raised.value.filename == str(tmp_path / "nope.epddl")
    assert "(os error" not in str(raised.value)
    with pytest.raises(FileNotFoundError):
        delkit.load_ground_json(tmp_path / "nope.json")
    with pytest.raises(FileNotFoundError):
        OccupancyGrid.load(tmp_path / "nope.yaml")
    (tmp_path / "m.yaml").write_text("image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    with pytest.raises(FileNotFoundError) as raised:
        OccupancyGrid.load(tmp_path / "m.yaml")
    assert raised.value.filename.endswith("missing.pgm")
    with pytest.raises(IsADirectoryError):
        delkit.load(tmp_path, PROBLEM)


def test_bad_ground_json(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text("{ not json")
    with pytest.raises(delkit.ParseError, match="ground JSON") as raised:
        delkit.load_ground_json(path)
    assert raised.value.file == str(path)
    path.write_text(json.dumps({"agents": ["a"]}))
    with pytest.raises(delkit.ParseError):
        delkit.load_ground_json(path)


def test_bad_map_yaml(tmp_path):
    fields = "origin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: oops\n" + fields)
    with pytest.raises(delkit.ParseError) as raised:
        OccupancyGrid.load(tmp_path / "m.yaml")
    e = raised.value
    assert (e.file, e.line, e.column) == (str(tmp_path / "m.yaml"), 2, 13)
    assert "resolution" in str(e) and "oops" in str(e)
    # Broken YAML: the parser's place.
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: [oops\n")
    with pytest.raises(delkit.ParseError) as raised:
        OccupancyGrid.load(tmp_path / "m.yaml")
    assert raised.value.line == 2 and raised.value.file == str(tmp_path / "m.yaml")


def test_formulas_that_do_not_parse(task):
    s = task.initial_state()
    with pytest.raises(delkit.ParseError) as raised:
        s.holds("K carrier (open(t2)")
    assert (raised.value.line, raised.value.column) == (1, 20) and "expected `)`" in str(raised.value)
    with pytest.raises(delkit.ParseError, match="unknown atom|atom"):
        s.holds("K carrier open(t9)")
    with pytest.raises(delkit.ParseError, match="agent"):
        s.holds("K nobody open(t2)")
    with pytest.raises(delkit.ParseError) as raised:
        delkit.mu.evaluate("mu Z. dock |", {"dock": np.ones((2, 2), bool)})
    assert (raised.value.line, raised.value.column) == (1, 13)
    with pytest.raises(delkit.ParseError):
        delkit.mu.evaluate("x", {"x": np.ones((2, 2), bool)}, state=s, epistemic={"k": "K (("})


def test_unknown_names(task):
    s = task.initial_state()
    with pytest.raises(delkit.UnknownNameError, match="unknown action `fly`"):
        s.apply("fly")
    with pytest.raises(delkit.UnknownNameError, match="e-open, e-shut"):
        s.apply("survey_east_t3", "e-maybe")
    with pytest.raises(delkit.UnknownNameError, match="fly"):
        task.validate(["fly"])
    with pytest.raises(delkit.UnknownNameError, match="step 2"):
        task.trace(["survey_east_t3:e-shut", "fly"], "open")
    with pytest.raises(delkit.UnknownNameError, match="the agents are"):
        s.knowledge_table("open", agents=["nobody"])
    with pytest.raises(delkit.UnknownNameError, match="no atom has that predicate"):
        s.knowledge_table("closed")
    with pytest.raises(delkit.UnknownNameError, match="unknown atom"):
        delkit.mu.evaluate("mu Z. dock | nope", {"dock": np.ones((2, 2), bool)})
    with pytest.raises(delkit.UnknownNameError):
        s.true_atoms("no-such-world")
    grid = OccupancyGrid.unknown(2, 2, 0.1)
    knowledge = KnowledgeMap(grid)
    knowledge.add_source("west")
    with pytest.raises(delkit.UnknownNameError, match="the sources are: west"):
        knowledge.merge("east", grid)
    with pytest.raises(delkit.UnknownNameError):
        knowledge.merge(5, grid)
    with pytest.raises(delkit.UnknownNameError, match="region"):
        knowledge.read("t9")


def test_wrong_dtypes_and_shapes(task):
    ones = np.ones((3, 4), dtype=bool)
    with pytest.raises(TypeError, match="dtype bool, got dtype int64"):
        delkit.mu.evaluate("dock", {"dock": np.ones((3, 4), dtype=np.int64)})
    with pytest.raises(TypeError, match="numpy array"):
        delkit.mu.evaluate("dock", {"dock": [[True]]})
    with pytest.raises(TypeError, match="dict"):
        delkit.mu.evaluate("dock", [ones])
    with pytest.raises(ValueError, match=r"got shape \(4,\)"):
        delkit.mu.evaluate("dock", {"dock": np.ones(4, dtype=bool)})
    with pytest.raises(ValueError, match=r"like atoms\[\"dock\"\]"):
        delkit.mu.evaluate("dock & free", {"dock": ones, "free": np.ones((4, 3), bool)})
    with pytest.raises(ValueError, match="one per world"):
        delkit.mu.evaluate("dock", {"dock": np.ones((2, 3, 4), bool)}, state=task.initial_state())
    with pytest.raises(ValueError, match="at least one atom"):
        delkit.mu.evaluate("true", {})
    with pytest.raises(ValueError, match="connectivity"):
        delkit.mu.evaluate("dock", {"dock": ones}, connectivity=6)
    with pytest.raises(ValueError, match="need a state"):
        delkit.mu.evaluate("dock", {"dock": ones}, epistemic={"k": "K carrier open(t2)"})
    with pytest.raises(TypeError, match="dtype int8, got dtype float64"):
        OccupancyGrid.from_numpy(np.zeros((2, 2)), 0.1)
    with pytest.raises(ValueError, match=r"\(height, width\)"):
        OccupancyGrid.from_numpy(np.zeros((2, 2, 2), dtype=np.int8), 0.1)
    with pytest.raises(TypeError, match="origin"):
        OccupancyGrid.from_numpy(np.zeros((2, 2), dtype=np.int8), 0.1, origin="here")
    grid = OccupancyGrid.unknown(4, 3, 0.1)
    with pytest.raises(ValueError, match=r"expected shape \(3, 4\)"):
        grid.read_region(np.ones((4, 3), dtype=bool))
    with pytest.raises(TypeError, match="dtype bool"):
        grid.read_region(np.ones((3, 4), dtype=np.uint8))


def test_bad_values():
    with pytest.raises(delkit.GridError, match="out of range"):
        OccupancyGrid.from_numpy(np.full((2, 2), 101, dtype=np.int8), 0.1)
    with pytest.raises(delkit.GridError, match="resolution"):
        OccupancyGrid.from_numpy(np.zeros((2, 2), dtype=np.int8), -0.1)
    grid = OccupancyGrid.unknown(2, 2, 0.1)
    with pytest.raises(ValueError, match="metres"):
        grid.inflate(float("nan"))
    with pytest.raises(ValueError, match="mode"):
        grid.save("/tmp/x.yaml", mode="fancy")
    knowledge = KnowledgeMap(grid)
    knowledge.add_source("west")
    with pytest.raises(delkit.GridError, match="resolution|geometr"):
        knowledge.merge("west", OccupancyGrid.unknown(2, 2, 0.2))
    with pytest.raises(ValueError, match="already exists"):
        knowledge.add_source("west")


def test_bad_planning_arguments(task):
    with pytest.raises(ValueError, match="unknown strategy `dfs`"):
        task.plan(strategy="dfs")
    with pytest.raises(ValueError, match="node_limit"):
        task.plan(node_limit=0)
    with pytest.raises(ValueError, match="time_limit"):
        task.plan(time_limit=-1.0)
    with pytest.raises(delkit.PlanningError) as raised:
        task.plan(node_limit=2)
    assert raised.value.reason == "node limit"
    with pytest.raises(TypeError, match="one string"):
        task.validate("survey_east_t3")
    with pytest.raises(TypeError, match="step 1"):
        task.validate([42])
    with pytest.raises(TypeError, match="path or EPDDL text"):
        delkit.load(42, PROBLEM)


def test_panic_guard():
    with pytest.raises(delkit.InternalError, match="deliberate panic"):
        delkit._lib._panic()
    with pytest.raises(delkit.InternalError, match="a bug"):
        delkit._lib._panic(detach=True)
    # The interpreter is still fine afterwards.
    assert delkit.load(EPDDL / "domain.epddl", PROBLEM).plan().nodes == 9


def test_a_caught_panic_prints_nothing():
    """The guard's panic hook keeps Rust's "thread panicked at" and the backtrace off stderr
    (even with RUST_BACKTRACE=1); the exception says what and where."""
    import os
    import subprocess
    import sys

    code = (
        "import delkit\n"
        "for detach in (False, True):\n"
        "    try:\n"
        "        delkit._lib._panic(detach=detach)\n"
        "    except delkit.InternalError as e:\n"
        "        print(e)\n"
    )
    env = dict(os.environ, RUST_BACKTRACE="1")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""
    lines = done.stdout.splitlines()
    assert len(lines) == 2
    for line in lines:
        assert "deliberate panic for the test of the guard" in line and "(at " in line
        assert "lib.rs:" in line


def test_numbers_name_their_argument():
    # Not PyO3's bare OverflowError: the argument, and what it accepts.
    with pytest.raises(ValueError, match="width: expected an int in 0"):
        OccupancyGrid.unknown(-1, 2, 0.05)
    with pytest.raises(ValueError, match="height"):
        OccupancyGrid.unknown(2, 2**70, 0.05)
    with pytest.raises(TypeError, match="width: expected an int"):
        OccupancyGrid.unknown(2.0, 2, 0.05)
    with pytest.raises(ValueError, match="resolution: expected a number within float range"):
        OccupancyGrid.unknown(2, 2, 10**400)
    with pytest.raises(TypeError, match="resolution: expected a number, got str"):
        OccupancyGrid.unknown(2, 2, "0.05")
    with pytest.raises(delkit.GridError, match="resolution"):
        OccupancyGrid.unknown(2, 2, float("nan"))
    # numpy scalars are numbers.
    grid = OccupancyGrid.unknown(np.int64(3), np.uint8(2), np.float32(0.5))
    assert grid.shape == (2, 3) and grid.resolution == 0.5
    assert grid.cell_center((np.int64(1), 1)) == pytest.approx((0.75, 0.75))
    with pytest.raises(ValueError, match="cell x"):
        grid.cell_center((-1, 0))
    with pytest.raises(ValueError, match="cell: expected \\(x, y\\), got 3 values"):
        grid.cell_center((1, 1, 1))
    with pytest.raises(ValueError, match="metres"):
        grid.inflate(-(10**400))
    with pytest.raises(TypeError, match="x: expected a number"):
        grid.world_to_cell("1", 0.0)


def test_planning_limits_name_their_argument(task):
    with pytest.raises(ValueError, match="node_limit: expected a positive integer, got -1"):
        task.plan(node_limit=-1)
    with pytest.raises(ValueError, match="node_limit"):
        task.plan(node_limit=2**80)
    with pytest.raises(TypeError, match="node_limit"):
        task.plan(node_limit=1.5)
    with pytest.raises(ValueError, match="threads"):
        task.plan(threads=0)
    with pytest.raises(ValueError, match="time_limit"):
        task.plan(time_limit=float("nan"))
    with pytest.raises(ValueError, match="time_limit"):
        task.plan(time_limit=10**400)
    with pytest.raises(delkit.PlanningError, match="node limit"):
        task.plan(node_limit=np.int64(1))


def test_world_indices_and_names(task):
    s = task.initial_state()
    assert s.true_atoms(np.int64(0)) == s.true_atoms(0) == s.true_atoms(s.world_names[0])
    with pytest.raises(ValueError, match="world: expected an int in 0"):
        s.true_atoms(-1)
    with pytest.raises(ValueError, match="out of range"):
        s.true_atoms(s.worlds)
    with pytest.raises(TypeError, match="world: expected an index or a name, got float"):
        s.true_atoms(0.0)


def test_empty_names_are_refused():
    k = KnowledgeMap(OccupancyGrid.unknown(2, 2, 0.1))
    for name in ["", "  "]:
        with pytest.raises(ValueError, match="name: expected a source name"):
            k.add_source(name)
        with pytest.raises(ValueError, match="name: expected a region name"):
            k.add_region(name, np.ones((2, 2), dtype=bool))
    with pytest.raises(ValueError, match="source: expected an int in 0"):
        k.layer(-1)
    assert k.sources == [] and k.regions == []
