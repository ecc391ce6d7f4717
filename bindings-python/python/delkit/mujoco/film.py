"""The film of a MuJoCo run: top view, chase view, the run log as captions, the knowledge panel.

A :class:`Recorder` is driven by the run loop once per control step, after the mission has
stepped: ``recorder.capture(events)`` with the events just taken from ``Mission.take_events()``.
It renders a frame only every ``speed / fps`` seconds of simulated time (the film plays
``speed`` times faster than the run), so rendering costs a few frames a simulated second
rather than one per physics or control step. Each frame is composed of

- the top view of the whole hall with each robot's name, its true track and the bays' names;
- a chase view behind the robot that is acting (the one that moved most lately);
- the log's tail, each line shown from the frame at its simulated time on;
- the knowledge panel (:mod:`delkit.mujoco.panel`): Figure 7's table, from the mission's model,

and is encoded to H.264 (yuv420p, playable everywhere) by imageio-ffmpeg's own ffmpeg binary.
True poses are read for the picture only; nothing here is fed back to the mission.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from delkit.mujoco.cameras import ChaseCamera, project, top_camera
from delkit.mujoco.captions import CaptionLog, draw_captions
from delkit.mujoco.draw import font, printable
from delkit.mujoco.gl import require_gl
from delkit.mujoco.panel import KnowledgeTable, draw_panel, knowledge_table

__all__ = ["Recorder", "FilmStats", "FilmLayout"]

#: The events after which a still is kept: each action dispatched, each exchange, the end.
_STILL_KINDS = ("dispatch", "exchange", "docked", "finish")
_ROBOT_COLOURS = [(80, 170, 255), (255, 160, 60), (120, 230, 120), (230, 120, 230)]


@dataclass(frozen=True)
class FilmLayout:
    """Where each part of a frame goes: a 1280 × 720 frame by default.

    The top view is as wide as the hall's long side needs at the view's height; the chase view
    and the panel share the column to its right, the captions the strip below it.
    """

    width: int = 1280
    height: int = 720
    top_width: int = 800
    top_height: int = 480
    chase_height: int = 270

    def __post_init__(self) -> None:
        for name in ("width", "height", "top_width", "top_height", "chase_height"):
            value = getattr(self, name)
            if not isinstance(value, int) or value <= 0:
                raise ValueError(f"FilmLayout.{name}: {value!r} is not a positive int")
        if self.width % 16 or self.height % 16:
            raise ValueError(
                f"FilmLayout: {self.width} × {self.height} must be multiples of 16 (H.264 blocks)"
            )
        if self.top_width >= self.width or self.top_height >= self.height:
            raise ValueError("FilmLayout: the top view must leave room for the panel and captions")
        if self.chase_height >= self.height:
            raise ValueError("FilmLayout.chase_height: must leave room for the knowledge panel")


@dataclass
class FilmStats:
    """What recording cost, and what it wrote."""

    frames: int = 0
    #: Seconds spent in MuJoCo's renderers (both views), composing with Pillow, and encoding.
    render_s: float = 0.0
    compose_s: float = 0.0
    encode_s: float = 0.0
    #: The film's length in seconds (frames / fps) and, once closed, its size in bytes.
    film_s: float = 0.0
    bytes: int = 0

    @property
    def total_s(self) -> float:
        """Seconds the recorder cost the run in all."""
        return self.render_s + self.compose_s + self.encode_s

    def as_dict(self) -> Dict[str, Any]:
        """The fields and ``total_s``, as the film's ``.json`` beside it holds them."""
        return {**asdict(self), "total_s": self.total_s}


