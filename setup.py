"""pip install --no-build-isolation .  — builds the Python package `resotherm`
with CMake (the C++ library and the pybind11 module _resotherm) and installs
it with the pure-Python files of python/resotherm/. Offline: it needs only
Debian's setuptools, cmake, a C++20 compiler and the -dev packages of
`make deps` plus pybind11-dev and python3-dev. Extra CMake options:
CMAKE_ARGS="-D..." in the environment. See README.md (Python)."""
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent
VERSION = re.search(r"project\(resotherm VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text()).group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve()
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        build.mkdir(parents=True, exist_ok=True)
        configure = ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                     f"-DPython3_EXECUTABLE={sys.executable}", "-DRESOTHERM_BUILD_PYTHON=ON",
                     "-DRESOTHERM_BUILD_TESTS=OFF", "-DRESOTHERM_BUILD_BENCH=OFF", "-DRESOTHERM_BUILD_APP=OFF",
                     "-DRESOTHERM_INSTALL=OFF"]
        if shutil.which("ccache"):
            configure += ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
        configure += shlex.split(os.environ.get("CMAKE_ARGS", ""))
        subprocess.check_call(configure)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 2))
        subprocess.check_call(["cmake", "--build", str(build), "--target", "_resotherm", "-j", jobs])
        built = next((build / "python" / "resotherm").glob("_resotherm*.so"))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(
    name="resotherm",
    version=VERSION,
    description="Temperature compensation of vibratory gyroscopes without a temperature sensor; "
                "the Allan family on numpy arrays (a drop-in for allantools)",
    license="MIT",
    packages=["resotherm"],
    package_dir={"": "python"},
    package_data={"resotherm": ["*.pyi", "py.typed"]},
    ext_modules=[CMakeExtension("resotherm._resotherm")],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    options={"build": {"build_base": "build/setuptools"}, "egg_info": {"egg_base": "build"}},
    zip_safe=False,
)
