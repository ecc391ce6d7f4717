"""The type stubs say what the native module does: every function and method of the stubs has
the runtime's parameters (names, order, kinds, defaults) as `inspect` reads them from the
module, every property is a property, every static method is static, and every public name
of a stubbed class or module is in its stubs.

A stub default written as `...` stands for "has a default"; any other stub default must be
the runtime's. A runtime default of `...` (PyO3 writes it for a Rust expression such as
`Vec::new()`) matches any stub default.
"""

import ast
import inspect
from pathlib import Path

import pytest

import delkit

PACKAGE = Path(delkit.__file__).parent
MODULES = {
    "_lib.pyi": delkit._lib,
    "mu.pyi": delkit.mu,
    "grid.pyi": delkit.grid,
    "warehouse.pyi": delkit.warehouse,
}
# Members every class gets from Python or PyO3, not part of delkit's API.
INHERITED = {"mro"}


class Parameter:
    def __init__(self, name, kind, default):
        self.name, self.kind, self.default = name, kind, default

    def __repr__(self):
        return f"{self.name}:{self.kind.name}={self.default!r}"


NO_DEFAULT = object()
ANY_DEFAULT = object()


def stub_default(node):
    if node is None:
        return NO_DEFAULT
    if isinstance(node, ast.Constant) and node.value is Ellipsis:
        return ANY_DEFAULT
    return ast.literal_eval(node)


def stub_parameters(function):
    """The parameters of a stub's `def`, `self` left out."""
    args = function.args
    positional = args.posonlyargs + args.args
    defaults = [None] * (len(positional) - len(args.defaults)) + list(args.defaults)
    out = []
    for k, (arg, default) in enumerate(zip(positional, defaults)):
        kind = (
            inspect.Parameter.POSITIONAL_ONLY
            if k < len(args.posonlyargs)
            else inspect.Parameter.POSITIONAL_OR_KEYWORD
        )
        out.append(Parameter(arg.arg, kind, stub_default(default)))
    if args.vararg:
        out.append(Parameter(args.vararg.arg, inspect.Parameter.VAR_POSITIONAL, NO_DEFAULT))
    for arg, default in zip(args.kwonlyargs, args.kw_defaults):
        out.append(Parameter(arg.arg, inspect.Parameter.KEYWORD_ONLY, stub_default(default)))
    if args.kwarg:
        out.append(Parameter(args.kwarg.arg, inspect.Parameter.VAR_KEYWORD, NO_DEFAULT))
    if out and out[0].name in ("self", "cls"):
        out = out[1:]
    return out


def runtime_parameters(value):
    signature = inspect.signature(value)
    out = []
    for p in signature.parameters.values():
        default = NO_DEFAULT if p.default is inspect.Parameter.empty else p.default
        if default is Ellipsis:
            default = ANY_DEFAULT
        out.append(Parameter(p.name, p.kind, default))
    if out and out[0].name in ("self", "cls"):
        out = out[1:]
    return out


def same_kind(stub, runtime):
    # A stub written without `/` for a runtime parameter that is positional-only is a
    # difference worth reporting too: keyword calls that type-check would fail.
    return stub == runtime


def assert_same_parameters(where, stub, runtime):
    assert [p.name for p in stub] == [p.name for p in runtime], (
        f"{where}: stub parameters {stub} but the module has {runtime}"
    )
    for s, r in zip(stub, runtime):
        assert same_kind(s.kind, r.kind), f"{where}({s.name}): {s.kind.name} in the stub, {r.kind.name} at runtime"
        if r.default is ANY_DEFAULT:
            assert s.default is not NO_DEFAULT, f"{where}({s.name}): the stub has no default"
        elif s.default is ANY_DEFAULT:
            assert r.default is not NO_DEFAULT, f"{where}({s.name}): no default at runtime"
        else:
            assert s.default == r.default or (
                s.default is NO_DEFAULT and r.default is NO_DEFAULT
            ), f"{where}({s.name}): default {s.default!r} in the stub, {r.default!r} at runtime"


def is_decorated(function, name):
    return any(isinstance(d, ast.Name) and d.id == name for d in function.decorator_list)


def stub_tree(file):
    return ast.parse((PACKAGE / file).read_text())


def compared(name):
    """Methods whose signature is compared: not the slot wrappers (`__eq__`, `__bool__` …),
    whose parameters Python names itself."""
    return not (name.startswith("__") and name.endswith("__")) or name in {
        "__reduce__",
        "__copy__",
        "__deepcopy__",
    }


