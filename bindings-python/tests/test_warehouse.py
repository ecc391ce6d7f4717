"""delkit.warehouse: the layout, the Rust world, the executor driven step by step, and run().

A run of the t2 world (seed 0) from Python must reach the dock through t2 with no disagreement
and be the same run as pass-through's own `run_world` (the function `pass-through run` calls):
the world and the executor are deterministic given the seed, so the Python loop must reproduce
it exactly, field for field. Malformed calls raise typed exceptions naming what is wrong.
"""

import json
import math

import numpy as np
import pytest

import delkit
from conftest import LAYOUT
from delkit import warehouse as wh

# What a run reports that does not depend on the machine (wall times and their shares do).
DETERMINISTIC = (
    "reached_goal",
    "crossed_bay",
    "route_m",
    "sim_s",
    "disagreements",
    "contradictions",
    "reason",
    "leaf",
    "safe_by",
    "scouts_read",
    "routes",
)


def same_run(a, b):
    """Two summaries of the same run: every deterministic field, and Table 4 but the planner's
    milliseconds in its first row."""
    for key in DETERMINISTIC:
        assert a[key] == b[key], key
    assert [r["action"] for r in a["table"]] == [r["action"] for r in b["table"]]
    assert [r["model_after"] for r in a["table"]] == [r["model_after"] for r in b["table"]]
    assert [r["reported"] for r in a["table"][1:]] == [r["reported"] for r in b["table"][1:]]


@pytest.fixture(scope="module")
def layout():
    return wh.Layout.default()


@pytest.fixture(scope="module")
def t2_run():
    return wh.run(open="t2", backend="rust", progress=False)


@pytest.fixture(scope="module")
def t2_stepwise(layout):
    """The t2 world driven by hand: observe, then mission.step / world.step until finished."""
    world = wh.RustWorld(layout, "t2", seed=0)
    mission = wh.Mission(layout, seed=0)
    observations = world.observe()
    taken = []
    poses = {}
    while True:
        commands = mission.step(observations)
        new = mission.take_events()
        taken.extend(new)
        if any(e["kind"] == "dispatch" and e["action"].startswith("cross") for e in new):
            poses["rows at the crossing"] = mission.knowledge_rows()
        if any(e["kind"] == "sensed" for e in taken[-3:]):
            for name in ("west", "east"):
                poses.setdefault(name, (mission.pose(name), world.true_pose(name)))
        if mission.finished:
            break
        observations = world.step(commands)
    return world, mission, taken, poses


def test_the_default_layout(layout):
    assert layout.worlds == ["t1", "t2", "t3"]
    assert layout.default_world == "t2"
    assert layout.bays == ["t1", "t2", "t3"]
    names = [(r["name"], r["role"], r["covers"]) for r in layout.robots]
    assert names == [("west", "scout", "t1"), ("east", "scout", "t3"), ("carrier", "carrier", None)]
    for robot in layout.robots:
        x, y, yaw = robot["start"]
        assert all(math.isfinite(v) for v in (x, y, yaw))
        assert 0 < robot["radius"] <= 0.35 and robot["wheel_base"] > 0
    report = layout.report()
    assert "grid 310 x 510 cells" in report and "worlds: open = t1 | t2 | t3 (default t2)" in report
    assert repr(layout) == "Layout.default()" and layout.path is None


def test_the_file_reads_as_the_embedded_layout(layout):
    loaded = wh.Layout.load(LAYOUT)
    assert loaded.report() == layout.report()
    assert loaded.scene("t3") == layout.scene("t3")
    assert repr(loaded) == f"Layout.load({str(LAYOUT)!r})".replace("'", '"')


def test_the_scene_of_one_world(layout):
    scene = layout.scene("t2")
    assert scene["open"] == "t2" and scene["seed"] == 0
    assert sorted(load["name"] for load in scene["loads"]) == ["t1", "t3"]
    kinds = [box["kind"] for box in scene["solids"]]
    assert kinds.count("wall") == 4 and kinds.count("rack") == 4 * 4 + 2 * 11
    for box in scene["solids"] + scene["loads"] + [scene["dock"]]:
        (x0, y0), (x1, y1) = box["min"], box["max"]
        assert x0 < x1 and y0 < y1
    lidar = scene["lidar"]
    assert (lidar["beams"], lidar["range_max"], lidar["rate_hz"]) == (360, 3.5, 10.0)
    assert 0 < lidar["height"] < scene["heights"]["load"]
    assert lidar["range_sigma"] > 0 and 0 < lidar["dropout"] < 1
    assert scene["sim"]["control_period"] == pytest.approx(0.05)
    assert scene["sim"]["physics_step"] == pytest.approx(0.01)
    assert [r["name"] for r in scene["robots"]] == ["west", "east", "carrier"]
    # `odometry` is the model of the run asked for: default, drifted (Section 8) or none.
    plain = scene["robots"][2]["odometry"]
    drifted = layout.scene("t2", drift=True)["robots"][2]["odometry"]
    exact = layout.scene("t2", exact=True)
    assert drifted["yaw_bias"] == 2 * plain["yaw_bias"] == 0.001
    assert drifted == scene["robots"][2]["odometry_drift"]
    assert exact["lidar"]["range_sigma"] == 0 and exact["lidar"]["dropout"] == 0
    assert exact["robots"][0]["odometry"] == {"wheel_sigma": 0.0, "scale_bias": 0.0, "yaw_bias": 0.0}
    assert layout.scene("t1")["loads"] != scene["loads"]


