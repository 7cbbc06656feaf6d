"""kinema.Document: edits through the editor's commands with exact undo, save
and reopen, export as `kinema export` does."""
import numpy as np
import pytest

import kinema
from conftest import BLOB, FIGURE, read_obj, run_cli


def plain(keys):
    return [(t, angles.tolist()) for t, angles in keys]


def test_edits_key_limits_and_targets_and_undo_gives_back_the_exact_state(tmp_path):
    doc = kinema.Document.new(FIGURE)
    assert doc.path == "" and doc.rig_path == FIGURE and not doc.dirty
    before = doc.angles
    keys_before = {bone: plain(doc.keys(bone)) for bone in (3, "spine")}
    limits_before = [limit.tolist() for limit in doc.limits("spine")]
    doc.set_limits("spine", [-10, -30, -10], [10, 30, 10])
    doc.set_angles("spine", [0.0, 50.0, 0.0])
    np.testing.assert_array_equal(doc.angles[doc.bone_names.index("spine")], [0.0, 30.0, 0.0])  # clamped
    doc.insert_key("spine", 0.5)
    doc.insert_key(3, 1.0, angles=[5.0, 5.0, 0.0])
    assert 0.5 in [t for t, _ in doc.keys("spine")]
    np.testing.assert_array_equal(dict(doc.keys(3))[1.0], [5.0, 5.0, 0.0])
    doc.add_target(7, [0.5, 1.0, 0.2])
    doc.move_target(0, [0.6, 1.0, 0.2])
    np.testing.assert_array_equal(doc.targets[0]["position"], [0.6, 1.0, 0.2])
    assert doc.dirty
    lo, hi = doc.limits("spine")
    np.testing.assert_array_equal(lo, [-10, -30, -10])
    for _ in range(6):
        assert doc.undo()
    assert not doc.undo() and not doc.dirty
    np.testing.assert_array_equal(doc.angles, before)
    assert doc.targets == [] and {bone: plain(doc.keys(bone)) for bone in (3, "spine")} == keys_before
    assert [limit.tolist() for limit in doc.limits("spine")] == limits_before
    assert doc.redo()
    np.testing.assert_array_equal(doc.limits("spine")[0], [-10, -30, -10])


def test_a_bad_edit_raises_kinema_error_and_changes_nothing():
    doc = kinema.Document.new(FIGURE)
    with pytest.raises(kinema.Error) as caught:
        doc.insert_key(3, 99.0)  # past the clip's end
    assert caught.value.file == "edit" and caught.value.place
    with pytest.raises(kinema.Error):
        doc.set_limits(3, [10, 0, 0], [-10, 0, 0])
    with pytest.raises(kinema.Error):
        doc.remove_target(0)
    with pytest.raises(ValueError, match="no bone"):
        doc.set_angles("Tail", [0, 0, 0])
    assert not doc.dirty and not doc.undo()


def test_clips_are_added_chosen_renamed_and_deleted():
    doc = kinema.Document.new(FIGURE)
    first = doc.clips[0]
    doc.add_clip("wave", 2.5)
    assert doc.clips == [first, "wave"] and doc.current_clip == 1 and doc.clip_length == 2.5
    doc.clip_length = 3.0
    doc.rename_clip("wave", "hello")
    doc.current_clip = first
    assert doc.current_clip == 0
    doc.delete_clip("hello")
    assert doc.clips == [first]
    with pytest.raises(kinema.Error):
        doc.delete_clip(0)  # a document keeps one clip


def test_saved_and_reopened_the_document_poses_the_same_and_the_cli_agrees(tmp_path):
    doc = kinema.Document.new(FIGURE)
    doc.add_clip("wave", 1.0)
    doc.insert_key(5, 0.0, angles=[0, 40, 0])
    doc.insert_key(5, 1.0, angles=[0, -40, 0])
    path = str(tmp_path / "wave.kinema")
    doc.save(path)
    assert doc.path == path and not doc.dirty
    again = kinema.Document.open(path)
    assert again.keys(5) and [t for t, _ in again.keys(5)] == [0.0, 1.0]
    out = tmp_path / "pose.obj"
    run_cli("pose", path, "--time", "0.5", "--out", out)
    np.testing.assert_array_equal(again.rig().pose(time=0.5), read_obj(out))
    np.testing.assert_array_equal(kinema.load(path).pose(time=0.5), read_obj(out))