def check_class(module, node):
    cls = getattr(module, node.name, None)
    assert cls is not None, f"{module.__name__}.{node.name} is in the stubs only"
    stubbed = set()
    for item in node.body:
        if not isinstance(item, ast.FunctionDef):
            continue
        stubbed.add(item.name)
        where = f"{module.__name__}.{node.name}.{item.name}"
        if item.name == "__init__":
            assert_same_parameters(where, stub_parameters(item), runtime_parameters(cls))
            continue
        assert hasattr(cls, item.name), f"{where} is in the stubs only"
        static = inspect.getattr_static(cls, item.name)
        if is_decorated(item, "property"):
            assert inspect.isdatadescriptor(static), f"{where} is a property in the stubs only"
            continue
        assert not inspect.isdatadescriptor(static), f"{where} is a property at runtime"
        assert isinstance(static, staticmethod) == is_decorated(item, "staticmethod"), (
            f"{where}: static in one of the stubs and the module only"
        )
        if compared(item.name):
            assert_same_parameters(
                where, stub_parameters(item), runtime_parameters(getattr(cls, item.name))
            )
    public = {
        n
        for n in vars(cls)
        if (not n.startswith("_") or n in {"_repr_svg_", "_repr_png_"}) and n not in INHERITED
    }
    missing = public - stubbed
    assert not missing, f"{module.__name__}.{node.name}: not in the stubs: {sorted(missing)}"


@pytest.mark.parametrize("file", sorted(MODULES))
def test_stub_signatures_are_the_runtime_signatures(file):
    module = MODULES[file]
    tree = stub_tree(file)
    names = set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names.add(node.name)
            check_class(module, node)
        elif isinstance(node, ast.FunctionDef):
            names.add(node.name)
            where = f"{module.__name__}.{node.name}"
            assert hasattr(module, node.name), f"{where} is in the stubs only"
            assert_same_parameters(
                where, stub_parameters(node), runtime_parameters(getattr(module, node.name))
            )
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
            assert hasattr(module, node.target.id), f"{module.__name__}.{node.target.id}"
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    exported = getattr(module, "__all__", None) or [
        n for n in vars(module) if not n.startswith("_") and not inspect.ismodule(getattr(module, n))
    ]
    missing = {n for n in exported if not inspect.ismodule(getattr(module, n))} - names
    assert not missing, f"{module.__name__}: not in the stubs: {sorted(missing)}"


def test_the_checker_sees_a_wrong_stub():
    """The comparison can fail: a stub that renames a parameter or drops a default is caught."""
    wrong = ast.parse("def plan(self, strategy='bfs', lenient=False, node_limit=None): ...")
    with pytest.raises(AssertionError, match="default"):
        assert_same_parameters(
            "plan",
            stub_parameters(wrong.body[0])[:1],
            runtime_parameters(delkit.Task.plan)[:1],
        )
    renamed = ast.parse("def load(domain, problm, libraries=...): ...")
    with pytest.raises(AssertionError, match="stub parameters"):
        assert_same_parameters(
            "load", stub_parameters(renamed.body[0]), runtime_parameters(delkit.load)
        )


def test_the_issue_signatures():
    """The names and parameters the issue fixes, read from the module as a user calls them."""

    def names(f):
        return [
            (p.name, p.kind.name, None if p.default is inspect.Parameter.empty else p.default)
            for p in inspect.signature(f).parameters.values()
            if p.name != "self"
        ]

    kw, pos = "KEYWORD_ONLY", "POSITIONAL_OR_KEYWORD"
    assert [n for n, _, _ in names(delkit.load)] == ["domain", "problem", "libraries"]
    assert names(delkit.Task.plan)[:4] == [
        ("strategy", pos, "aostar"),
        ("lenient", pos, False),
        ("node_limit", pos, None),
        ("time_limit", pos, None),
    ]
    assert names(delkit.Task.validate) == [("actions", pos, None), ("lenient", pos, False)]
    assert [n for n, _, _ in names(delkit.Task.trace)][:3] == ["steps", "family", "groups"]
    assert names(delkit.State.holds) == [("formula", pos, None), ("lenient", pos, False)]
    assert names(delkit.State.apply)[:2] == [("action", pos, None), ("outcome", pos, None)]
    assert [n for n, _, _ in names(delkit.State.knowledge_table)] == ["family", "agents", "groups"]
    for evaluate in [delkit.mu.evaluate, delkit.mu.evaluate_reference]:
        assert names(evaluate) == [
            ("formula", pos, None),
            ("atoms", pos, None),
            ("state", kw, None),
            ("epistemic", kw, None),
            ("connectivity", kw, 4),
        ]
    assert [n for n, _, _ in names(delkit.grid.OccupancyGrid.from_numpy)] == [
        "data",
        "resolution",
        "origin",
    ]
    from delkit import plot

    assert names(plot.plot_grid) == [("grid", pos, None), ("ax", kw, None)]
    assert [n for n, _, _ in names(plot.plot_region)][:2] == ["result", "world"]
    assert [n for n, _, _ in names(plot.plot_stage)][:2] == ["result", "world"]