class Recorder:
    """Records a film of ``world`` (a ``delkit.mujoco.MujocoWorld``) as ``mission`` runs it.

    Args:
        world: the MuJoCo world; read: ``model``, ``data``, ``time``, ``scene`` (the layout's
            scene dict), ``open`` and ``true_pose(name)``.
        mission: the ``delkit.warehouse.Mission``; read: ``state`` (for the knowledge panel).
        path: the MP4 to write (its folder must exist). ``None`` records no file and renders
            only the stills; :meth:`frame` composes the present frame on demand (notebooks).
        fps: frames per second of the film.
        speed: simulated seconds per second of film; a frame is rendered every
            ``speed / fps`` simulated seconds.
        layout: the frame's size and parts.
        stills: keep a copy of the frame at each dispatched action, exchange and docking
            (:attr:`stills`: simulated time, the event's message, the frame), for notebooks
            and README pictures.
        quality: the H.264 quality of imageio-ffmpeg (0-10).
        hold_s: seconds of film the closing frame (the end of the run) is held.
        samples: multisampling of the offscreen buffer (MuJoCo's ``offsamples``); 2 smooths
            the racks' edges at about half the cost of MuJoCo's default 4 in software.

    The recorder sets the model's offscreen buffer size and samples before it makes its
    renderers (visual fields only: the physics is not touched).

    Raises:
        GLBackendError: MuJoCo cannot render offscreen here (the message names ``MUJOCO_GL``).
        ValueError: a non-positive ``fps`` or ``speed``.
    """

    def __init__(
        self,
        world: Any,
        mission: Any,
        path: Optional[Union[str, Path]],
        *,
        fps: int = 10,
        speed: float = 4.0,
        layout: FilmLayout = FilmLayout(),
        stills: bool = True,
        quality: float = 6.0,
        samples: int = 2,
        hold_s: float = 2.0,
    ) -> None:
        if not (isinstance(fps, int) and fps > 0):
            raise ValueError(f"fps: {fps!r} is not a positive int")
        if not speed > 0:
            raise ValueError(f"speed: {speed!r} is not positive")
        require_gl()
        import mujoco

        self.world, self.mission, self.layout = world, mission, layout
        self.fps, self.speed = fps, float(speed)
        self.hold_s = float(hold_s)
        self.path = None if path is None else Path(path)
        self.stats = FilmStats()
        self.stills: List[Tuple[float, str, np.ndarray]] = []
        self._keep_stills = stills
        scene = world.scene
        hall = scene["hall"]
        self._bays = [(bay["name"], bay["min"], bay["max"]) for bay in scene["bays"]]
        self._dock = scene["dock"]
        robots = scene["robots"]
        self._robots = [robot["name"] for robot in robots]
        self._scouts = [robot["name"] for robot in robots if robot.get("role") == "scout"]
        self._others = [name for name in self._robots if name not in self._scouts]
        self._open_bay = str(world.open)
        self._colours = [self._body_colour(world.model, name, i) for i, name in enumerate(self._robots)]

        model = world.model
        # The offscreen buffer must hold the largest view; raising it touches no physics.
        chase_width = layout.width - layout.top_width
        model.vis.global_.offwidth = max(int(model.vis.global_.offwidth), layout.top_width, chase_width)
        model.vis.global_.offheight = max(
            int(model.vis.global_.offheight), layout.top_height, layout.chase_height
        )
        model.vis.quality.offsamples = int(samples)
        self._top = mujoco.Renderer(model, layout.top_height, layout.top_width)
        self._chase = mujoco.Renderer(model, layout.chase_height, chase_width)
        for renderer in (self._top, self._chase):
            # Shadow maps cost four times the rest of a frame under a software renderer
            # (llvmpipe: 78 ms against 18 ms at 800 x 480) and say nothing the film needs.
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        self._top_camera = top_camera(
            hall["min"], hall["max"], layout.top_width / layout.top_height, model.vis.global_.fovy
        )
        self._chase_camera = ChaseCamera()
        self._log = CaptionLog()
        self._table: Optional[KnowledgeTable] = None
        self._tracks: Dict[str, List[Tuple[float, float, float]]] = {n: [] for n in self._robots}
        self._acting: Optional[str] = None
        self._pending_still = False
        self._still_label = ""
        self._last_frame_time: Optional[float] = None
        self._next_frame = float(world.time)
        self._writer = None
        if self.path is not None:
            import imageio_ffmpeg

            self._writer = imageio_ffmpeg.write_frames(
                str(self.path),
                (layout.width, layout.height),
                fps=fps,
                codec="libx264",
                pix_fmt_out="yuv420p",
                quality=quality,
                macro_block_size=16,
                ffmpeg_log_level="error",
                output_params=["-preset", "veryfast"],
            )
            self._writer.send(None)

    @property
    def stats_path(self) -> Optional[Path]:
        """Where :meth:`close` writes :attr:`stats` as JSON: ``<film>.json`` beside the film."""
        return None if self.path is None else self.path.with_suffix(".json")

    @property
    def frame_interval(self) -> float:
        """Simulated seconds between two frames."""
        return self.speed / self.fps

    def capture(self, events: Sequence[Dict[str, Any]] = ()) -> bool:
        """Take the events just logged; render and write a frame if one is due. True if it did."""
        now = float(self.world.time)
        for name in self._robots:
            x, y, _ = self.world.true_pose(name)
            track = self._tracks[name]
            if not track or (x - track[-1][1]) ** 2 + (y - track[-1][2]) ** 2 > 0.01:
                track.append((now, float(x), float(y)))
        if events:
            self._log.extend(events)
            self._table = None
            marking = [e for e in events if e.get("kind") in _STILL_KINDS]
            if self._keep_stills and marking:
                self._pending_still = True
                self._still_label = str(marking[-1].get("message", ""))
        if now + 1e-9 < self._next_frame:
            return False
        if self._writer is None and not self._pending_still:
            # No film: only the stills are rendered (a notebook's few frames cost a few frames).
            return False
        image = self.frame()
        self._write(image)
        if self._pending_still:
            self.stills.append((now, self._still_label, image))
        self._pending_still = False
        while self._next_frame <= now + 1e-9:
            self._next_frame += self.frame_interval
        return True

    def _write(self, image: np.ndarray) -> None:
        if self._writer is not None:
            started = time.perf_counter()
            self._writer.send(np.ascontiguousarray(image).tobytes())
            self.stats.encode_s += time.perf_counter() - started
        self.stats.frames += 1
        self.stats.film_s = self.stats.frames / self.fps

    def frame(self) -> np.ndarray:
        """The frame of this instant, composed (height × width × 3, uint8); nothing is written."""
        from PIL import Image, ImageDraw

        now = float(self.world.time)
        dt = 0.0 if self._last_frame_time is None else now - self._last_frame_time
        self._last_frame_time = now
        acting = self._choose_acting(now)
        layout = self.layout
        started = time.perf_counter()
        self._top.update_scene(self.world.data, camera=self._top_camera)
        top = self._top.render()
        top_camera = self._top.scene.camera[0]
        chase_camera = self._chase_camera.follow(acting, self.world.true_pose(acting), dt)
        self._chase.update_scene(self.world.data, camera=chase_camera)
        chase = self._chase.render()
        self.stats.render_s += time.perf_counter() - started

        started = time.perf_counter()
        canvas = Image.new("RGB", (layout.width, layout.height), (0, 0, 0))
        canvas.paste(Image.fromarray(top), (0, 0))
        canvas.paste(Image.fromarray(chase), (layout.top_width, 0))
        self._draw_top_overlay(canvas, top_camera, now)
        draw = ImageDraw.Draw(canvas)
        draw.text(
            (layout.top_width + 10, 8),
            f"chase: {acting}",
            font=font(18),
            fill="white",
            stroke_width=2,
            stroke_fill="black",
        )
        if self._table is None:
            self._table = knowledge_table(
                self.mission.state, [b[0] for b in self._bays], self._scouts, self._others,
                self._open_bay,
            )
        dispatch = self._log.last("dispatch")
        doing = ""
        if dispatch is not None:
            doing = f"{dispatch.get('robot') or ''} {dispatch.get('action') or ''}".strip()
        draw_panel(
            canvas,
            (layout.top_width, layout.chase_height, layout.width - layout.top_width,
             layout.height - layout.chase_height),
            self._table,
            doing,
        )
        draw_captions(
            canvas, (0, layout.top_height, layout.top_width, layout.height - layout.top_height),
            self._log, now,
        )
        image = np.asarray(canvas)
        self.stats.compose_s += time.perf_counter() - started
        return image

    def close(self) -> FilmStats:
        """Finish the file, write :attr:`stats` to :attr:`stats_path`, free the renderers;
        returns :attr:`stats`. Safe to call twice."""
        if self._writer is not None:
            # The run's last lines (docked, finish) come after the last frame that was due: a
            # closing frame shows them, held for hold_s so that the end can be read.
            image = self.frame()
            for _ in range(max(1, round(self.hold_s * self.fps))):
                self._write(image)
            started = time.perf_counter()
            self._writer.close()
            self.stats.encode_s += time.perf_counter() - started
            self._writer = None
            self.stats.bytes = self.path.stat().st_size
            self.stats_path.write_text(json.dumps(self.stats.as_dict(), indent=1) + "\n")
        for renderer in (getattr(self, "_top", None), getattr(self, "_chase", None)):
            if renderer is not None:
                renderer.close()
        self._top = self._chase = None
        return self.stats

    def __enter__(self) -> "Recorder":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    @staticmethod
    def _body_colour(model: Any, name: str, index: int) -> Tuple[int, int, int]:
        """The colour the scene gives the robot's body (its first visible geom), so that the
        labels match the picture; a fixed palette when the body has no coloured geom."""
        try:
            body = model.body(name).id
        except KeyError:
            body = -1
        for geom in np.flatnonzero(model.geom_bodyid == body):
            r, g, b, a = model.geom_rgba[geom]
            if a > 0 and model.geom_matid[geom] < 0:
                return (int(r * 255), int(g * 255), int(b * 255))
        return _ROBOT_COLOURS[index % len(_ROBOT_COLOURS)]

    def _choose_acting(self, now: float, window_s: float = 2.0, moved_m: float = 0.05) -> str:
        """The robot the chase view follows: the current one while it moves, else the robot that
        moved most in the last ``window_s`` seconds, else the current one (the carrier at first).
        """

        def moved(name: str) -> float:
            track = self._tracks[name]
            x, y = track[-1][1], track[-1][2]
            past = [p for p in track if p[0] >= now - window_s] or track[-1:]
            return max(((x - px) ** 2 + (y - py) ** 2) ** 0.5 for _, px, py in past)

        if self._acting is None:
            self._acting = self._others[0] if self._others else self._robots[0]
        if not any(self._tracks.values()):
            return self._acting
        if moved(self._acting) > moved_m:
            return self._acting
        best = max(self._robots, key=moved)
        if moved(best) > moved_m:
            self._acting = best
        return self._acting

    def _draw_top_overlay(self, canvas: Any, gl_camera: Any, now: float) -> None:
        from PIL import ImageDraw

        layout = self.layout
        draw = ImageDraw.Draw(canvas)

        def to_pixels(points: Sequence[Tuple[float, float]]) -> np.ndarray:
            xyz = np.array([(x, y, 0.05) for x, y in points], dtype=np.float64)
            return project(gl_camera, xyz, layout.top_width, layout.top_height)

        for name, low, high in self._bays:
            (u, v), = to_pixels([((low[0] + high[0]) / 2, (low[1] + high[1]) / 2)])
            colour = (120, 230, 255) if name == self._open_bay else (235, 235, 235)
            draw.text((u, v), name, font=font(15), fill=colour, anchor="mm",
                      stroke_width=2, stroke_fill="black")
        dock = self._dock
        (u, v), = to_pixels([((dock["min"][0] + dock["max"][0]) / 2,
                              (dock["min"][1] + dock["max"][1]) / 2)])
        draw.text((u, v), "dock", font=font(15), fill=(255, 230, 120), anchor="mm",
                  stroke_width=2, stroke_fill="black")
        for index, name in enumerate(self._robots):
            colour = self._colours[index]
            track = self._tracks[name]
            if len(track) >= 2:
                pixels = to_pixels([(x, y) for _, x, y in track])
                draw.line([tuple(p) for p in pixels], fill=colour, width=2)
            x, y, _ = self.world.true_pose(name)
            (u, v), = to_pixels([(x, y)])
            draw.ellipse([u - 7, v - 7, u + 7, v + 7], outline=colour, width=2)
            draw.text((u + 8, v - 8), name, font=font(15), fill=colour, anchor="ld",
                      stroke_width=2, stroke_fill="black")
        draw.text((10, 8), printable(f"t = {now:6.1f} s   (film ×{self.speed:g})"), font=font(18),
                  fill="white", stroke_width=2, stroke_fill="black")
        north = printable("north →" if self._top_camera.azimuth == 180.0 else "north ↑")
        draw.text((layout.top_width - 10, 8), north, font=font(15), fill="white",
                  anchor="ra", stroke_width=2, stroke_fill="black")
