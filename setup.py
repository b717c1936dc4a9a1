"""Builds the extension module `totalsim` with the project's CMake tree (python/CMakeLists.txt).

pip calls this through pyproject.toml: `/usr/bin/python3 -m pip install --no-build-isolation .`
The tree is configured in build/pip (Release, without tests and benchmarks) with the running
interpreter, only the target totalsim_python is built, and the module is copied where setuptools
packs it. CMAKE_BUILD_PARALLEL_LEVEL sets the number of compile jobs (default 2).
TOTALSIM_CMAKE_BUILD_DIR=build/release reuses an already configured tree instead (it is not
reconfigured; only totalsim_python is brought up to date there).
"""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        given = os.environ.get("TOTALSIM_CMAKE_BUILD_DIR")
        build_dir = pathlib.Path(given).resolve() if given else ROOT / "build" / "pip"
        if not (given and (build_dir / "CMakeCache.txt").is_file()):
            subprocess.check_call([
                "cmake", "-S", str(ROOT), "-B", str(build_dir), "-G", "Ninja",
                "-DCMAKE_BUILD_TYPE=Release", "-DTOTALSIM_BUILD_TESTS=OFF",
                "-DTOTALSIM_BUILD_BENCH=OFF", f"-DPython3_EXECUTABLE={sys.executable}"])
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.check_call(["cmake", "--build", str(build_dir), "--target", "totalsim_python",
                               "-j", jobs])
        built = next((build_dir / "python").glob("totalsim*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


# setuptools' own files (egg-info, build/lib...) go under build/, which git ignores.
(ROOT / "build").mkdir(exist_ok=True)
setup(ext_modules=[Extension("totalsim", sources=[])], cmdclass={"build_ext": CMakeBuild},
      options={"egg_info": {"egg_base": "build"}})
