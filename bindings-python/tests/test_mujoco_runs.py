"""The mission in MuJoCo (issue 13's Must show 1, 2 and 4): the unchanged Rust executor driven
through delkit.warehouse.run(backend="mujoco"), against the Rust simulator's runs, and the
malformed calls of a MuJoCo run, each a clear Python exception and never a Rust panic."""

import json

import pytest

mujoco = pytest.importorskip("mujoco")

import delkit
from delkit import warehouse
from delkit.mujoco import MujocoWorld, SceneError, build_mjcf

from test_mujoco_scene import quarter_turn, _edited

import xml.etree.ElementTree as ET

from mujoco_scenes import REPO

# The three worlds of Table 5, each on its own leaf of the one policy.
WORLDS = ["t1", "t2", "t3"]


@pytest.fixture(scope="module")
def runs():
    """Each world run once on each backend (seed 0, no rendering)."""
    return {
        (world, backend): warehouse.run(open=world, backend=backend, progress=False)
        for world in WORLDS
        for backend in ("rust", "mujoco")
    }


def test_the_t2_world_in_mujoco_reaches_the_dock_through_t2(runs):
    s = runs["t2", "mujoco"]
    assert s["reached_goal"] is True, s["reason"]
    assert s["crossed_bay"] == "t2"
    assert s["disagreements"] == 0
    # Through t2 the carrier's route is the report's 43 m lane, not a detour via t1 or t3.
    assert 40.0 < s["route_m"] < 50.0, s["route_m"]


@pytest.mark.parametrize("world", WORLDS)
def test_both_backends_take_the_same_branch(runs, world):
    rust, mj = runs[world, "rust"], runs[world, "mujoco"]
    assert mj["reached_goal"] is True, mj["reason"]
    assert mj["disagreements"] == 0
    assert mj["crossed_bay"] == rust["crossed_bay"] == world
    assert mj["leaf"] == rust["leaf"]
    assert mj["safe_by"] == rust["safe_by"]


def test_each_world_is_its_own_leaf_in_mujoco(runs):
    leaves = {runs[w, "mujoco"]["leaf"] for w in WORLDS}
    assert len(leaves) == 3


def test_a_mujoco_run_writes_the_same_outputs(tmp_path):
    s = warehouse.run(open="t2", backend="mujoco", progress=False, out=tmp_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["reached_goal"] == s["reached_goal"] is True
    assert (tmp_path / "run.jsonl").read_text().count("\n") > 10


# -- malformed calls (Must show 4) --------------------------------------------------------


def test_an_unknown_backend_is_named_with_the_choices():
    with pytest.raises(ValueError, match=r"'bullet'.*'rust'.*'mujoco'"):
        warehouse.run(open="t2", backend="bullet", progress=False)


def test_a_wrong_layout_file_is_a_layout_error(tmp_path):
    # A missing file is the OS's error, named; a file that does not check is a LayoutError.
    with pytest.raises(FileNotFoundError, match="no-such-layout.toml"):
        warehouse.run(backend="mujoco", layout=tmp_path / "no-such-layout.toml", progress=False)
    bad = tmp_path / "bad.toml"
    text = (REPO / "examples" / "pass-through" / "layout" / "warehouse.toml").read_text()
    assert "width = 30.0" in text
    line = text[: text.index("width = 30.0")].count("\n") + 1
    bad.write_text(text.replace("width = 30.0", "width = -30.0", 1))
    with pytest.raises(ValueError, match="bad.toml") as e:
        warehouse.run(backend="mujoco", layout=bad, progress=False)
    assert isinstance(e.value, delkit.LayoutError)
    # The place of the fault: the file, line and column of the negative width.
    assert f"bad.toml:{line}:" in str(e.value), str(e.value)


def test_an_unknown_world_is_refused_by_name():
    with pytest.raises(ValueError, match="t9"):
        warehouse.run(open="t9", backend="mujoco", progress=False)
    with pytest.raises(ValueError, match="t9"):
        MujocoWorld(warehouse.Layout.default(), "t9")


def test_a_scene_failing_its_check_is_refused_before_the_run():
    layout = warehouse.Layout.default()
    s = layout.scene("t1")
    bad = ET.tostring(_edited(s, quarter_turn("rack_10")), encoding="unicode")
    with pytest.raises(SceneError, match=r"rack_10 \("):
        MujocoWorld(layout, "t1", mjcf=bad)
    # The same scene, unturned, is accepted.
    MujocoWorld(layout, "t1", mjcf=build_mjcf(s))
