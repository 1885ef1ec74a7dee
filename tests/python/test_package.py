"""The package as a user meets it: every public name documented and typed, help() useful."""

import ast
import dataclasses
import inspect
import pathlib
import pydoc
import re

import visforce

STUBS = pathlib.Path(visforce.__file__).with_name("_visforce.pyi")


def stub_names():
    """Top-level names, and Class.member names, that _visforce.pyi declares."""
    tree = ast.parse(STUBS.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        if isinstance(node, ast.ClassDef):
            for member in node.body:
                if isinstance(member, ast.FunctionDef):
                    names.add(f"{node.name}.{member.name}")
                elif isinstance(member, ast.AnnAssign) and isinstance(member.target, ast.Name):
                    names.add(f"{node.name}.{member.target.id}")
    return names


def public_members(cls):
    return [n for n, _ in inspect.getmembers(cls) if not n.startswith("_")]


def test_every_public_name_has_a_docstring():
    for name in visforce.__all__:
        if name == "__version__":
            continue
        obj = getattr(visforce, name)
        assert (obj.__doc__ or "").strip(), f"visforce.{name} has no docstring"
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            # A record's fields are described in its class docstring, where autodoc shows them.
            fields = {f.name for f in dataclasses.fields(obj)} if dataclasses.is_dataclass(obj) else set()
            for field in fields:
                assert re.search(rf"\b{field}\b", obj.__doc__), f"visforce.{name}.{field} is not in its class docstring"
            for member in set(public_members(obj)) - fields:
                doc = getattr(obj, member).__doc__ or ""
                assert doc.strip(), f"visforce.{name}.{member} has no docstring"


def test_every_name_of_the_extension_is_in_the_stubs():
    from visforce import _visforce

    declared = stub_names()
    for name in dir(_visforce):
        if name.startswith("__"):
            continue
        obj = getattr(_visforce, name)
        assert name in declared, f"_visforce.{name} is not in {STUBS.name}"
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for member in public_members(obj):
                assert f"{name}.{member}" in declared, f"_visforce.{name}.{member} is not in {STUBS.name}"


def test_help_of_run_says_what_it_does():
    text = pydoc.render_doc(visforce.run, renderer=pydoc.plaintext)
    assert "run(scenario" in text and "GIL" in text and "ScenarioError" in text


def test_public_classes_are_named_as_users_import_them():
    assert visforce.Scenario.__module__ == "visforce"
    assert visforce.ScenarioError.__module__ == "visforce"
    assert repr(visforce.ScenarioError("x")).startswith("ScenarioError(")
    assert issubclass(visforce.ScenarioError, ValueError)
    assert issubclass(visforce.RenderingUnavailable, RuntimeError)
