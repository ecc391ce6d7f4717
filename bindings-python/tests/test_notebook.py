"""examples/notebooks/pass_through.ipynb runs from top to bottom with no error (nbclient).

The notebook plans, prints Table 2, runs the t2 world in MuJoCo step by step (no film: a
recorder without a file renders only the stills at each action), asserts that the carrier
reached the dock through t2 with zero disagreements, and shows the maps, regions and frames.
"""

from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("mujoco")

NOTEBOOK = Path(__file__).resolve().parents[2] / "examples" / "notebooks" / "pass_through.ipynb"


def test_the_notebook_executes_without_error():
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        notebook,
        timeout=600,
        kernel_name="python3",
        resources={"metadata": {"path": str(NOTEBOOK.parent)}},
    )
    client.execute()  # raises CellExecutionError, naming the cell, on any error
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    # Figure 1's policy, Table 2's fourth row, the run through t2.
    assert "policy: 9 nodes, depth 5, 3 leaves" in text
    html = "".join(o.get("data", {}).get("text/html", "") for o in outputs)
    assert "<td>survey_west_t1 → e-shut</td><td>3</td><td>1</td><td>{t2, t3}</td><td>{t1, t2}</td><td>{t1, t2}</td><td>{t2}</td>" in html
    assert '"crossed_bay": "t2"' in text
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    svgs = [o for o in outputs if "image/svg+xml" in o.get("data", {})]
    # Three own maps, the knowledge map, two regions, and at least one frame; the policy SVG.
    assert len(images) >= 7 and len(svgs) == 1
