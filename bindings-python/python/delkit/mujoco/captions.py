"""The film's captions: lines of the run log, each shown from the instant it was written.

A caption is a ``run.jsonl`` event (what ``Mission.take_events()`` returns): it appears in the
first frame at or after its ``time`` and scrolls up as newer lines arrive, so the strip under
the top view reads like the log's tail at that moment of the run.
"""

from __future__ import annotations

from typing import Any, Dict, List, Sequence, Tuple

from delkit.mujoco.draw import fit, font

__all__ = ["caption_text", "CaptionLog", "draw_captions"]


def caption_text(event: Dict[str, Any]) -> str:
    """One log line as a caption: ``  42.3 s  east     the message``."""
    robot = event.get("robot") or ""
    return f"{float(event.get('time', 0.0)):6.1f} s  {robot:<8} {event.get('message', '')}"


class CaptionLog:
    """The events seen so far, in the order they were written."""

    def __init__(self) -> None:
        self._events: List[Dict[str, Any]] = []

    def extend(self, events: Sequence[Dict[str, Any]]) -> None:
        """Append the events just taken from the mission."""
        self._events.extend(events)

    def __len__(self) -> int:
        return len(self._events)

    def tail(self, now: float, lines: int) -> List[Tuple[Dict[str, Any], float]]:
        """The last ``lines`` events written at or before ``now``, each with its age in seconds."""
        shown = [e for e in self._events if float(e.get("time", 0.0)) <= now + 1e-9]
        return [(e, now - float(e.get("time", 0.0))) for e in shown[-lines:]]

    def last(self, kind: str) -> Dict[str, Any] | None:
        """The newest event of ``kind`` (``dispatch``, ``exchange``, …), if any."""
        for event in reversed(self._events):
            if event.get("kind") == kind:
                return event
        return None


def draw_captions(
    image: "object",
    box: Tuple[int, int, int, int],
    log: CaptionLog,
    now: float,
    lines: int = 7,
    fresh_s: float = 4.0,
) -> None:
    """Draw the log's tail at ``now`` into ``box``; lines younger than ``fresh_s`` stand out."""
    from PIL import ImageDraw

    left, top, width, height = box
    draw = ImageDraw.Draw(image)
    draw.rectangle([left, top, left + width - 1, top + height - 1], fill=(14, 15, 18))
    pad, size = 12, 16
    draw.text((left + pad, top + 8), "run log", font=font(14), fill=(140, 140, 150))
    line_h = (height - 34) // lines
    y = top + 30
    for event, age in log.tail(now, lines):
        colour = (255, 236, 140) if age < fresh_s else (175, 175, 180)
        if event.get("kind") in ("disagreement", "contradiction"):
            colour = (255, 120, 120)
        text = fit(draw, caption_text(event), size, width - 2 * pad)
        draw.text((left + pad, y), text, font=font(size), fill=colour)
        y += line_h
