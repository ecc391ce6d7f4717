"""The film's parts: the GL backend check, the cameras' projection, the knowledge panel against
Table 2, the captions' timing, and a short recording of a small MuJoCo scene read back frame by
frame. A stand-in world (robots on mocap bodies following scripted paths) drives the recorder,
so these tests need MuJoCo and a headless GL backend but no mission run."""

import json
import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from delkit.mujoco import gl  # noqa: E402  (before mujoco: MuJoCo binds MUJOCO_GL on import)

gl.select_backend()
mujoco = pytest.importorskip("mujoco")
imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
pytest.importorskip("PIL")

from delkit.mujoco import cameras  # noqa: E402
from delkit.mujoco.captions import CaptionLog, caption_text  # noqa: E402
from delkit.mujoco.film import FilmLayout, Recorder  # noqa: E402
from delkit.mujoco.panel import knowledge_table  # noqa: E402

THIRD_LEAF = [
    "survey_east_t3:e-shut",
    "share-shut_east_carrier_t3",
    "survey_west_t1:e-shut",
    "share-shut_west_carrier_t1",
]
BAYS = ["t1", "t2", "t3"]


@pytest.fixture(scope="module")
def backend():
    try:
        return gl.require_gl()
    except gl.GLBackendError as missing:  # pragma: no cover - only on a machine without GL
        pytest.skip(str(missing))


def test_select_backend_keeps_the_users_choice(monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    assert gl.select_backend() == "osmesa"
    monkeypatch.delenv("MUJOCO_GL")
    monkeypatch.setattr(gl, "egl_available", lambda: False)
    monkeypatch.setattr(gl, "osmesa_available", lambda: True)
    assert gl.select_backend() == "osmesa" and os.environ["MUJOCO_GL"] == "osmesa"
    monkeypatch.delenv("MUJOCO_GL")
    monkeypatch.setattr(gl, "osmesa_available", lambda: False)
    assert gl.select_backend() is None and "MUJOCO_GL" not in os.environ


def test_a_backend_that_cannot_render_is_named_with_what_to_install():
    # GLFW needs a display: without one it is a backend that fails here on every machine.
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["MUJOCO_GL"] = "glfw"
    script = textwrap.dedent(
        """
        from delkit.mujoco import gl
        try:
            gl.require_gl()
        except gl.GLBackendError as error:
            print("BACKEND", error.backend)
            print("MESSAGE", error)
        else:
            print("RENDERED")
        """
    )
    out = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=120
    )
    assert "BACKEND glfw" in out.stdout, out.stdout + out.stderr
    message = out.stdout.split("MESSAGE", 1)[1]
    for needed in ("MUJOCO_GL='glfw'", "MUJOCO_GL=egl", "libegl-mesa0", "libosmesa6"):
        assert needed in message, message


def test_an_unknown_backend_name_is_a_gl_error_not_an_import_crash():
    env = dict(os.environ, MUJOCO_GL="vulkan-please")
    script = (
        "from delkit.mujoco import gl\n"
        "try:\n    gl.require_gl()\n"
        "except gl.GLBackendError as e:\n    print('ERR', e)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=120
    )
    assert "ERR MuJoCo cannot open" in out.stdout and "vulkan-please" in out.stdout, out.stderr


def _marker_scene(points):
    markers = "".join(
        f'<geom type="cylinder" size="0.4 0.02" pos="{x} {y} 0.02" rgba="1 0 0 1"/>'
        for x, y in points
    )
    return mujoco.MjModel.from_xml_string(
        '<mujoco><visual><global offwidth="800" offheight="480"/></visual><worldbody>'
        '<light pos="0 0 40" directional="true"/>'
        f'<geom type="plane" size="15 25 0.1" rgba="0.3 0.3 0.3 1"/>{markers}'
        "</worldbody></mujoco>"
    )


