"""delkit.mujoco's scene: the MJCF built from the layout, the scene check of Section 9, the
lidar by mj_multiRay against an independent ray caster, the odometry's drift model, the
bumper, and malformed calls."""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from delkit.mujoco import MujocoWorld, SceneError, build_mjcf, check_scene, scene_deviation
from delkit.mujoco.scene import SUBSTEPS, placed_boxes

from mujoco_scenes import layout, scene


def compiled(s, edit=None):
    root = ET.fromstring(build_mjcf(s))
    if edit:
        edit(root)
    return mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))


def test_the_mjcf_places_every_box_of_the_world_and_three_wheeled_bases():
    s = scene("t2")
    model = compiled(s)
    boxes = dict(placed_boxes(s))
    # Four walls, 38 racks, the two loads of the t2 world (t1's and t3's).
    assert len(boxes) == 4 + 38 + 2
    assert {"load_t1", "load_t3"} <= set(boxes) and "load_t2" not in boxes
    for name, b in boxes.items():
        g = model.geom(name)
        assert g.type[0] == mujoco.mjtGeom.mjGEOM_BOX
        assert np.allclose(g.size[:2], b.half) and np.allclose(g.pos[:2], b.centre)
    for robot in s["robots"]:
        n = robot["name"]
        body = model.body(n)
        assert model.jnt_type[body.jntadr[0]] == mujoco.mjtJoint.mjJNT_FREE
        for side in ("left", "right"):
            j = model.joint(f"{n}_{side}_wheel")
            assert j.type[0] == mujoco.mjtJoint.mjJNT_HINGE
            assert model.body_parentid[j.bodyid[0]] == body.id
            assert model.actuator(f"{n}_{side}_wheel").trntype[0] == mujoco.mjtTrn.mjTRN_JOINT
        assert abs(model.site(f"{n}_lidar").pos[2] - s["lidar"]["height"]) < 1e-12
    step = s["physics_step"] if "physics_step" in s else s["sim"]["physics_step"]
    assert abs(model.opt.timestep * SUBSTEPS - step) < 1e-12


@pytest.mark.parametrize("world", ["t1", "t2", "t3"])
def test_the_scene_check_passes_on_the_reports_layout(world):
    s = scene(world)
    model = compiled(s)
    assert check_scene(model, s) == []
    cut, deviation = scene_deviation(model, s)
    assert cut == 44 and deviation < 1e-9


def quarter_turn(name):
    def edit(root):
        root.find(f".//geom[@name='{name}']").set("euler", "0 0 1.5707963267948966")

    return edit


def test_the_scene_check_refuses_a_shelf_turned_a_quarter_turn():
    # The report's ShelfD defect (Section 11): a unit standing a quarter turn from its plan.
    s = scene("t2")
    problems = check_scene(compiled(s, quarter_turn("rack_00")), s)
    assert len(problems) == 1, problems
    p = problems[0]
    # rack_00 is block row 1 from the west wall to t1: 3.26 x 0.88 m, turned it is 0.88 x 3.26.
    assert p.startswith("rack_00 ('block row 1, west wall-t1')")
    assert "x [-13.810, -12.930] y [-6.190, -2.930]" in p
    assert "the plan draws x [-15.000, -11.740] y [-5.000, -4.120]" in p
    assert "1.190 m off" in p
    bad = ET.tostring(_edited(s, quarter_turn("rack_00")), encoding="unicode")
    with pytest.raises(SceneError, match=r"rack_00 .*1\.190 m off") as e:
        MujocoWorld(s, "t2", mjcf=bad)
    assert isinstance(e.value, ValueError) and len(e.value.problems) == 1


def _edited(s, edit):
    root = ET.fromstring(build_mjcf(s))
    edit(root)
    return root


