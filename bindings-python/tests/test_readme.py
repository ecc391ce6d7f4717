"""The README's Python quickstart runs as written, from the repository root."""

import os
import re

from conftest import REPO


def python_blocks():
    text = (REPO / "README.md").read_text()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_readme_quickstart_runs(capsys):
    blocks = python_blocks()
    assert blocks, "the README has no python block"
    here = os.getcwd()
    os.chdir(REPO)
    try:
        for block in blocks:
            exec(compile(block, "README.md", "exec"), {"__name__": "readme"})
    finally:
        os.chdir(here)
    printed = capsys.readouterr().out
    assert "cross_carrier_t2 1 1 ['t2'] ['t2']" in printed
    assert "K_carrier open(t2)" in printed and "9 nodes, 3 leaves, depth 5" in printed
    assert "'bay': 't2'" in printed
