"""The type stubs and the native module name the same things, and the package is typed."""

import ast
from pathlib import Path

import delkit

PACKAGE = Path(delkit.__file__).parent


def stub_names(name):
    tree = ast.parse((PACKAGE / name).read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {
                n.name for n in node.body if isinstance(n, ast.FunctionDef) and n.name != "__init__"
            }
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = set()
    return out


def check(stubs, module):
    for name, members in stubs.items():
        assert hasattr(module, name), f"{module.__name__}.{name} is in the stubs only"
        for member in members:
            assert hasattr(getattr(module, name), member), f"{name}.{member} is in the stubs only"


def test_stubs_match_the_module():
    assert (PACKAGE / "py.typed").exists()
    check(stub_names("_lib.pyi"), delkit._lib)
    check(stub_names("mu.pyi"), delkit.mu)
    check(stub_names("grid.pyi"), delkit.grid)
    check(stub_names("warehouse.pyi"), delkit.warehouse)
    public = {n for n in dir(delkit._lib) if not n.startswith("__")}
    stubbed = set(stub_names("_lib.pyi")) | {"mu", "grid", "warehouse"}
    assert public <= stubbed, f"not in the stubs: {public - stubbed}"


def test_reprs_are_constructor_style(task):
    for value in [task, task.initial_state(), task.plan(), task.validate(task.plan())]:
        text = repr(value)
        assert text.startswith(type(value).__name__ + "(") and text.endswith(")")