def test_projection_puts_floor_points_on_their_pixels(backend):
    points = [(-10.0, -20.0), (8.0, 15.0), (0.0, 0.0), (12.0, -5.0)]
    model = _marker_scene(points)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    width, height = 800, 480
    with mujoco.Renderer(model, height, width) as renderer:
        camera = cameras.top_camera((-15, -25), (15, 25), width / height, model.vis.global_.fovy)
        renderer.update_scene(data, camera=camera)
        image = renderer.render()
        pixels = cameras.project(
            renderer.scene.camera[0], [(x, y, 0.02) for x, y in points], width, height
        )
        for (x, y), (u, v) in zip(points, pixels):
            r, g, b = image[int(v), int(u)].astype(int)
            assert r > 200 and g < 120 and b < 120, (x, y, u, v, (r, g, b))
        # North to the right, west at the top: the report's hall lies across the frame.
        assert pixels[1][0] > pixels[0][0] and pixels[0][1] < pixels[3][1]
        chase = cameras.ChaseCamera()
        renderer.update_scene(data, camera=chase.follow("a", (8.0, 15.0, 1.0), 0.1))
        image = renderer.render()
        (u, v), = cameras.project(renderer.scene.camera[0], [(8.0, 15.0, 0.02)], width, height)
        assert image[int(v), int(u)][0] > 200


def test_chase_camera_turns_smoothly_and_jumps_to_a_new_robot():
    chase = cameras.ChaseCamera(lag_s=1.0)
    assert chase.follow("east", (0, 0, 0.0), 0.0).azimuth == pytest.approx(0.0)
    turned = chase.follow("east", (0, 0, math.pi / 2), 1.0).azimuth
    assert 0.0 < turned < 90.0 and turned == pytest.approx(90 * (1 - math.exp(-1)))
    assert chase.follow("west", (0, 0, -math.pi / 2), 0.1).azimuth == pytest.approx(-90.0)


def _table_sets(table, row):
    """The bays the row considers possibly open: Table 2's notation."""
    return {bay for bay in table.bays if table.cell(row, bay) != "shut"}


def test_knowledge_panel_is_table_2(task):
    # Table 2 of the report, row by row: what west, east, carrier and D{west,east} consider open.
    expected = [
        ({"t1", "t2", "t3"}, {"t1", "t2", "t3"}, {"t1", "t2", "t3"}, {"t1", "t2", "t3"}),
        ({"t1", "t2", "t3"}, {"t1", "t2"}, {"t1", "t2", "t3"}, {"t1", "t2"}),
        ({"t1", "t2", "t3"}, {"t1", "t2"}, {"t1", "t2"}, {"t1", "t2"}),
        ({"t2", "t3"}, {"t1", "t2"}, {"t1", "t2"}, {"t2"}),
        ({"t2", "t3"}, {"t1", "t2"}, {"t2"}, {"t2"}),
    ]
    for n, (west, east, carrier, group) in enumerate(expected):
        state = task.state_after(THIRD_LEAF[:n])
        table = knowledge_table(state, BAYS, ["west", "east"], ["carrier"], "t2")
        got = tuple(_table_sets(table, row) for row in ("west", "east", "carrier", "D{west, east}"))
        assert got == (west, east, carrier, group), (n, table)
        assert (table.worlds, table.designated) == [(3, 3), (3, 2), (3, 2), (3, 1), (3, 1)][n]
    # The fourth row is the point of the domain, and the last what the carrier crosses on.
    fourth = knowledge_table(task.state_after(THIRD_LEAF[:3]), BAYS, ["west", "east"], ["carrier"], "t2")
    assert fourth.cell("D{west, east}", "t2") == "open"
    assert fourth.cell("west", "t2") == fourth.cell("east", "t2") == "?"
    assert dict(fourth.focus) == {
        "K carrier open(t2)": False,
        "D{west, east} open(t2)": True,
        "K west open(t2)": False,
        "K east open(t2)": False,
    }
    last = knowledge_table(task.state_after(THIRD_LEAF), BAYS, ["west", "east"], ["carrier"], "t2")
    assert [text for text, _ in last.focus][:2] == ["K carrier open(t2)", "D{west, east} open(t2)"]
    assert dict(last.focus)["K carrier open(t2)"] and last.cell("carrier", "t1") == "shut"