def _box_mesh(root, name, hx, hy, hz, unit):
    """Replace geom `name` by a mesh of the same box, its vertices in `unit` metres (a
    mesh in centimetres with its scale, as the AWS models are)."""
    g = root.find(f".//geom[@name='{name}']")
    corners = [(sx * hx / unit, sy * hy / unit, sz * hz / unit)
               for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    asset = root.find("asset")
    ET.SubElement(asset, "mesh", name=f"{name}_mesh", scale=f"{unit} {unit} {unit}",
                  vertex=" ".join(f"{v:.6g}" for c in corners for v in c))
    g.set("type", "mesh")
    g.set("mesh", f"{name}_mesh")
    del g.attrib["size"]


def test_the_check_slices_meshes_with_their_unit_and_transform():
    s = scene("t2")
    b = dict(placed_boxes(s))["rack_05"]
    hx, hy = b.half

    def as_mesh(root):
        _box_mesh(root, "rack_05", hx, hy, 1.32, 0.01)

    assert check_scene(compiled(s, as_mesh), s) == []

    def turned_mesh(root):
        # The mesh's axes permuted (x along the row's depth), as the footprint table had it.
        _box_mesh(root, "rack_05", hy, hx, 1.32, 0.01)

    problems = check_scene(compiled(s, turned_mesh), s)
    assert len(problems) == 1 and problems[0].startswith("rack_05 ('block row 2, t1-t2')")
    assert "3.480 m off" in problems[0]


def test_the_check_refuses_a_missing_shelf_and_a_stray_one():
    s = scene("t2")

    def remove(root):
        g = root.find(".//geom[@name='rack_03']")
        root.find("worldbody").remove(g)

    assert check_scene(compiled(s, remove), s) == [
        "rack_03: the plan draws a box the scene has no geom for"
    ]

    def stray(root):
        ET.SubElement(root.find("worldbody"), "geom", name="pallet", type="box",
                      pos="3 -20 0.5", size="0.5 0.5 0.5")

    problems = check_scene(compiled(s, stray), s)
    assert len(problems) == 1 and problems[0].startswith("pallet: sliced at z")
    assert "the floor plan draws no box for it" in problems[0]


# -- the lidar ---------------------------------------------------------------------------


def slab_ranges(s, pose, others, beams, range_max):
    """The reference: each beam from (x, y) cast against the scene's boxes (slab test) and the
    other robots' discs, in plain numpy (no MuJoCo)."""
    x, y, yaw = pose
    angles = yaw + np.arange(beams) * 2 * math.pi / beams
    d = np.stack([np.cos(angles), np.sin(angles)], 1)
    best = np.full(beams, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        for _, b in placed_boxes(s):
            t1 = (np.array([b.min_x, b.min_y]) - [x, y]) / d
            t2 = (np.array([b.max_x, b.max_y]) - [x, y]) / d
            near = np.nanmax(np.minimum(t1, t2), axis=1)
            far = np.nanmin(np.maximum(t1, t2), axis=1)
            hit = (near <= far) & (near > 0)
            best = np.where(hit & (near < best), near, best)
    for ox, oy, r in others:
        o = np.array([ox - x, oy - y])
        along = d @ o
        disc = along**2 - (o @ o - r * r)
        t = along - np.sqrt(np.maximum(disc, 0))
        hit = (disc >= 0) & (along > 0)
        best = np.where(hit & (t < best), t, best)
    return np.where(best <= range_max, best, np.inf)


@pytest.mark.parametrize("world", ["t1", "t2"])
def test_the_lidar_agrees_with_a_ray_caster_of_its_own(world):
    s = scene(world, exact=True)
    w = MujocoWorld(layout(), world, exact=True)
    lidar = s["lidar"]
    # From the starts, then after the carrier and the scouts moved (and turned) a little.
    for _ in range(2):
        obs = w.observe()
        for i, robot in enumerate(s["robots"]):
            others = [(*w.true_pose(j)[:2], r["radius"]) for j, r in enumerate(s["robots"]) if j != i]
            ref = slab_ranges(s, w.true_pose(i), others, lidar["beams"], lidar["range_max"])
            got = obs[i]["scan"]["ranges"]
            assert got.dtype == np.float32 and got.shape == (lidar["beams"],)
            assert np.array_equal(np.isinf(got), np.isinf(ref)), robot["name"]
            finite = np.isfinite(ref)
            assert finite.sum() > 20
            # The base rocks a fraction of a milliradian on its casters: millimetres at 3.5 m.
            assert np.max(np.abs(got[finite] - ref[finite])) < 5e-3, robot["name"]
        for _ in range(30):
            w.step([{"robot": 0, "linear": 0.3, "angular": 0.4},
                    {"robot": 2, "linear": 0.5, "angular": 0.0}])


def test_lidar_noise_and_dropout_are_the_rust_simulators_and_seeded():
    s = scene("t2")
    exact = MujocoWorld(s, "t2", exact=True).observe()
    noisy = [MujocoWorld(s, "t2", seed=3).observe() for _ in range(2)]
    other = MujocoWorld(s, "t2", seed=4).observe()
    sigma, dropout = s["lidar"]["range_sigma"], s["lidar"]["dropout"]
    assert sigma > 0 and dropout > 0
    errors, drops, beams = [], 0, 0
    for i in range(3):
        a, b = noisy[0][i]["scan"]["ranges"], noisy[1][i]["scan"]["ranges"]
        assert np.array_equal(a, b)  # the seed reproduces the scan
        assert not np.array_equal(a, other[i]["scan"]["ranges"])
        ref = exact[i]["scan"]["ranges"]
        dropped = a == 0.0
        drops += dropped.sum()
        beams += len(a)
        # A beam with no return stays +inf unless dropped.
        assert np.all(np.isinf(a[np.isinf(ref) & ~dropped]))
        ok = np.isfinite(ref) & ~dropped
        errors.extend(a[ok] - ref[ok])
    # Many scans for the statistics: step the world, scans every other control period.
    w = MujocoWorld(s, "t2", seed=5)
    ref_w = MujocoWorld(s, "t2", exact=True)
    for _ in range(200):
        for o, r in zip(w.step([]), ref_w.step([])):
            if o["scan"] is not None:
                a, ref = o["scan"]["ranges"], r["scan"]["ranges"]
                drops += (a == 0).sum()
                beams += len(a)
                ok = np.isfinite(ref) & (a != 0)
                errors.extend(a[ok] - ref[ok])
    errors = np.array(errors)
    assert len(errors) > 20000
    assert abs(errors.mean()) < 4 * sigma / math.sqrt(len(errors)) + 1e-4
    assert abs(errors.std() - sigma) < 0.05 * sigma
    rate = drops / beams
    assert abs(rate - dropout) < 4 * math.sqrt(dropout * (1 - dropout) / beams)


# -- odometry and bumper --------------------------------------------------------------------


def test_odometry_reads_the_wheels_with_the_drift_model():
    s = scene("t2")
    drive = [{"robot": 2, "linear": 0.5, "angular": 0.0}]
    exact = MujocoWorld(s, "t2", exact=True)
    for _ in range(200):  # ten seconds: 5 m along the lane
        obs = exact.step(drive)
    x, y, yaw = exact.true_pose(2)
    ox, oy, oyaw = obs[2]["odometry"]
    assert 4.8 < y - (-22.5) < 5.0
    # Exact encoders at the calibrated rolling radius: millimetres over five metres.
    assert math.hypot(ox - x, oy - y) < 0.01 and abs(oyaw - yaw) < 1e-3
    # The drift model's biases alone (its noise off): the scale bias (0.5 %) makes distances
    # long or short, the yaw bias bends the track by yaw_bias / wheel_base per metre, as the
    # Rust simulator's odometry does.
    biased = dict(s)
    biased["robots"] = [dict(r) for r in s["robots"]]
    model = dict(s["robots"][2]["odometry"], wheel_sigma=0.0)
    biased["robots"][2]["odometry"] = model
    w = MujocoWorld(biased, "t2", seed=1)
    for _ in range(200):
        obs = w.step(drive)
    odo = w._bases[2].odometry
    assert abs(abs(odo.yaw_drift_per_metre()) - model["yaw_bias"] / 0.4) < 1e-12
    true_run = w.true_pose(2)[1] - (-22.5)
    odo_run = math.hypot(obs[2]["odometry"][0], obs[2]["odometry"][1] + 22.5)
    assert abs(abs(odo_run / true_run - 1) - model["scale_bias"]) < 0.002
    heading = obs[2]["odometry"][2] - w.true_pose(2)[2]
    assert abs(heading - odo.yaw_drift_per_metre() * true_run) < 0.002
    # With its noise: each wheel's reading wanders by wheel_sigma * sqrt(distance).
    w = MujocoWorld(s, "t2", seed=1)
    for _ in range(200):
        obs = w.step(drive)
    # The same seed, the same odometry.
    again = MujocoWorld(s, "t2", seed=1)
    for _ in range(200):
        obs2 = again.step(drive)
    assert obs2[2]["odometry"] == obs[2]["odometry"]


def test_the_bumper_reports_a_base_held_by_a_wall():
    s = scene("t2")
    w = MujocoWorld(s, "t2", exact=True)
    east = [r["name"] for r in s["robots"]].index("east")
    radius = s["robots"][east]["radius"]
    bumped = []
    for _ in range(400):  # east starts at x = 8 facing east: the wall's face is at x = 15
        bumped.append(w.step([{"robot": east, "linear": 0.5, "angular": 0.0}])[east]["bumper"])
    x = w.true_pose(east)[0]
    assert abs(x - (15.0 - radius)) < 0.01, x
    # It reaches the wall after 6.8 m, about 13.8 s (275 periods), and is held there.
    first = bumped.index(True)
    assert 260 < first < 290 and all(bumped[first:]), first
    # Turning in place against the wall is no bump; backing off clears it.
    assert not w.step([{"robot": east, "linear": 0.0, "angular": 1.0}])[east]["bumper"]
    obs = w.step([{"robot": east, "linear": -0.3, "angular": 0.0}])
    assert not obs[east]["bumper"]


# -- the interface and malformed calls ----------------------------------------------------


def test_observations_have_the_contracts_shape():
    s = scene("t2")
    w = MujocoWorld(s, "t2")
    assert w.robots == 3 and w.time == 0.0
    obs = w.observe()
    assert [o["robot"] for o in obs] == [0, 1, 2]
    for o in obs:
        assert set(o) == {"robot", "time", "odometry", "bumper", "scan"}
        assert all(type(v) is float for v in o["odometry"])
        assert set(o["scan"]) == {"angle_min", "angle_increment", "range_min", "range_max", "ranges"}
    scans = [w.step([])[0]["scan"] is not None for _ in range(20)]
    assert scans == [False, True] * 10  # 10 Hz at a 50 ms control period
    assert abs(w.time - 1.0) < 1e-12
    assert w.true_pose("carrier") == w.true_pose(2)


@pytest.mark.parametrize(
    "commands, error, match",
    [
        ([{"robot": 3, "linear": 0.1, "angular": 0.0}], ValueError, "holds 3 robots"),
        ([{"robot": 0, "linear": 0.1, "angular": 0.0}, {"robot": 0, "linear": 0.0, "angular": 0.0}],
         ValueError, "two commands for robot 0"),
        ([{"robot": 1, "linear": float("nan"), "angular": 0.0}], ValueError, "not finite"),
        ([{"robot": 1, "linear": 0.1}], ValueError, "missing key 'angular'"),
        ([{"robot": "east", "linear": 0.1, "angular": 0.0}], TypeError, r"\['robot'\] must be an int"),
        ([("robot", 0)], TypeError, r"commands\[0\] must be a dict"),
        ({"robot": 0, "linear": 0.1, "angular": 0.0}, TypeError, "must be a list"),
    ],
)
def test_a_malformed_step_is_refused_whole(commands, error, match):
    w = MujocoWorld(scene("t2"), "t2")
    w.step([{"robot": 2, "linear": 0.4, "angular": 0.0}])
    before = (w.time, w.true_pose(2))
    with pytest.raises(error, match=match):
        w.step(commands)
    assert (w.time, w.true_pose(2)) == before


def test_unknown_worlds_seeds_and_layouts_are_refused_clearly():
    with pytest.raises(ValueError, match="t9"):
        MujocoWorld(layout(), "t9")
    with pytest.raises(TypeError, match="open must be"):
        MujocoWorld(layout(), 2)
    with pytest.raises(ValueError, match="seed"):
        MujocoWorld(layout(), "t2", seed=-1)
    with pytest.raises(TypeError, match="layout must be"):
        MujocoWorld(42, "t2")
    with pytest.raises(ValueError, match="XML"):
        MujocoWorld(scene("t2"), "t2", mjcf="<mujoco><worldbody><geom></mujoco>")


def test_a_slaloming_base_turns_as_its_wheels_say():
    # The drive's armature keeps the chassis' yaw on the wheels' (without it a scout's yaw
    # wobbled off them by half a radian a second and its odometry was a radian off in 20 s).
    import copy

    s = copy.deepcopy(scene("t2", exact=True))
    # Each robot alone on the open floor north of the dispatch rows, heading east.
    for robot, y in zip(s["robots"], (19.6, 21.3, 23.2)):
        robot["start"] = [-13.0, y, 0.0]
    for who in range(3):
        w = MujocoWorld(s, "t2", exact=True)
        top = s["robots"][who]["max_linear"]
        for k in range(400):
            t = 0.05 * k
            # As the navigation drives: 0.5 m/s² and 2.5 rad/s² at most.
            v = min(0.9 * top, 0.5 * t)
            om = float(np.clip(0.8 * math.cos(2 * math.pi * t / 4), -2.5 * t, 2.5 * t))
            obs = w.step([{"robot": who, "linear": v, "angular": om}])
            assert not obs[who]["bumper"]
        x, y, yaw = w.true_pose(who)
        assert x > -13.0 + 0.8 * 0.9 * top * 18, (who, x)
        assert abs(obs[who]["odometry"][2] - yaw) < 0.02, who
        # Exact encoders over a 12 m slalom: within 1 %, as a calibrated base's odometry.
        assert math.hypot(obs[who]["odometry"][0] - x, obs[who]["odometry"][1] - y) < 0.12, who
