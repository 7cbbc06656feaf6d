"""The .pyi stubs name exactly what the module has, so type checkers and
editors see the real API."""
import ast
import pathlib

import kinema


def stub_names():
    tree = ast.parse((pathlib.Path(kinema.__file__).parent / "__init__.pyi").read_text())
    classes, functions = {}, set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names = set()
            for item in node.body:
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    names.add(item.name)
                elif isinstance(item, ast.AnnAssign):
                    names.add(item.target.id)
            classes[node.name] = names - {"__init__"}
        elif isinstance(node, ast.FunctionDef):
            functions.add(node.name)
    return classes, functions


def public(cls):
    return {name for name in vars(cls) if not name.startswith("_")}


def test_every_class_and_member_of_the_module_is_in_the_stubs_and_no_other():
    classes, functions = stub_names()
    assert set(classes) == {"Clip", "Document", "Error", "Gpu", "Rig"}
    assert functions == {"load"}
    assert set(kinema.__all__) == set(classes) | functions | {"__version__"}
    for name, members in classes.items():
        if name == "Error":
            assert members == {"file", "place", "problem"}
            continue
        assert members == public(getattr(kinema, name)), name