def test_captions_appear_at_the_instant_they_were_written():
    log = CaptionLog()
    log.extend([
        {"time": 1.0, "robot": "east", "kind": "dispatch", "message": "survey(east, t3)"},
        {"time": 2.5, "robot": "east", "kind": "sensed", "message": "not open"},
    ])
    assert [e["message"] for e, _ in log.tail(0.9, 5)] == []
    assert [e["message"] for e, _ in log.tail(1.0, 5)] == ["survey(east, t3)"]
    (_, age_1), (_, age_2) = log.tail(3.0, 5)
    assert (age_1, age_2) == (pytest.approx(2.0), pytest.approx(0.5))
    assert [e["message"] for e, _ in log.tail(3.0, 1)] == ["not open"]
    assert caption_text({"time": 42.25, "robot": "east", "message": "m"}).startswith("  42.2 s  east")
    assert log.last("dispatch")["message"] == "survey(east, t3)"


class _ToyWorld:
    """A small hall with two racks and three robots on mocap bodies driven along fixed paths:
    the part of ``MujocoWorld`` the recorder reads."""

    CONTROL_S = 0.1

    def __init__(self):
        racks = (
            '<geom type="box" pos="-3 0 1" size="3 0.5 1" rgba="0.55 0.4 0.25 1"/>'
            '<geom type="box" pos="3.5 0 1" size="2.5 0.5 1" rgba="0.55 0.4 0.25 1"/>'
            '<geom type="box" pos="0.25 0 0.3" size="0.6 0.4 0.3" rgba="0.9 0.6 0.1 1"/>'
        )
        bodies = "".join(
            f'<body name="{name}" mocap="true" pos="{x} {y} 0.1">'
            f'<geom type="cylinder" size="0.18 0.1" rgba="{c}" contype="0" conaffinity="0"/></body>'
            for name, x, y, c in (
                ("west", -4, -4, "0.2 0.6 1 1"), ("east", 4, -4, "1 0.6 0.2 1"),
                ("carrier", 0, -6, "0.4 0.9 0.4 1"),
            )
        )
        self.model = mujoco.MjModel.from_xml_string(
            "<mujoco><worldbody><light pos='0 0 20' directional='true'/>"
            "<geom type='plane' size='6 8 0.1' rgba='0.35 0.35 0.38 1'/>"
            f"{racks}{bodies}</worldbody></mujoco>"
        )
        self.data = mujoco.MjData(self.model)
        self.time = 0.0
        self.open = "t2"
        self.robots = ["west", "east", "carrier"]
        self.scene = {
            "hall": {"min": [-6.0, -8.0], "max": [6.0, 8.0]},
            "bays": [
                {"name": "t1", "min": [-6.0, -0.5], "max": [-5.5, 0.5]},
                {"name": "t2", "min": [-0.5, -0.5], "max": [0.5, 0.5]},
                {"name": "t3", "min": [5.5, -0.5], "max": [6.0, 0.5]},
            ],
            "dock": {"min": [-1.0, 6.0], "max": [1.0, 7.5]},
            "robots": [
                {"name": "west", "role": "scout"}, {"name": "east", "role": "scout"},
                {"name": "carrier", "role": "carrier"},
            ],
        }
        mujoco.mj_forward(self.model, self.data)

    def true_pose(self, name):
        body = self.model.body(name)
        x, y, _ = self.data.mocap_pos[body.mocapid[0]]
        return float(x), float(y), 0.5 * math.pi

    def step(self):
        self.time += self.CONTROL_S
        body = self.model.body("carrier")
        # The carrier drives north through the middle after a second and a half.
        if self.time > 1.5:
            self.data.mocap_pos[body.mocapid[0]][1] += 0.12
        mujoco.mj_forward(self.model, self.data)


class _Mission:
    def __init__(self, state):
        self.state = state


