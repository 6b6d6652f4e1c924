"""The type stubs describe the runtime API, and everything public has a docstring."""

import ast
import inspect
from pathlib import Path

import stablegrasp as sg
import stablegrasp.distributed as distributed
from stablegrasp import _core

STUBS = Path(__file__).resolve().parents[1] / "stablegrasp"


def stub_names(path):
    """Top-level names of a stub file, with the members of each class."""
    tree = ast.parse(path.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = set()
    return out


def public_members(cls):
    return {n for n in dir(cls) if not n.startswith("_")}


def test_core_stub_matches_the_native_module():
    stubs = stub_names(STUBS / "_core.pyi")
    for name, members in stubs.items():
        obj = getattr(_core, name)  # every stubbed name exists
        if inspect.isclass(obj) and name != "DesignError":
            assert public_members(obj) == {m for m in members if not m.startswith("_")}, name
    runtime = {n for n in dir(_core) if not n.startswith("__")}
    assert runtime - {"_core"} <= set(stubs)  # and every runtime name is stubbed


def test_package_stub_lists_the_package_api():
    stubs = stub_names(STUBS / "__init__.pyi")
    text = (STUBS / "__init__.pyi").read_text()
    for name in sg.__all__:
        assert name in stubs or ("import %s as %s" % (name, name)) in text or name + ":" in text


def test_everything_public_has_a_docstring():
    objects = [sg, sg.sweep, distributed, distributed.sweep]
    for cls in [sg.Design, sg.Equilibrium, sg.Pullout, sg.GeneralDesign]:
        objects.append(cls)
        objects.extend(getattr(cls, n) for n in public_members(cls))
    missing = [repr(o) for o in objects if not (getattr(o, "__doc__", None) or "").strip()]
    assert missing == []
