"""What the tests of `import kinema` share: where the rigs are, the command
line to compare with, and one GPU device checked for validation messages.

ctest runs each file with PYTHONPATH on the build tree's package and
KINEMA_CLI, KINEMA_SOURCE_DIR and KINEMA_SHARED_ASSETS set (tests/CMakeLists.txt).
"""
import os
import pathlib
import subprocess

import numpy as np
import pytest

import kinema

SOURCE = pathlib.Path(os.environ.get("KINEMA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SHARED = pathlib.Path(os.environ.get("KINEMA_SHARED_ASSETS", SOURCE.parent / "shared" / "assets"))
FIGURE = str(SOURCE / "assets" / "default" / "figure.json")
BLOB = str(SOURCE / "assets" / "morph" / "blob.gltf")


def shared_asset(relative):
    """A third-party rig from ../shared/assets: missing fails under CI=true and skips elsewhere."""
    path = SHARED / relative
    if not path.exists():
        if os.environ.get("CI") == "true":
            pytest.fail(f"missing third-party test asset {path}")
        pytest.skip(f"third-party test asset {path} is missing (../shared/assets)")
    return str(path)


def cli():
    path = os.environ.get("KINEMA_CLI")
    if not path:
        pytest.fail("KINEMA_CLI is not set: run these tests through ctest")
    return path


def run_cli(*args):
    """Runs `kinema ARGS`, failing the test with its stderr when it fails."""
    done = subprocess.run([cli(), *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, f"kinema {' '.join(map(str, args))}: {done.stderr}"
    return done.stdout


def read_obj(path):
    """The vertices of an OBJ that `kinema pose` wrote, as float64 (17 digits round-trip exactly)."""
    rows = [line.split()[1:4] for line in open(path) if line.startswith("v ")]
    return np.array(rows, dtype=np.float64)


def model_size(rig):
    """The rest mesh's bounding-box diagonal: tolerances are relative to it."""
    return float(np.linalg.norm(rig.vertices.max(axis=0) - rig.vertices.min(axis=0)))


@pytest.fixture(scope="session")
def gpu():
    """One device for the whole run; no validation message may come from it."""
    device = kinema.Gpu.default()
    yield device
    assert device.validation_messages == 0, "the Vulkan validation layer reported problems (see stderr)"