def test_recorder_writes_a_film_whose_frames_show_the_run(task, backend, tmp_path):
    world = _ToyWorld()
    mission = _Mission(task.initial_state())
    path = tmp_path / "toy.mp4"
    events = {
        5: [{"time": 0.5, "robot": "east", "kind": "dispatch", "action": "survey_east_t3",
             "message": "survey(east, t3) dispatched", "worlds": 3, "designated": 3}],
        20: [{"time": 2.0, "robot": "carrier", "kind": "exchange",
              "message": "share-shut(west, carrier, t1): 16707 cells", "worlds": 3,
              "designated": 1}],
    }
    with Recorder(world, mission, path, fps=10, speed=2.0) as recorder:
        for step in range(40):
            world.step()
            if step == 20:
                mission.state = task.state_after(THIRD_LEAF)
            recorder.capture(events.get(step, []))
        assert recorder.frame_interval == pytest.approx(0.2)
        stats = recorder.close()
    # A frame at the first capture (0.1 s), then one every 0.2 s of simulated time to 4 s,
    # then the closing frame held for two seconds of film (20 frames).
    assert stats.frames == 21 + 20 and stats.film_s == pytest.approx(4.1)
    assert stats.bytes == path.stat().st_size > 10_000
    written = json.loads(recorder.stats_path.read_text())
    assert recorder.stats_path == tmp_path / "toy.json"
    assert written["frames"] == 41 and written["total_s"] == pytest.approx(stats.total_s)
    assert stats.render_s > 0 and stats.compose_s > 0
    assert [(round(t, 1), label) for t, label, _ in recorder.stills] == [
        (0.6, "survey(east, t3) dispatched"),
        (2.2, "share-shut(west, carrier, t1): 16707 cells"),
    ]
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = reader.__next__()
    assert tuple(meta["size"]) == (1280, 720)
    frames = [np.frombuffer(f, dtype=np.uint8).reshape(720, 1280, 3) for f in reader]
    assert len(frames) == 41
    assert np.abs(frames[-1].astype(int) - frames[-20].astype(int)).mean() < 0.5  # held
    layout = FilmLayout()
    captions = (slice(layout.top_height, layout.height), slice(0, layout.top_width))
    panel = (slice(layout.chase_height, layout.height), slice(layout.top_width, layout.width))
    # The caption strip is empty before the first log line and holds text after it.
    assert frames[0][captions].std() < frames[4][captions].std()
    # The panel changes when the model does (the carrier comes to know t2), and not before.
    assert np.abs(frames[9][panel].astype(int) - frames[8][panel].astype(int)).mean() < 2
    assert np.abs(frames[12][panel].astype(int) - frames[9][panel].astype(int)).mean() > 2
    # The chase view follows the carrier once it moves: its picture changes between frames.
    chase = (slice(0, layout.chase_height), slice(layout.top_width, layout.width))
    assert np.abs(frames[15][chase].astype(int) - frames[12][chase].astype(int)).mean() > 1


def test_recorder_refuses_bad_rates(task, backend):
    with pytest.raises(ValueError, match="fps"):
        Recorder(_ToyWorld(), _Mission(task.initial_state()), None, fps=0)
    with pytest.raises(ValueError, match="speed"):
        Recorder(_ToyWorld(), _Mission(task.initial_state()), None, speed=-1.0)
    with pytest.raises(ValueError, match="multiples of 16"):
        FilmLayout(width=1000)


def test_filming_a_run_does_not_change_it(backend, tmp_path):
    # Twelve simulated seconds of the t2 world in MuJoCo, filmed and not: the same events at the
    # same instants, the same summary. The film has a frame every 0.4 s and its statistics file.
    from delkit import warehouse

    plain = warehouse.run("t2", backend="mujoco", out=tmp_path / "plain", progress=False,
                          time_limit=12.0)
    filmed = warehouse.run("t2", backend="mujoco", out=tmp_path / "filmed", render=True,
                           progress=False, time_limit=12.0)
    for key in ("reached_goal", "sim_s", "reason", "disagreements"):
        assert plain[key] == filmed[key], key
    lines = [
        [json.loads(line) for line in (tmp_path / name / "run.jsonl").read_text().splitlines()]
        for name in ("plain", "filmed")
    ]

    def same(event):
        # The plan's line carries the planner's wall time in milliseconds; the rest is the run.
        if event["kind"] == "plan":
            return (event["time"], event["kind"], event["worlds"], event["designated"])
        return (event["time"], event["kind"], event.get("robot"), event["message"], event.get("data"))

    assert len(lines[0]) > 3 and [same(e) for e in lines[0]] == [same(e) for e in lines[1]]
    stats = json.loads((tmp_path / "filmed" / "pass_through_t2.json").read_text())
    assert (tmp_path / "filmed" / "pass_through_t2.mp4").stat().st_size == stats["bytes"]
    assert stats["frames"] == pytest.approx(12.0 / 0.4 + 20, abs=2)
    assert not (tmp_path / "plain" / "pass_through_t2.mp4").exists()
