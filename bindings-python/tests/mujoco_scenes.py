"""The scene descriptions the MuJoCo tests use: ``Layout.default().scene(world)`` from
delkit.warehouse, or, where that is not built yet, the JSON of ``pass-through scene --open``
(the same description, from the same Rust code)."""

import functools
import json
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


@functools.lru_cache(maxsize=None)
def _json_scene(world):
    binary = REPO / "target" / "release" / "pass-through"
    if binary.exists():
        cmd = [str(binary)]
    else:
        cmd = ["cargo", "run", "--quiet", "--release", "-p", "pass-through", "--bin",
               "pass-through", "--"]
    out = subprocess.run(
        [*cmd, "scene", "--open", world, "--out", "-"],
        cwd=REPO, check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)


def layout():
    """The report's layout as MujocoWorld takes it."""
    try:
        from delkit.warehouse import Layout

        return Layout.default()
    except (ImportError, AttributeError):
        return _json_scene("t2") | {"worlds": _json_scene("t2")["worlds"]}


def scene(world, **kwargs):
    """The scene description of one world of the report's layout."""
    try:
        from delkit.warehouse import Layout

        return Layout.default().scene(world, **kwargs)
    except (ImportError, AttributeError):
        return _json_scene(world)
