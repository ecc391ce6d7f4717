"""Text and boxes drawn over the film's frames with Pillow (its embedded font: no system fonts).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Tuple

__all__ = ["font", "fit", "Colour"]

Colour = Tuple[int, int, int]


@lru_cache(maxsize=None)
def font(size: int) -> "object":
    """Pillow's embedded scalable font at ``size`` pixels (Pillow 10.1 or later)."""
    from PIL import ImageFont

    return ImageFont.load_default(size=size)


def fit(draw: "object", text: str, size: int, width: int) -> str:
    """``text`` cut (with "...") so that it is at most ``width`` pixels wide."""
    face = font(size)
    if draw.textlength(text, font=face) <= width:
        return text
    low, high = 0, len(text)
    while low < high:
        mid = (low + high + 1) // 2
        if draw.textlength(text[:mid] + "...", font=face) <= width:
            low = mid
        else:
            high = mid - 1
    return text[:low] + "..."
