"""Text drawn over the film's frames with Pillow, in a font that has the log's symbols.

The run log writes ``¬open``, ``carrier ∈ W`` and ``∉``; Pillow's embedded font has none of
those glyphs, so frames are lettered in DejaVu Sans, taken from matplotlib's own data (a
dependency of ``delkit[plot]`` and of the tests) or from the system's fonts. Without either,
Pillow's embedded font is used and :func:`printable` spells the symbols in ASCII.
"""

from __future__ import annotations

import importlib.util
from functools import lru_cache
from pathlib import Path
from typing import Optional, Tuple

__all__ = ["font", "fit", "printable", "Colour", "font_path"]

Colour = Tuple[int, int, int]

_SYSTEM_FONTS = (
    Path("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"),
    Path("/usr/share/fonts/TTF/DejaVuSans.ttf"),
)
_ASCII = {"¬": "not ", "∉": "not in", "∈": "in", "→": "->", "×": "x", "…": "..."}


@lru_cache(maxsize=None)
def font_path() -> Optional[Path]:
    """DejaVu Sans: matplotlib's copy if matplotlib is installed, else the system's, else None."""
    spec = importlib.util.find_spec("matplotlib")
    candidates = list(_SYSTEM_FONTS)
    if spec is not None and spec.origin is not None:
        candidates.insert(0, Path(spec.origin).parent / "mpl-data" / "fonts" / "ttf" / "DejaVuSans.ttf")
    return next((path for path in candidates if path.is_file()), None)


@lru_cache(maxsize=None)
def font(size: int) -> "object":
    """The frames' font at ``size`` pixels."""
    from PIL import ImageFont

    path = font_path()
    if path is not None:
        return ImageFont.truetype(str(path), size)
    return ImageFont.load_default(size=size)


def printable(text: str) -> str:
    """``text`` as the frames' font can draw it (symbols spelt out without DejaVu Sans)."""
    if font_path() is not None:
        return text
    for symbol, spelt in _ASCII.items():
        text = text.replace(symbol, spelt)
    return text


def fit(draw: "object", text: str, size: int, width: int) -> str:
    """``text`` (made :func:`printable`) cut with "…" to at most ``width`` pixels."""
    face = font(size)
    text = printable(text)
    if draw.textlength(text, font=face) <= width:
        return text
    ellipsis = printable("…")
    low, high = 0, len(text)
    while low < high:
        mid = (low + high + 1) // 2
        if draw.textlength(text[:mid] + ellipsis, font=face) <= width:
            low = mid
        else:
            high = mid - 1
    return text[:low] + ellipsis
