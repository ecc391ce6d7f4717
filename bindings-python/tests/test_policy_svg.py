"""delkit.plot.policy_svg: Figure 1 drawn without Graphviz, checked on the planned policy."""

import xml.etree.ElementTree as ET

from delkit.plot import policy_svg

SVG = "{http://www.w3.org/2000/svg}"


def test_policy_svg_draws_figure_1(task):
    policy = task.plan()
    svg = ET.fromstring(policy_svg(policy))
    boxes = svg.findall(f"{SVG}rect")
    labels = [t.text for t in svg.findall(f"{SVG}text")]
    # Nine action nodes, the two surveys outlined in red; three goal leaves (double circles).
    assert len(boxes) == policy.nodes == 9
    assert sum(1 for b in boxes if b.get("stroke") == "red") == 2
    assert len(svg.findall(f"{SVG}circle")) == 2 * policy.leaves == 6
    for action in ("survey_east_t3", "survey_west_t1", "cross_carrier_t2"):
        assert action in labels
    # Every node but the root has one incoming edge, and each goal leaf one: 8 + 3.
    assert len(svg.findall(f"{SVG}line")) == policy.nodes - 1 + policy.leaves
    # The outcomes label the surveys' edges.
    assert labels.count("e-shut") == 2 and labels.count("e-open") == 2
    # Depth five: the deepest goal leaf sits five levels under the root.
    ys = sorted({float(c.get("cy")) for c in svg.findall(f"{SVG}circle")})
    root_y = min(float(b.get("y")) for b in boxes) + 15
    assert round((ys[-1] - root_y) / 86) == policy.depth
