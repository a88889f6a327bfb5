"""pip install . : the Python module findpath, built by CMake from this tree (no download).

With Debian's setuptools, pybind11 and NumPy (python3-setuptools pybind11-dev python3-numpy):

    python3 -m venv --system-site-packages venv
    venv/bin/pip install --no-build-isolation .

The module is the one `cmake --build` makes (target findpath_python) over the same pipeline as
the findpath executable. FINDPATH_BUILD_DIR=DIR reuses a configured build tree instead of a
fresh one (a fresh one builds findpath's libraries first: minutes).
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
VERSION = re.search(r"project\(findpath VERSION ([0-9.]+)",
                    (ROOT / "CMakeLists.txt").read_text()).group(1)


class CMakeBuild(build_ext):
    """Configures (once) and builds the module with CMake, then copies it into the package."""

    def build_extension(self, ext):
        build = os.environ.get("FINDPATH_BUILD_DIR")
        build = pathlib.Path(build).resolve() if build else pathlib.Path(self.build_temp).resolve() / "cmake"
        if not (build / "CMakeCache.txt").exists():
            subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build),
                            "-DCMAKE_BUILD_TYPE=Release", f"-DPython3_EXECUTABLE={sys.executable}",
                            "-DFINDPATH_PYTHON=ON", "-DFINDPATH_BUILD_TESTS=OFF",
                            "-DFINDPATH_BUILD_BENCH=OFF", "-DFINDPATH_WITH_VIEWER=OFF"],
                           check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", str(build), "--target", "findpath_python", "-j", jobs],
                       check=True)
        built = sorted((build / "python" / "findpath").glob("_findpath*.so"))
        if not built:
            raise RuntimeError(f"{build}: CMake built no findpath/_findpath*.so")
        dest = pathlib.Path(self.get_ext_fullpath(ext.name))
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], dest)


setup(
    name="findpath",
    version=VERSION,
    description="n objects steered to their targets in 3-D by Liapunov feedback controllers",
    packages=["findpath"],
    package_dir={"findpath": "app/python/findpath"},
    package_data={"findpath": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("findpath._findpath", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