def test_export_writes_gltf_that_reimports_with_the_documents_motion(tmp_path):
    doc = kinema.Document.new(BLOB)
    bone = doc.bone_names[-1]
    doc.insert_key(bone, 0.0, angles=[0, 30, 0])
    out = str(tmp_path / "blob.glb")
    left_out = doc.export(out)
    assert left_out == []
    exported = kinema.load(out)
    assert exported.format == "gltf" and len(exported.vertices) == len(doc.rig().vertices)
    np.testing.assert_allclose(exported.pose(time=0.0), doc.rig().pose(time=0.0, clip=0), atol=1e-6)
    with pytest.raises(ValueError, match="no file yet"):
        kinema.Document.new(FIGURE).save()


def test_export_compresses_with_meshopt_losslessly(tmp_path):
    doc = kinema.Document.new(BLOB)
    plain, packed = str(tmp_path / "plain.glb"), str(tmp_path / "packed.glb")
    doc.export(plain)
    doc.export(packed, compress="meshopt")
    assert b"EXT_meshopt_compression" in open(packed, "rb").read()
    np.testing.assert_array_equal(kinema.load(packed).pose(time=0.5), kinema.load(plain).pose(time=0.5))
    with pytest.raises(ValueError, match="compress must be None or"):
        doc.export(packed, compress="draco")


def test_morph_weights_and_keys_are_edited_by_name_and_pose_the_mesh(tmp_path):
    doc = kinema.Document.new(BLOB)
    mesh = doc.rig().morph_targets[0]["mesh"]
    target = doc.rig().morph_targets[0]["targets"][1]
    rest = doc.rig().pose(time=0.0, clip=0)
    doc.set_morph_weight(mesh, target, 0.8)
    assert doc.morph_weights[0][1] == 0.8
    doc.insert_morph_key(mesh, 1, 0.25, 0.5)
    assert doc.morph_keys(0, target) == [(0.25, 0.5)]
    path = str(tmp_path / "blob.kinema")
    doc.save(path)
    out = tmp_path / "pose.obj"
    run_cli("pose", path, "--time", "0.25", "--out", out)
    posed = kinema.load(path).pose(time=0.25)
    np.testing.assert_array_equal(posed, read_obj(out))
    assert not np.array_equal(posed, rest), "the keyed weight must move the mesh"
    doc.delete_morph_key(mesh, target, 0.25)
    assert doc.morph_keys(mesh, target) == []
    with pytest.raises(ValueError, match="no morph target named \"frown\""):
        doc.set_morph_weight(mesh, "frown", 1.0)
    with pytest.raises(kinema.Error):
        doc.set_morph_weight(0, 0, float("nan"))


def test_a_paint_stroke_raises_a_bones_weight_under_the_brush_saves_and_undoes_exactly(tmp_path):
    doc = kinema.Document.new(FIGURE)
    rig = kinema.load(FIGURE)
    rest = rig.pose(angles=np.zeros((len(doc.bone_names), 3)))
    spine = doc.bone_names.index("spine")
    centre = rest[0]
    radius = 0.1
    distance = np.linalg.norm(rest - centre, axis=1)
    near = [j for j in range(len(rest)) if distance[j] < 0.999 * radius]  # pose() is float: a margin
    far = [j for j in range(len(rest)) if distance[j] > 1.001 * radius]
    assert len(near) > 1 and far
    before = [doc.weights(j) for j in range(len(rest))]
    doc.paint("spine", [centre], radius, strength=1.0, falloff="constant")
    after = [doc.weights(j) for j in range(len(rest))]
    for j in near:
        assert dict(after[j]).get(spine, 0.0) == pytest.approx(1.0, abs=1e-6)
    assert all(after[j] == before[j] for j in far)
    assert all(sum(w for _, w in row) == pytest.approx(1.0, abs=1e-6) for row in after)
    path = tmp_path / "painted.kinema"
    doc.save(path)
    reopened = kinema.Document.open(str(path))
    assert [reopened.weights(j) for j in range(len(rest))] == after
    assert doc.undo()
    assert [doc.weights(j) for j in range(len(rest))] == before
    with pytest.raises(kinema.Error, match="the brush radius must be finite and above 0"):
        doc.paint("spine", [centre], 0.0)


