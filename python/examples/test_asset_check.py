"""An asset check, the kind pipelines run in CI: every rig in a folder is
loaded, each clip posed at 20 times on the CPU and on the GPU, and the two
must agree and stay finite.

    KINEMA_ASSET_FOLDER=path/to/rigs python3 -m pytest python/examples/test_asset_check.py

Without KINEMA_ASSET_FOLDER it checks the repository's own assets/. ctest
runs it on those and on the third-party rigs of ../shared/assets, which must
be there under CI=true (elsewhere a missing folder skips the check).
"""
import os
import pathlib

import numpy as np
import pytest

import kinema

FOLDER = pathlib.Path(os.environ.get("KINEMA_ASSET_FOLDER", pathlib.Path(__file__).resolve().parents[2] / "assets"))
RIGS = sorted(str(p) for p in FOLDER.rglob("*") if p.suffix.lower() in (".json", ".gltf", ".glb", ".kinema")
              and "fuzz" not in p.parts)


@pytest.fixture(scope="module")
def gpu():
    device = kinema.Gpu()
    yield device
    assert device.validation_messages == 0


def test_the_folder_has_rigs():
    if not FOLDER.is_dir() and os.environ.get("CI") != "true":
        pytest.skip(f"no folder {FOLDER}")
    assert RIGS, f"no rig in {FOLDER}"


@pytest.mark.parametrize("path", RIGS, ids=lambda p: os.path.relpath(p, FOLDER))
def test_every_clip_poses_alike_on_cpu_and_gpu(path, gpu):
    rig = kinema.load(path)
    size = np.linalg.norm(np.ptp(rig.vertices, axis=0))
    for index, clip in enumerate(rig.clips or [None]):
        for time in np.linspace(clip.start, clip.end, 20) if clip else [0.0]:
            chosen = dict(time=time, clip=index) if clip else dict(angles=rig.angles)
            cpu = rig.pose(**chosen)
            on_gpu = rig.pose(**chosen, device="gpu", gpu=gpu)
            where = f"{clip.name if clip else 'rest pose'} at {time}"
            assert np.isfinite(cpu).all() and np.isfinite(on_gpu).all(), where
            gap = np.abs(cpu - on_gpu).max()
            assert gap <= 1e-5 * size, f"{where}: GPU off the CPU by {gap / size:.2e} of the size"
