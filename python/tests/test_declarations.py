"""The result classes are declared in three places on the Python side (the
extension's dicts, the dataclasses of lepp/__init__.py, the stub
lepp/__init__.pyi); the dicts and the dataclasses cannot drift apart (a
missing or extra key fails the constructor), and this test keeps the stub in
step with the dataclasses."""

import ast
import dataclasses
import pathlib

import pytest

import lepp

STUB = pathlib.Path(lepp.__file__).with_name("__init__.pyi")
RESULTS = ["RefineStats", "QualityStats", "CoarsenStats", "Progress", "TetRefineStats", "TetProgress"]


def stub_classes():
    tree = ast.parse(STUB.read_text())
    return {node.name: node for node in tree.body if isinstance(node, ast.ClassDef)}


def test_the_stub_declares_the_fields_the_classes_have():
    classes = stub_classes()
    for name in RESULTS:
        node = classes[name]
        declared = [s.target.id for s in node.body if isinstance(s, ast.AnnAssign)]
        actual = [f.name for f in dataclasses.fields(getattr(lepp, name))]
        assert declared == actual, f"{name}: the stub says {declared}, the class has {actual}"
        decorators = [ast.unparse(d) for d in node.decorator_list]
        assert "dataclass(frozen=True)" in decorators, f"{name}: the stub does not say it is a frozen dataclass"


def test_a_call_fills_every_field():
    m = lepp.Mesh([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], [[0, 1, 2]])
    m.mark_all()
    for stats in [m.refine(), m.refine_quality(min_angle=20.0)]:
        for f in dataclasses.fields(stats):
            assert getattr(stats, f.name) is not None, f.name
    t = lepp.TetMesh([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [[0, 1, 2, 3]])
    t.mark_all()
    stats = t.refine()
    for f in dataclasses.fields(stats):
        assert getattr(stats, f.name) is not None, f.name


@pytest.mark.parametrize("name", ["Mesh", "TetMesh"])
def test_the_stub_declares_every_public_member_of_the_mesh_classes(name):
    node = stub_classes()[name]
    declared = {s.name for s in node.body if isinstance(s, ast.FunctionDef)}
    actual = {member for member in vars(getattr(lepp, name)) if not member.startswith("_")}
    assert actual - declared == set(), f"missing from the stub: {sorted(actual - declared)}"
    assert declared - actual - {"__init__", "__copy__", "__deepcopy__"} == set()
