"""The knowledge panel of the film (the table of the report's Figure 7), read from the model.

Each cell says what an agent, or the scouts' group distributedly, knows about one bay in the
model the executor maintains: ``open`` when ``K_a open(t)`` (``D_G open(t)``) holds, ``shut``
when ``K_a ¬open(t)`` does, ``?`` otherwise. Knowledge is evaluated under strict semantics
(``State.holds``), the semantics the executor checks preconditions with, so a vacuous ``K``
would show as ``?`` and not as knowledge.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Sequence, Tuple

from delkit.mujoco.draw import Colour, fit, font

__all__ = ["KnowledgeTable", "knowledge_table", "draw_panel"]

_CELL_COLOURS: Dict[str, Colour] = {
    "open": (46, 160, 67),
    "shut": (200, 55, 55),
    "?": (90, 90, 96),
}


@dataclass(frozen=True)
class KnowledgeTable:
    """What each row (an agent, or ``D{…}`` for a group) knows of each bay, and the model size."""

    bays: Tuple[str, ...]
    rows: Tuple[Tuple[str, Tuple[str, ...]], ...]
    worlds: int
    designated: int
    #: The formulas of Figure 7 for the world's open bay, with their truth, in display order.
    focus: Tuple[Tuple[str, bool], ...] = field(default=())

    def cell(self, row: str, bay: str) -> str:
        """The cell of ``row`` (an agent's name or ``D{west, east}``) for ``bay``."""
        for name, cells in self.rows:
            if name == row:
                return cells[self.bays.index(bay)]
        raise KeyError(row)


def _verdict(state: "object", modality: str, bay: str) -> str:
    if state.holds(f"{modality} open({bay})"):
        return "open"
    if state.holds(f"{modality} !open({bay})"):
        return "shut"
    return "?"


def knowledge_table(
    state: "object",
    bays: Sequence[str],
    scouts: Sequence[str],
    others: Sequence[str],
    focus_bay: str,
) -> KnowledgeTable:
    """The panel's table for ``state`` (a ``delkit.State``).

    Rows: each scout, the scouts' distributed knowledge ``D{scouts}``, then ``others`` (the
    carrier). ``focus`` lists Figure 7's formulas for ``focus_bay``: ``K_carrier open(t)``
    beside ``D{scouts} open(t)``, then each scout's ``K_i open(t)``.
    """
    group = "D{" + ", ".join(scouts) + "}"
    rows: List[Tuple[str, Tuple[str, ...]]] = []
    for name in scouts:
        rows.append((name, tuple(_verdict(state, f"K {name}", bay) for bay in bays)))
    rows.append((group, tuple(_verdict(state, group, bay) for bay in bays)))
    for name in others:
        rows.append((name, tuple(_verdict(state, f"K {name}", bay) for bay in bays)))
    focus = [(f"K {name} open({focus_bay})", f"K {name}") for name in others]
    focus.append((f"{group} open({focus_bay})", group))
    focus += [(f"K {name} open({focus_bay})", f"K {name}") for name in scouts]
    return KnowledgeTable(
        bays=tuple(bays),
        rows=tuple(rows),
        worlds=state.worlds,
        designated=state.designated,
        focus=tuple((text, state.holds(f"{mod} open({focus_bay})")) for text, mod in focus),
    )


def draw_panel(
    image: "object", box: Tuple[int, int, int, int], table: KnowledgeTable, acting: str
) -> None:
    """Draw ``table`` into ``box`` (left, top, width, height) of a Pillow ``image``."""
    from PIL import ImageDraw

    left, top, width, height = box
    draw = ImageDraw.Draw(image)
    draw.rectangle([left, top, left + width - 1, top + height - 1], fill=(24, 26, 32))
    pad = 14
    y = top + pad
    draw.text((left + pad, y), "What each robot knows", font=font(20), fill=(240, 240, 240))
    y += 28
    worlds = "1 world" if table.worlds == 1 else f"{table.worlds} worlds"
    model = f"model: {worlds}, {table.designated} designated"
    draw.text((left + pad, y), model, font=font(15), fill=(180, 180, 190))
    y += 26
    label_w = 150
    cell_w = (width - 2 * pad - label_w) // max(len(table.bays), 1)
    for i, bay in enumerate(table.bays):
        x = left + pad + label_w + i * cell_w
        draw.text((x + cell_w // 2, y), bay, font=font(16), fill=(220, 220, 220), anchor="mt")
    y += 24
    row_h = 30
    for name, cells in table.rows:
        draw.text((left + pad, y + row_h // 2), name, font=font(16), fill=(230, 230, 230), anchor="lm")
        for i, cell in enumerate(cells):
            x = left + pad + label_w + i * cell_w
            draw.rectangle(
                [x + 3, y + 3, x + cell_w - 3, y + row_h - 3], fill=_CELL_COLOURS[cell]
            )
            draw.text(
                (x + cell_w // 2, y + row_h // 2), cell, font=font(15), fill="white", anchor="mm"
            )
        y += row_h
    y += 14
    for text, holds in table.focus:
        mark, colour = ("yes", (110, 220, 120)) if holds else ("no", (230, 110, 110))
        draw.text((left + pad, y), text, font=font(16), fill=(230, 230, 230))
        draw.text((left + width - pad, y), mark, font=font(16), fill=colour, anchor="ra")
        y += 24
    y += 8
    if acting and y < top + height - 20:
        line = fit(draw, f"acting: {acting}", 15, width - 2 * pad)
        draw.text((left + pad, y), line, font=font(15), fill=(200, 200, 120))