def test_t2_reaches_the_dock_through_t2(t2_run):
    for key in wh.SUMMARY_KEYS:
        assert key in t2_run
    assert t2_run["reached_goal"] is True, t2_run["reason"]
    assert t2_run["crossed_bay"] == "t2"
    assert t2_run["disagreements"] == 0 and t2_run["reason"] is None
    assert t2_run["safe_by"] == "K_carrier open(t2)"
    assert t2_run["open"] == "t2" and t2_run["seed"] == 0
    assert 30 < t2_run["route_m"] < 60 and 0 < t2_run["sim_s"] < 600


def test_the_python_loop_is_the_rust_run(layout, t2_run):
    same_run(t2_run, wh._lib.warehouse._run_rust(layout, "t2", seed=0))


def test_step_by_step_is_run(t2_run, t2_stepwise):
    world, mission, taken, poses = t2_stepwise
    same_run(mission.summary(1.0, open="t2"), t2_run)
    assert mission.finished and mission.finish["reached_goal"] is True
    assert world.time == pytest.approx(t2_run["sim_s"]) and mission.time == world.time
    # take_events hands each event out once; events() keeps them all, in order.
    assert taken == mission.events() and mission.take_events() == []
    kinds = [e["kind"] for e in taken]
    assert kinds[0] == "plan" and kinds[-1] == "finish"
    assert {"dispatch", "sensed", "exchange", "route", "docked"} <= set(kinds)
    assert mission.steps == round(world.time / 0.05) + 1
    # A scout's own estimate at its survey is close to the truth (its SLAM), never fed the truth.
    for estimate, truth in (poses["west"], poses["east"]):
        assert math.hypot(estimate[0] - truth[0], estimate[1] - truth[1]) < 0.3


def test_what_the_mission_knows_at_the_end(layout, t2_stepwise):
    _, mission, _, poses = t2_stepwise
    rows = {row["bay"]: row for row in poses["rows at the crossing"]}
    # Figure 7, as the carrier sets off: it knows t2 open, as the scouts do distributedly;
    # neither scout does on its own.
    assert rows["t2"]["K_carrier"] and rows["t2"]["D{west,east}"]
    assert not rows["t2"]["K_west"] and not rows["t2"]["K_east"]
    assert not any(rows[t]["K_carrier"] for t in ("t1", "t3"))
    # The crossing is public: after it every robot knows (one world is left).
    assert all(row["K_west"] for row in mission.knowledge_rows() if row["bay"] == "t2")
    state = mission.state
    assert isinstance(state, delkit.State) and state.worlds == 1
    assert state.holds("K carrier open(t2)") and state.holds("K west open(t2)")
    assert "cross" in state.label
    policy = mission.policy
    assert (policy.nodes, policy.depth, policy.leaves) == (9, 5, 3)
    knowledge = mission.knowledge_map("carrier")
    assert isinstance(knowledge, delkit.grid.KnowledgeMap)
    # Its own layer first, then one per robot that sent it a map; the bays as regions.
    assert knowledge.sources == ["carrier", "east", "west"]
    assert knowledge.regions == ["t1", "t2", "t3"]
    assert knowledge.read("t2").verdict == "clear"
    own = mission.own_map(2)
    assert isinstance(own, delkit.grid.OccupancyGrid) and own.shape == (510, 310)
    assert own.known > 10_000
    assert mission.knowledge_map(2).fused() == knowledge.fused()
    track = mission.track("carrier")
    assert len(track) > 100 and mission.pose("carrier") == pytest.approx(track[-1], abs=0.5)
    assert [r["action"] for r in mission.table()][0] == "plan"


