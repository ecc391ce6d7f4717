"""The scene descriptions the MuJoCo tests use: the report's layout (``Layout.default()``) and
its worlds' scenes (``Layout.scene(world)``, the JSON of ``pass-through scene --open``)."""

from pathlib import Path

from delkit.warehouse import Layout

REPO = Path(__file__).resolve().parents[2]


def layout():
    """The report's layout as MujocoWorld takes it."""
    return Layout.default()


def scene(world, **kwargs):
    """The scene description of one world of the report's layout."""
    return Layout.default().scene(world, **kwargs)
