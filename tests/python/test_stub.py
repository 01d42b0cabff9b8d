"""The type stub (python/gmsm/_gmsm.pyi) and the native module agree: the same public names,
and for every function and method the same parameters with the same defaults."""

import ast
import inspect
import pathlib

import pytest

import gmsm._gmsm as native

STUB = pathlib.Path(__file__).resolve().parents[2] / "python" / "gmsm" / "_gmsm.pyi"

# Dunder methods that are part of the API (the rest are Python's own).
API_DUNDERS = {"__init__", "__getitem__", "__contains__", "__len__", "__iter__"}


def stub():
    """{name: ("function", params) | ("class", {member: kind or params})} from the stub."""
    tree = ast.parse(STUB.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out[node.name] = ("function", params_of(node))
        elif isinstance(node, ast.ClassDef):
            members = {}
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    decorators = {d.id for d in item.decorator_list if isinstance(d, ast.Name)}
                    members[item.name] = "property" if "property" in decorators else params_of(item)
                elif isinstance(item, ast.AnnAssign):
                    members[item.target.id] = "attribute"
            out[node.name] = ("class", members)
    return out


def params_of(fn):
    """[(name, kind, default)] with `self` left out; kinds as inspect names them."""
    a, out = fn.args, []
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + [ast.literal_eval(d) for d in a.defaults]
    for arg, default in zip(positional, defaults):
        if arg.arg != "self":
            out.append((arg.arg, "POSITIONAL_OR_KEYWORD", default))
    for arg, default in zip(a.kwonlyargs, a.kw_defaults):
        out.append((arg.arg, "KEYWORD_ONLY", None if default is None else ast.literal_eval(default)))
    return out


def runtime_params(obj):
    sig = inspect.signature(obj)
    out = []
    for p in sig.parameters.values():
        if p.name in ("self", "cls", "$self"):
            continue
        kind = "KEYWORD_ONLY" if p.kind is p.KEYWORD_ONLY else "POSITIONAL_OR_KEYWORD"
        out.append((p.name, kind, None if p.default is p.empty else p.default))
    return out


def test_the_module_exports_what_the_stub_declares():
    public = {n for n in dir(native) if not n.startswith("_")}
    assert public == set(stub()), (sorted(public), sorted(stub()))


@pytest.mark.parametrize("name", sorted(stub()))
def test_each_name_has_the_stubs_signature(name):
    kind, declared = stub()[name]
    obj = getattr(native, name)
    if kind == "function":
        assert runtime_params(obj) == declared, name
        return
    runtime = {m for m in vars(obj) if not m.startswith("_") or m in API_DUNDERS}
    if getattr(obj, "__text_signature__", None) is not None:
        runtime.add("__init__")  # a constructor (#[new]) gives the class a signature
    attributes = {m for m, k in declared.items() if k == "attribute"}
    # Exception attributes are set on each instance (tests in test_errors.py check them).
    assert runtime == set(declared) - attributes, (name, sorted(runtime), sorted(declared))
    for member, spec in declared.items():
        if spec in ("attribute", "property"):
            if spec == "property":
                assert inspect.isdatadescriptor(vars(obj)[member]), f"{name}.{member} is not a property"
            continue
        target = obj if member == "__init__" else getattr(obj, member)
        assert runtime_params(target) == spec, f"{name}.{member}"