def test_write_outputs(tmp_path, t2_stepwise):
    _, mission, _, _ = t2_stepwise
    summary = mission.write_outputs(tmp_path / "t2", 2.5, open="t2", seed=0)
    assert summary["wall_s"] == 2.5 and summary["open"] == "t2"
    written = json.loads((tmp_path / "t2" / "summary.json").read_text())
    assert written == summary
    lines = (tmp_path / "t2" / "run.jsonl").read_text().splitlines()
    assert [json.loads(line) for line in lines] == mission.events()
    assert (tmp_path / "t2" / "policy.dot").read_text().startswith("digraph")
    for figure in summary["figures"]:
        assert (tmp_path / "t2" / figure).stat().st_size > 0
    # The mission never learns its world: without `open` the summary says None.
    assert mission.summary(1.0)["open"] is None


def test_a_run_out_of_time_ends_unreached_with_its_reason(capsys):
    summary = wh.run(open="t1", time_limit=3.0, progress=True)
    assert summary["reached_goal"] is False
    assert "time limit" in summary["reason"] and summary["sim_s"] <= 3.2
    assert "sim s" in capsys.readouterr().err  # the tqdm bar over simulated time


def test_a_mission_stopped_by_its_caller(layout):
    mission = wh.Mission(layout)
    commands = mission.step([])
    assert [c["robot"] for c in commands] == [0, 1, 2]
    assert all(set(c) == {"robot", "linear", "angular"} for c in commands)
    assert not mission.finished and mission.finish is None
    mission.stop("the caller's world fell over")
    assert mission.finished and mission.finish["reason"] == "the caller's world fell over"
    assert mission.finish["reached_goal"] is False


# --- malformed calls ----------------------------------------------------------------------


def test_a_bad_layout_file(tmp_path):
    assert issubclass(delkit.LayoutError, ValueError)
    text = LAYOUT.read_text()
    broken = tmp_path / "broken.toml"
    broken.write_text(text.replace("[hall]\nwidth = 30.0", "[hall]\nwidth = = 30.0"))
    with pytest.raises(delkit.LayoutError) as caught:
        wh.Layout.load(broken)
    line = text.splitlines().index("width = 30.0") + 1
    assert (caught.value.file, caught.value.line) == (str(broken), line)
    assert caught.value.column is not None and f"broken.toml:{line}:" in str(caught.value)
    negative = tmp_path / "negative.toml"
    negative.write_text(text.replace("rate_hz = 10.0", "rate_hz = -10.0"))
    with pytest.raises(delkit.LayoutError) as caught:
        wh.Layout.load(negative)
    assert caught.value.field == "lidar.rate_hz"
    assert caught.value.line == text.splitlines().index("rate_hz = 10.0") + 1
    with pytest.raises(FileNotFoundError) as missing:
        wh.Layout.load(tmp_path / "absent.toml")
    assert missing.value.filename == str(tmp_path / "absent.toml")
    with pytest.raises(TypeError, match="layout"):
        wh.run(layout=42, progress=False)


def test_an_unknown_world(layout):
    for call in (
        lambda: wh.RustWorld(layout, "t9"),
        lambda: layout.scene("t9"),
        lambda: wh.run(open="t9", progress=False),
    ):
        with pytest.raises(delkit.LayoutError, match="no world `t9`.*t1, t2, t3"):
            call()


def test_an_unknown_backend():
    with pytest.raises(ValueError, match=r"backend: 'gazebo' is not one of 'rust', 'mujoco'"):
        wh.run(backend="gazebo", progress=False)
    with pytest.raises(ValueError, match="backend='mujoco'"):
        wh.run(render=True, progress=False)


@pytest.fixture(scope="module")
def idle_mission(layout):
    """A mission that is only ever given malformed steps (each refused whole)."""
    return wh.Mission(layout)


def good_observation(world):
    (observation, *_) = world.observe()
    return observation


