"""Installs the phong package with Debian's setuptools, offline:

    /usr/bin/python3 -m pip install --no-build-isolation --break-system-packages ./python

The extension phong._core is built by the project's CMake (the library and the module, Release, in
python/build-pip), then copied beside the package's .py files.
"""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = HERE / "build-pip"
        launcher = ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"] if shutil.which("ccache") else []
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        "-DPHONG_BUILD_PYTHON=ON", "-DPHONG_BUILD_TESTS=OFF", "-DPHONG_BUILD_VIEWER=OFF",
                        "-DPHONG_BUILD_CLI=OFF", f"-DPython_EXECUTABLE={sys.executable}", *launcher], check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "phong_python", "-j", str(os.cpu_count() or 1)],
                       check=True)
        built = next((build / "python" / "phong").glob("_core*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(
    name="phong",
    version=(ROOT / "CMakeLists.txt").read_text().split("project(phong VERSION ", 1)[1].split()[0],
    description="The Phong reflection model and Phong shading on the CPU, from Python",
    packages=["phong"],
    package_data={"phong": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("phong._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
