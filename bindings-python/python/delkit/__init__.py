"""delkit: multi-agent epistemic planning over maps that robots build.

The Python face of delkit's Rust crates: EPDDL tasks, epistemic states and product update,
planning (AO*, BFS, A*, greedy) and plan validation under strict semantics, mu-calculus
fixed points over grid cells x worlds (``delkit.mu``), occupancy grids with provenance
(``delkit.grid``), the report's warehouse mission (``delkit.warehouse``: the layout, the Rust
simulator, the executor and ``run``; ``delkit.mujoco`` for the MuJoCo world), and plot helpers
(``delkit.plot``, needs ``delkit[plot]``).

Long calls (loading, planning, validation, mu evaluation, map I/O) release the GIL.
"""

from delkit._lib import (
    GridError,
    InternalError,
    LayoutError,
    ParseError,
    PlanningError,
    Policy,
    State,
    Task,
    UnknownNameError,
    Validation,
    __version__,
    load,
    load_ground_json,
)
from delkit import grid, mu, warehouse

__all__ = [
    "GridError",
    "InternalError",
    "LayoutError",
    "ParseError",
    "PlanningError",
    "Policy",
    "State",
    "Task",
    "UnknownNameError",
    "Validation",
    "__version__",
    "load",
    "grid",
    "load_ground_json",
    "mu",
    "warehouse",
]