@pytest.mark.parametrize(
    "change, error, message",
    [
        (lambda o: o.pop("time"), ValueError, 'observations\\[0\\]: missing key "time"'),
        (lambda o: o.update(speed=1.0), ValueError, "unknown key 'speed'"),
        (lambda o: o.update(robot="west"), TypeError, "robot.*expected a robot index"),
        (lambda o: o.update(robot=7), ValueError, "robot.*7 is not a robot index"),
        (lambda o: o.update(robot=True), TypeError, "robot"),
        (lambda o: o.update(time=float("nan")), ValueError, "time.*not finite"),
        (lambda o: o.update(time=-1.0), ValueError, "before the start"),
        (lambda o: o.update(odometry=(1.0, 2.0)), ValueError, "odometry.*got 2 values"),
        (lambda o: o.update(odometry="xyz"), TypeError, "odometry"),
        (lambda o: o.update(odometry=(0.0, "a", 0.0)), TypeError, r"odometry\"\]\[1\]"),
        (lambda o: o.update(bumper=1), TypeError, "bumper.*expected a bool"),
        (lambda o: o.update(scan=[1.0]), TypeError, "scan.*expected a dict"),
        (lambda o: o["scan"].pop("range_max"), ValueError, 'missing key "range_max"'),
        (
            lambda o: o["scan"].update(ranges=o["scan"]["ranges"].astype(np.float64)),
            TypeError,
            "ranges.*dtype float32",
        ),
        (
            lambda o: o["scan"].update(ranges=np.zeros((2, 3), np.float32)),
            ValueError,
            "ranges.*shape",
        ),
        (lambda o: o["scan"].update(ranges=[1.0, 2.0]), TypeError, "ranges.*numpy array"),
        (lambda o: o["scan"].update(range_min=5.0), ValueError, "range_min"),
    ],
)
def test_a_malformed_observation(layout, idle_mission, change, error, message):
    world = wh.RustWorld(layout, "t2", exact=True)
    observation = good_observation(world)
    change(observation)
    with pytest.raises(error, match=message):
        idle_mission.step([observation])
    # A refused step changes nothing: the mission has still not stepped.
    assert idle_mission.steps == 0


def test_malformed_observation_lists(layout):
    world = wh.RustWorld(layout, "t2")
    mission = wh.Mission(layout)
    observations = world.observe()
    with pytest.raises(TypeError, match="observations: expected a list of dicts, got one dict"):
        mission.step(observations[0])
    with pytest.raises(TypeError, match="observations"):
        mission.step(None)
    with pytest.raises(ValueError, match="robot 0 is observed twice"):
        mission.step([observations[0], observations[0]])
    with pytest.raises(TypeError, match=r"observations\[1\]: expected a dict"):
        mission.step([observations[0], 3])
    # None of that changed the mission; a well-formed step still works.
    assert mission.steps == 0 and len(mission.step(observations)) == 3


def test_malformed_commands(layout):
    world = wh.RustWorld(layout, "t2")
    stop = {"robot": 0, "linear": 0.0, "angular": 0.0}
    for commands, error, message in [
        ([{"robot": 5, "linear": 0.0, "angular": 0.0}], ValueError, "5 is not a robot index"),
        ([stop, stop], ValueError, "refused the step"),
        ([{**stop, "linear": float("inf")}], ValueError, "linear.*not finite"),
        ([{**stop, "angular": "left"}], TypeError, "angular.*expected a float"),
        ([{"robot": 0, "linear": 0.1}], ValueError, 'missing key "angular"'),
        (stop, TypeError, "got one dict"),
    ]:
        with pytest.raises(error, match=message):
            world.step(commands)
    assert world.time == 0.0  # nothing of a refused step was applied
    assert len(world.step([{"robot": 2, "linear": np.float64(0.2), "angular": 0}])) == 3
    assert world.time == pytest.approx(0.05)


def test_robots_by_index_or_name(layout):
    world = wh.RustWorld(layout, "t2", exact=True)
    mission = wh.Mission(layout)
    assert world.true_pose("carrier") == world.true_pose(2) == tuple(layout.robots[2]["start"])
    with pytest.raises(delkit.UnknownNameError, match="no robot `forklift`.*west, east, carrier"):
        mission.pose("forklift")
    with pytest.raises(ValueError, match="3 is not a robot index"):
        mission.knowledge_map(3)
    with pytest.raises(TypeError, match="robot"):
        world.true_pose(1.5)
    with pytest.raises(ValueError, match="time_limit"):
        wh.Mission(layout, time_limit=-1.0)
    with pytest.raises(ValueError, match="wall_s"):
        mission.summary(float("nan"))
    with pytest.raises(delkit.LayoutError, match="t9"):
        mission.summary(1.0, open="t9")


def test_the_world_describes_itself(layout):
    world = wh.RustWorld(layout, "t3", seed=4)
    assert (world.open, world.seed, world.robots, world.time) == ("t3", 4, 3, 0.0)
    assert world.scene == layout.scene("t3", seed=4)
    assert repr(world) == 'RustWorld(Layout.default(), open="t3", seed=4, time=0.00)'
    observations = world.observe()
    assert [o["robot"] for o in observations] == [0, 1, 2]
    scan = observations[0]["scan"]
    assert scan["ranges"].dtype == np.float32 and scan["ranges"].shape == (360,)
    assert scan["angle_increment"] == pytest.approx(2 * math.pi / 360)
    assert scan["range_max"] == 3.5 and scan["range_min"] == 0.12
    assert world.step([])[0]["scan"] is None  # the lidar fires at 10 Hz, the loop runs at 20
