"""Plot helpers for grids and mu results (matplotlib: ``pip install delkit[plot]``).

Every helper draws into ``ax`` (a new figure's axes when None) with row 0 at the bottom, as
the grid's origin is, and returns the axes.
"""

from __future__ import annotations

from typing import Any


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    try:
        import matplotlib.pyplot as plt
    except ImportError as missing:  # pragma: no cover - exercised without matplotlib only
        raise ImportError(
            "delkit.plot needs matplotlib: pip install 'delkit[plot]'"
        ) from missing
    _, ax = plt.subplots()
    return ax


def _check_grid(grid: Any) -> None:
    from delkit.grid import OccupancyGrid

    if not isinstance(grid, OccupancyGrid):
        raise TypeError(f"grid: expected a delkit.grid.OccupancyGrid, got {type(grid).__name__}")


def _check_world(result: Any, world: Any) -> int:
    """The world's index, checked against the result's worlds."""
    import operator

    from delkit.mu import MuResult

    if not isinstance(result, MuResult):
        raise TypeError(f"result: expected a delkit.mu.MuResult, got {type(result).__name__}")
    if isinstance(world, bool):
        raise TypeError("world: expected an int, got bool")
    try:
        index = operator.index(world)
    except TypeError:
        raise TypeError(f"world: expected an int, got {type(world).__name__}") from None
    worlds = result.region.shape[0]
    if not 0 <= index < worlds:
        raise ValueError(f"world: {index} out of range (the result has {worlds} worlds)")
    return index


def plot_grid(grid: Any, *, ax: Any = None) -> Any:
    """The grid as map_server shows it: free white, occupied black, unknown grey."""
    import numpy as np

    _check_grid(grid)
    ax = _axes(ax)
    data = grid.to_numpy().astype(np.float32)
    shade = 1.0 - data / 100.0
    shade[data < 0] = 205.0 / 255.0
    height, width = grid.shape
    x0, y0, _ = grid.origin
    r = grid.resolution
    ax.imshow(
        shade,
        cmap="gray",
        vmin=0.0,
        vmax=1.0,
        origin="lower",
        extent=(x0, x0 + width * r, y0, y0 + height * r),
        interpolation="nearest",
    )
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return ax


def plot_region(result: Any, world: int, *, ax: Any = None) -> Any:
    """The region of ``result`` at ``world``, in cells."""
    world = _check_world(result, world)
    ax = _axes(ax)
    ax.imshow(result.region[world], cmap="Blues", origin="lower", interpolation="nearest")
    ax.set_title(f"region at world {world}: {int(result.region[world].sum())} cells")
    ax.set_xlabel("x (cell)")
    ax.set_ylabel("y (cell)")
    return ax


def plot_stage(result: Any, world: int, *, ax: Any = None) -> Any:
    """The stage (Kleene iteration of entry) of each cell at ``world``; cells without one blank."""
    import numpy as np

    world = _check_world(result, world)
    ax = _axes(ax)
    stage = np.ma.masked_less(result.stage[world], 0)
    image = ax.imshow(stage, cmap="viridis", origin="lower", interpolation="nearest")
    ax.figure.colorbar(image, ax=ax, label="stage")
    ax.set_title(f"stages at world {world}: {result.iterations} iterations")
    ax.set_xlabel("x (cell)")
    ax.set_ylabel("y (cell)")
    return ax


__all__ = ["plot_grid", "plot_region", "plot_stage"]


def policy_svg(policy: Any, *, node_width: int = 210, level_height: int = 86) -> str:
    """The policy as an SVG picture in the look of the report's Figure 1, without Graphviz.

    Nodes are actions (sensing nodes outlined in red), edges carry the observed event, and each
    goal leaf is a small double circle. ``Policy._repr_svg_`` uses Graphviz's ``dot`` when it is
    installed; this draws the same graph with a layered tree layout (each node centred over its
    children, leaves left to right in the order of the branches) and needs nothing.

    # Complexity

    Linear in the policy's nodes and branches.
    """
    import json
    from xml.sax.saxutils import escape

    from delkit import Policy

    if not isinstance(policy, Policy):
        raise TypeError(f"policy: expected a delkit.Policy, got {type(policy).__name__}")
    document = json.loads(policy.to_json())
    document = document.get("policy", document)
    nodes = document["nodes"]
    root = document.get("root")
    # Positions: (column, depth). A goal leaf is ("goal", k); an action node is its index.
    place: dict = {}
    edges: list = []
    next_column = [0.0]
    goals = [0]

    def visit(key: Any, depth: int) -> float:
        if key in place:
            return place[key][0]
        if isinstance(key, tuple):
            column = next_column[0]
            next_column[0] += 0.6
            place[key] = (column, depth)
            return column
        children = []
        for branch in nodes[key]["branches"]:
            if branch["next"] is None:
                child = ("goal", goals[0])
                goals[0] += 1
            else:
                child = branch["next"]
            edges.append((key, child, branch.get("event")))
            children.append(visit(child, depth + 1))
        column = sum(children) / len(children) if children else next_column[0]
        if not children:
            next_column[0] += 1.0
        place[key] = (column, depth)
        return column

    if root is not None:
        visit(root, 0)
    columns = [c for c, _ in place.values()] or [0.0]
    depth = max((d for _, d in place.values()), default=0)
    margin = 20
    width = int((max(columns) - min(columns)) * node_width + node_width + 2 * margin)
    height = int(depth * level_height + 60 + 2 * margin)

    def centre(key: Any) -> tuple:
        column, d = place[key]
        return (
            margin + node_width / 2 + (column - min(columns)) * node_width,
            margin + 20 + d * level_height,
        )

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="Helvetica, Arial, sans-serif" '
        'font-size="12">',
        '<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" '
        'markerHeight="7" orient="auto"><path d="M0,0 L10,5 L0,10 z" fill="#333"/></marker>'
        "</defs>",
    ]
    for parent, child, event in edges:
        (x0, y0), (x1, y1) = centre(parent), centre(child)
        end = y1 - (9 if isinstance(child, tuple) else 15)
        out.append(
            f'<line x1="{x0:.1f}" y1="{y0 + 15:.1f}" x2="{x1:.1f}" y2="{end:.1f}" '
            'stroke="#333" marker-end="url(#arrow)"/>'
        )
        if event:
            out.append(
                f'<text x="{(x0 + x1) / 2 + 4:.1f}" y="{(y0 + end) / 2 + 8:.1f}" '
                f'fill="#444">{escape(event)}</text>'
            )
    for key in place:
        x, y = centre(key)
        if isinstance(key, tuple):
            out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="8" fill="none" stroke="#333"/>')
            out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="5" fill="none" stroke="#333"/>')
            continue
        node = nodes[key]
        stroke = 'stroke="red" stroke-width="2"' if node["sensing"] else 'stroke="#333"'
        box = node_width - 24
        out.append(
            f'<rect x="{x - box / 2:.1f}" y="{y - 15:.1f}" width="{box}" height="30" rx="8" '
            f'fill="white" {stroke}/>'
        )
        out.append(
            f'<text x="{x:.1f}" y="{y + 4:.1f}" text-anchor="middle">'
            f"{escape(node['action'])}</text>"
        )
    out.append("</svg>")
    return "\n".join(out)
