"""pip install . : the Python module (import kinema), built by this CMake project.

Works offline with Debian 12's setuptools (scikit-build is not packaged): in a
virtual environment that sees Debian's numpy,

    python3 -m venv --system-site-packages venv && venv/bin/pip install .

The extension is CMake's kinema_python target, configured without the editor,
tests and benchmarks; docs/python.md has the rest.
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent
VERSION = re.search(r"project\(Kinema[^)]*VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text()).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                               "-DBUILD_TESTING=OFF", "-DKINEMA_BUILD_EDITOR=OFF", "-DKINEMA_BUILD_BENCH=OFF",
                               f"-DPython_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "kinema_python",
                               "-j", str(os.cpu_count() or 1)])
        built = next((build / "python" / "kinema").glob("_kinema*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)
        # The modules it loads on first use (Assimp's importer, the FFmpeg video encoder), beside it.
        for module in (build / "lib" / "kinema").glob("libkinema_*.so"):
            shutil.copyfile(module, target.parent / module.name)


(ROOT / "build" / "pip").mkdir(parents=True, exist_ok=True)
setup(
    name="kinema",
    version=VERSION,
    description="Rig posing and animation with GPU skinning on Vulkan: the engine from Python",
    packages=["kinema"],
    package_dir={"kinema": "python/kinema"},
    package_data={"kinema": ["__init__.pyi", "py.typed"]},
    ext_modules=[Extension("kinema._kinema", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.8",
    install_requires=["numpy"],
    zip_safe=False,
    # Beside CMake's own build folders, not in the source tree.
    options={"build": {"build_base": "build/pip"}, "egg_info": {"egg_base": "build/pip"}},
)
