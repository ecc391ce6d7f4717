"""``python -m delkit.mujoco.demo``: one world of the mission in MuJoCo, with its film.

What ``make demo`` runs for the t2 world: ``delkit.warehouse.run(open, backend="mujoco",
render=True, out=DIR)`` writes ``run.jsonl``, ``summary.json``, the tables, the figures and
``DIR/pass_through_<open>.mp4``; this prints the summary, the tables and what the film cost.

Exit status: 0 when the carrier reached the dock with no disagreement, 1 when the run did not,
3 when MuJoCo cannot render here (the message names ``MUJOCO_GL`` and what to install; pass
``--no-render`` to run without the film).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional

__all__ = ["main", "describe"]


def describe(summary: Dict[str, Any], film: Optional[Dict[str, Any]] = None) -> List[str]:
    """The lines the demo prints about a run's summary and, when there is one, its film (the
    recorder's statistics, ``pass_through_<open>.json`` beside the film)."""
    lines = [
        f"reached_goal {summary['reached_goal']}, crossed {summary['crossed_bay']}, "
        f"route {summary['route_m']:.1f} m, {summary['sim_s']:.1f} s simulated in "
        f"{summary['wall_s']:.1f} s wall; disagreements {summary['disagreements']}, "
        f"contradictions {summary['contradictions']}"
        + (f"; reason: {summary['reason']}" if summary.get("reason") else "")
    ]
    if film:
        lines.append(
            f"film {film.get('path', '')}: {film['frames']} frames, {film['film_s']:.1f} s, "
            f"{film['bytes'] / 1e6:.2f} MB; recording took {film['total_s']:.1f} s "
            f"(MuJoCo rendering {film['render_s']:.1f} s, composing {film['compose_s']:.1f} s, "
            f"H.264 {film['encode_s']:.1f} s)"
        )
    return lines


def main(argv: Optional[List[str]] = None) -> int:
    """The command line; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="python -m delkit.mujoco.demo",
        description="Run one world of the pass-through mission in MuJoCo and film it.",
    )
    parser.add_argument("--open", default="t2", help="the world, by its open bay (t1, t2, t3)")
    parser.add_argument("--seed", type=int, default=0, help="the noise seed (default 0)")
    parser.add_argument("--out", required=True, type=Path, help="the output directory")
    parser.add_argument("--no-render", action="store_true", help="no film (no OpenGL needed)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)

    from delkit.mujoco.gl import GLBackendError
    from delkit.warehouse import run

    try:
        summary = run(
            args.open,
            backend="mujoco",
            seed=args.seed,
            out=args.out,
            render=not args.no_render,
            progress=not args.quiet and sys.stderr.isatty(),
        )
    except GLBackendError as error:
        print(f"delkit.mujoco.demo: {error}", file=sys.stderr)
        return 3
    stats = args.out / f"pass_through_{args.open}.json"
    film = json.loads(stats.read_text(encoding="utf-8")) if not args.no_render else None
    if film is not None:
        film["path"] = str(stats.with_suffix(".mp4"))
    for line in describe(summary, film):
        print(line)
    for name in ("table4.txt", "table5.txt"):
        table = args.out / name
        if table.is_file():
            print(table.read_text(encoding="utf-8").rstrip())
    return 0 if summary["reached_goal"] and summary["disagreements"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
