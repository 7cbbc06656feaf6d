"""Rig.pose and Rig.tips: the same numbers as the command line, CPU and GPU
agreeing, morph weights, a document's saved pose, and clear errors."""
import json

import numpy as np
import pytest

import kinema
from conftest import BLOB, FIGURE, model_size, read_obj, run_cli, shared_asset


@pytest.mark.parametrize("skinning", ["lbs", "dqs"])
def test_pose_is_kinema_pose_to_the_last_digit(tmp_path, skinning):
    fox = shared_asset("gltf/Fox/Fox.glb")
    for path, clip, time in [(FIGURE, "0", 1.3), (fox, "Run", 0.41), (fox, "1", 2.0)]:
        out = tmp_path / "pose.obj"
        run_cli("pose", path, "--clip", clip, "--time", time, "--skinning", skinning, "--out", out)
        rig = kinema.load(path)
        chosen = int(clip) if clip.isdigit() else clip
        U = rig.pose(time=time, clip=chosen, skinning=skinning)
        assert U.dtype == np.float64 and U.shape == rig.vertices.shape
        np.testing.assert_array_equal(U, read_obj(out))


def test_angles_and_morphs_pose_as_the_command_line_does(tmp_path):
    rig = kinema.load(BLOB)
    angles = np.zeros((len(rig.bone_names), 3))
    angles[:, 1] = 20.0
    (tmp_path / "A.json").write_text(json.dumps({"angles": angles.tolist()}))
    mesh = rig.morph_targets[0]["mesh"]
    target = rig.morph_targets[0]["targets"][0]
    out = tmp_path / "pose.obj"
    run_cli("pose", BLOB, "--angles", tmp_path / "A.json", "--morph", f"{mesh}:{target}=0.75", "--out", out)
    np.testing.assert_array_equal(rig.pose(angles=angles, morphs={mesh: {target: 0.75}}), read_obj(out))
    np.testing.assert_array_equal(rig.pose(angles=angles, morphs={0: {0: 0.75}}), read_obj(out))
    assert not np.array_equal(rig.pose(angles=angles), read_obj(out)), "the morph weight must move the mesh"


def test_tips_are_kinema_tips():
    fox = shared_asset("gltf/Fox/Fox.glb")
    rig = kinema.load(fox)
    expected = json.loads(run_cli("tips", fox, "--clip", "Walk", "--time", "0.5"))
    np.testing.assert_array_equal(rig.tips(clip="Walk", time=0.5), np.array(expected))


@pytest.mark.parametrize("skinning", ["lbs", "dqs"])
def test_gpu_and_cpu_agree_within_float_precision_of_the_size(gpu, skinning):
    for path in [FIGURE, BLOB, shared_asset("gltf/Fox/Fox.glb"), shared_asset("course/robot-arm.json")]:
        rig = kinema.load(path)
        size = model_size(rig)
        clip = 0 if rig.clips else None
        for time in np.linspace(0.0, rig.clips[0].end if rig.clips else 0.0, 5):
            cpu, cpu_normals = rig.pose(time=time, clip=clip, skinning=skinning, normals=True)
            on_gpu, gpu_normals = rig.pose(time=time, clip=clip, skinning=skinning, device="gpu", gpu=gpu, normals=True)
            assert on_gpu.dtype == np.float32 and on_gpu.shape == cpu.shape
            assert np.abs(on_gpu - cpu).max() <= 1e-5 * size, path
            np.testing.assert_allclose(np.linalg.norm(cpu_normals, axis=1), 1.0, atol=1e-9)
            np.testing.assert_allclose(np.linalg.norm(gpu_normals, axis=1), 1.0, atol=1e-5)


def test_a_gpu_device_is_reused_across_rigs_and_calls(gpu):
    figure, blob = kinema.load(FIGURE), kinema.load(BLOB)
    for time in np.linspace(0, 2, 20):
        figure.pose(time=time, device="gpu", gpu=gpu)
        blob.pose(time=time, device="gpu", gpu=gpu)
    assert kinema.Gpu.default() is gpu
    other = kinema.Gpu()  # a second device: the rig's skinner moves to it
    np.testing.assert_allclose(figure.pose(time=1.0, device="gpu", gpu=other),
                               figure.pose(time=1.0, device="gpu", gpu=gpu), atol=1e-6)
    assert other.validation_messages == 0 and other.device_name == gpu.device_name


def test_a_document_with_no_time_or_clip_poses_as_its_editor_showed_it(tmp_path):
    doc = kinema.Document.new(FIGURE)
    doc.set_angles(3, [10.0, 45.0, -5.0])
    doc.save(str(tmp_path / "posed.kinema"))
    out = tmp_path / "pose.obj"
    run_cli("pose", tmp_path / "posed.kinema", "--out", out)
    rig = kinema.load(str(tmp_path / "posed.kinema"))
    np.testing.assert_array_equal(rig.pose(), read_obj(out))
    assert not np.array_equal(rig.pose(), kinema.load(FIGURE).pose(clip=None))


def test_bad_arguments_raise_value_errors_that_say_what_is_wrong():
    rig = kinema.load(FIGURE)
    angles = np.zeros((len(rig.bone_names), 3))
    cases = [
        (dict(angles=angles, time=1.0), "cannot be combined"),
        (dict(angles=angles[:3]), "the rig has 16 bones"),
        (dict(angles=np.full_like(angles, np.nan)), "not finite"),
        (dict(clip="Moonwalk"), "no clip named \"Moonwalk\""),
        (dict(clip=5), "no clip 5"),
        (dict(skinning="quaternion"), "\"lbs\" or \"dqs\""),
        (dict(device="tpu"), "\"cpu\" or \"gpu\""),
        (dict(time=float("inf")), "finite"),
        (dict(morphs={"face": {"smile": 1.0}}), "no mesh with morph targets"),
    ]
    for arguments, message in cases:
        with pytest.raises(ValueError, match=message):
            rig.pose(**arguments)


def test_a_pose_is_the_buffer_the_engine_wrote_handed_over_without_a_copy(gpu):
    rig = kinema.load(FIGURE)
    positions, normals = rig.pose(time=1.0, normals=True)
    for result in (rig.pose(time=1.0), positions, normals, rig.pose(time=1.0, device="gpu", gpu=gpu)):
        assert not result.flags.owndata and type(result.base).__name__ == "PyCapsule"
        assert result.flags.writeable, "a pose is the caller's own array"
    assert not np.shares_memory(rig.pose(time=1.0), rig.pose(time=1.0))