def test_retarget_adds_a_keyed_clip_with_root_motion_that_undo_takes_back(tmp_path):
    # A two-joint BVH with the CMU/Mixamo names Hips and Spine drives the figure's pelvis and spine.
    bvh = tmp_path / "sway.bvh"
    frames = [[0.1 * k, 90.0, 0.0, 5.0 * k, 0.0, 0.0, 0.0, 3.0 * k, 0.0] for k in range(4)]
    bvh.write_text(
        "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 90 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "  JOINT Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "    End Site\n    {\n      OFFSET 0 30 0\n    }\n  }\n}\n"
        f"MOTION\nFrames: {len(frames)}\nFrame Time: 0.0333333\n"
        + "".join(" ".join(str(v) for v in f) + "\n" for f in frames))
    doc = kinema.Document.new(FIGURE)
    clips = doc.clips
    name = doc.retarget(str(bvh), map={"spine": "Spine", "neck": None})
    assert doc.clips == clips + [name]
    assert doc.clips[doc.current_clip] == name
    offsets = doc.translation_keys("pelvis")
    at_frame = {round(t / 0.0333333): offset for t, offset in offsets if abs(t / 0.0333333 - round(t / 0.0333333)) < 1e-4}
    assert sorted(at_frame) == [0, 1, 2, 3]
    # No leg on the source: the root moves as far as the source's, 0.1 along x a frame (Assimp reads floats).
    assert abs((at_frame[3][0] - at_frame[0][0]) - 0.3) < 1e-6
    assert [t for t, _ in doc.keys("spine")] == [t for t, _ in offsets]
    assert doc.keys("neck") == []
    with pytest.raises(ValueError, match="Chest"):
        doc.retarget(str(bvh), map={"spine": "Chest"})
    assert doc.undo()
    assert doc.clips == clips


def test_skeleton_edits_add_symmetrise_reparent_and_save_and_undo_takes_them_back(tmp_path):
    doc = kinema.Document.new(FIGURE)
    hand = doc.bone("hand_l")
    assert hand["parent"] == doc.bone_names.index("forearm_l")
    tip = hand["tip"]
    finger = doc.add_bone("hand_l", tip, tip + [0.06, 0.0, 0.0], name="finger_l")
    assert doc.bone_names[finger] == "finger_l" and doc.bone("finger_l")["parent"] == doc.bone_names.index("hand_l")
    doc.set_angles("finger_l", [0.0, 20.0, 0.0])  # an added bone is posed by name like the rig's
    doc.symmetrise(["finger_l"])
    mirrored = doc.bone("finger_r")
    assert mirrored["parent"] == doc.bone_names.index("hand_r")
    np.testing.assert_allclose(mirrored["joint"], tip * [-1.0, 1.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(mirrored["tip"], (tip + [0.06, 0.0, 0.0]) * [-1.0, 1.0, 1.0], atol=1e-15)
    assert abs(np.linalg.det(mirrored["frame"]) - 1.0) < 1e-12
    doc.reparent_bone("finger_r", "head")
    assert doc.bone("finger_r")["parent"] == doc.bone_names.index("head")
    np.testing.assert_array_equal(doc.bone("finger_r")["joint"], mirrored["joint"])  # it stays where it is
    with pytest.raises(kinema.Error, match="its own ancestor"):
        doc.reparent_bone("spine", "finger_r")
    doc.move_tip("finger_l", tip + [0.0, 0.08, 0.0])
    np.testing.assert_allclose(doc.bone("finger_l")["tip"], tip + [0.0, 0.08, 0.0], atol=1e-15)

    path = tmp_path / "rigged.kinema"
    doc.save(str(path))
    back = kinema.Document.open(str(path))
    assert back.bone_names == doc.bone_names
    for bone in ("finger_l", "finger_r", "hand_r"):
        assert back.bone(bone)["parent"] == doc.bone(bone)["parent"]
        np.testing.assert_array_equal(back.bone(bone)["frame"], doc.bone(bone)["frame"])

    # A rig bone goes too: its child and its weights go to its parent.
    doc.delete_bone("hand_l")
    assert "hand_l" not in doc.bone_names
    assert doc.bone("finger_l")["parent"] == doc.bone_names.index("forearm_l")
    doc.delete_bone("finger_r")
    assert "finger_r" not in doc.bone_names
    while doc.undo():
        pass
    assert doc.bone_names == kinema.Document.new(FIGURE).bone_names
