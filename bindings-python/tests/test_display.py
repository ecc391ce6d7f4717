"""Notebook display whatever the machine has: `_repr_svg_` is None without Graphviz's `dot`
(or with a `dot` that fails) and the SVG `dot` writes with one; grids display as PNG; the
package declares its `plot` extra."""

import importlib.metadata
import os
import stat

import numpy as np
import pytest

from delkit.grid import KnowledgeMap, OccupancyGrid


def fake_dot(directory, script):
    path = directory / "dot"
    path.write_text("#!/bin/sh\n" + script)
    path.chmod(path.stat().st_mode | stat.S_IEXEC)
    return directory


def test_svg_is_none_without_dot(task, tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))  # an empty directory: no `dot` anywhere
    assert task.initial_state()._repr_svg_() is None
    assert task.plan()._repr_svg_() is None


def test_svg_is_none_when_dot_fails(task, tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(fake_dot(tmp_path, "cat > /dev/null; exit 3\n")))
    assert task.initial_state()._repr_svg_() is None
    assert task.plan()._repr_svg_() is None


def test_svg_is_what_dot_writes(task, tmp_path, monkeypatch):
    # A `dot` that answers with the size of the graph it was given, so that the test sees both
    # that the DOT text went in and that the answer came out.
    script = 'printf "<svg>%s</svg>" "$(wc -c)"\n'
    monkeypatch.setenv("PATH", str(fake_dot(tmp_path, script)) + os.pathsep + "/usr/bin:/bin")
    state, policy = task.initial_state(), task.plan()
    for value in [state, policy]:
        svg = value._repr_svg_()
        assert svg is not None and svg.startswith("<svg>")
        assert int(svg[5:-6]) == len(value.to_dot().encode())


def test_grids_display_as_png():
    data = np.zeros((3, 4), dtype=np.int8)
    data[0, 0], data[2, 3] = -1, 100
    grid = OccupancyGrid.from_numpy(data, 0.05)
    png = grid._repr_png_()
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    # The IHDR chunk: width then height, big-endian, one pixel per cell.
    assert int.from_bytes(png[16:20], "big") == 4 and int.from_bytes(png[20:24], "big") == 3
    k = KnowledgeMap(grid)
    k.add_source("me")
    k.merge("me", grid)
    assert k._repr_png_().startswith(b"\x89PNG")


def test_the_plot_extra_is_declared():
    requires = importlib.metadata.requires("delkit") or []
    plot = [r for r in requires if "extra ==" in r and "plot" in r.split("extra ==")[1]]
    assert any(r.startswith("matplotlib") for r in plot), requires
    # The core does not need matplotlib.
    core = [r for r in requires if "extra ==" not in r]
    assert not any(r.startswith("matplotlib") for r in core), requires


def test_plot_names_the_extra_when_matplotlib_is_missing(monkeypatch):
    import builtins

    from delkit import plot

    real_import = builtins.__import__

    def without_matplotlib(name, *args, **kwargs):
        if name.startswith("matplotlib"):
            raise ImportError("No module named 'matplotlib'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", without_matplotlib)
    with pytest.raises(ImportError, match=r"delkit\[plot\]"):
        plot.plot_grid(OccupancyGrid.unknown(2, 2, 0.1))
