"""kinema.load on every format, and the arrays of a Rig: what `kinema info`
says, numpy dtypes and shapes, and read-only views with no copy."""
import json

import numpy as np
import pytest

import kinema
from conftest import BLOB, FIGURE, run_cli, shared_asset


def rigs():
    return [FIGURE, BLOB, "gltf/Fox/Fox.glb", "gltf/RiggedFigure/RiggedFigure.gltf", "course/robot-arm.json"]


def path_of(name):
    return name if name.startswith("/") else shared_asset(name)


@pytest.mark.parametrize("name", rigs())
def test_a_rig_has_what_kinema_info_lists(name):
    path = path_of(name)
    rig = kinema.load(path)
    info = json.loads(run_cli("info", "--json", path))
    assert rig.path == info["file"] and rig.format == info["format"]
    assert rig.bone_names == [b["name"] for b in info["bones"]]
    assert rig.parents.tolist() == [b["parent"] for b in info["bones"]]
    assert rig.lengths.tolist() == [b["length"] for b in info["bones"]]
    assert rig.vertices.shape == (info["vertices"], 3) and rig.faces.shape == (info["faces"], 3)
    assert [(c.name, c.start, c.duration) for c in rig.clips] == [
        (c["name"], c["start"], c["duration"]) for c in info["clips"]]
    assert [m["name"] for m in rig.materials] == [m["name"] for m in info["materials"]]
    assert [m["mesh"] for m in rig.morph_targets] == [m["mesh"] for m in info["morph_targets"]]
    assert rig.not_used == info["not_used"]
    lo, hi = rig.limits
    for bone, low, high in zip(info["bones"], lo, hi):
        assert [x if np.isfinite(x) else None for x in low] == bone["xzx_min"]
        assert [x if np.isfinite(x) else None for x in high] == bone["xzx_max"]


def test_arrays_have_the_documented_dtypes_and_shapes():
    rig = kinema.load(BLOB)
    n, b = len(rig.vertices), len(rig.bone_names)
    expected = {
        "vertices": (np.float64, (n, 3)), "normals": (np.float64, (n, 3)), "faces": (np.int32, (len(rig.faces), 3)),
        "parents": (np.int32, (b,)), "lengths": (np.float64, (b,)), "angles": (np.float64, (b, 3)),
        "rest_transforms": (np.float64, (b, 4, 4)),
    }
    for name, (dtype, shape) in expected.items():
        array = getattr(rig, name)
        assert array.dtype == dtype and array.shape == shape, name
    assert rig.uv is None or (rig.uv.dtype == np.float64 and rig.uv.shape == (n, 2))
    assert rig.weights().shape == (n, b)
    vertex, bone, weight = rig.sparse_weights()
    assert (vertex.dtype, bone.dtype, weight.dtype) == (np.int32, np.int32, np.float64)
    dense = np.zeros((n, b))
    dense[vertex, bone] = weight
    np.testing.assert_array_equal(dense, rig.weights())
    assert rig.morph_targets[0]["targets"] and len(rig.morph_targets[0]["default_weights"]) == len(
        rig.morph_targets[0]["targets"])


def test_mesh_arrays_are_read_only_views_of_the_rig_with_no_copy():
    rig = kinema.load(FIGURE)
    first, second = rig.vertices, rig.vertices
    assert np.shares_memory(first, second), "each access must view the same memory, not copy it"
    assert np.shares_memory(rig.faces, rig.faces) and np.shares_memory(rig.normals, rig.normals)
    for array in (first, rig.faces, rig.normals):
        assert not array.flags.writeable
        with pytest.raises(ValueError):
            array[0, 0] = 0
    del rig  # the view keeps the rig alive
    assert np.isfinite(first).all()


def test_rest_transforms_are_rigid_and_weights_sum_to_one():
    rig = kinema.load(FIGURE)
    R = rig.rest_transforms[:, :3, :3]
    np.testing.assert_allclose(R @ R.transpose(0, 2, 1), np.broadcast_to(np.eye(3), R.shape), atol=1e-12)
    np.testing.assert_array_equal(rig.rest_transforms[:, 3], np.broadcast_to([0, 0, 0, 1], (len(R), 4)))
    np.testing.assert_allclose(rig.weights().sum(axis=1), 1.0, atol=1e-6)


def test_a_document_loads_as_its_rig_with_the_documents_bones(tmp_path):
    document = tmp_path / "figure.kinema"
    doc = kinema.Document.new(FIGURE)
    doc.save(str(document))
    rig = kinema.load(str(document))
    assert rig.rig_path == FIGURE and rig.bone_names == kinema.load(FIGURE).bone_names
    assert kinema.load(FIGURE).rig_path == ""


def test_errors_raise_kinema_error_with_the_file_and_the_problem(tmp_path):
    missing = str(tmp_path / "missing.json")
    with pytest.raises(kinema.Error) as caught:
        kinema.load(missing)
    assert caught.value.file == missing and "cannot open" in caught.value.problem
    assert str(caught.value).startswith(missing + ": ")
    broken = tmp_path / "broken.gltf"
    broken.write_text('{"asset": {"version": "2.0"}, "nodes": [{"children": [0]}], "scenes": [{"nodes": [0]}]}')
    with pytest.raises(kinema.Error) as caught:
        kinema.load(str(broken))
    assert (caught.value.file, caught.value.place) == (str(broken), "nodes[0]")
    assert caught.value.problem == "has more than one parent (glTF nodes form a tree)"
    assert str(caught.value) == f"{broken}: nodes[0]: has more than one parent (glTF nodes form a tree)"
    unknown = tmp_path / "rig.blend"
    unknown.write_text("")
    with pytest.raises(kinema.Error, match="unknown file type"):
        kinema.load(str(unknown))


def test_the_version_is_the_command_lines():
    assert run_cli("--version").strip() == f"kinema {kinema.__version__}"
    assert kinema.__version__.count(".") == 2
