"""pip's entry to the Python module: builds the CMake target _brvean and
packages it with python/brvean (see pyproject.toml). The version is the
CMake project's."""
import glob
import os
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(SOURCE, "CMakeLists.txt")) as f:
        match = re.search(r"project\(brvean VERSION ([0-9.]+)", f.read())
    if not match:
        sys.exit("setup.py: no 'project(brvean VERSION ...)' in CMakeLists.txt")
    return match.group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("BRVEAN_BUILD_DIR")
        if build:
            build = os.path.abspath(build)
            if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
                sys.exit("setup.py: BRVEAN_BUILD_DIR=%s is not a configured build tree" % build)
        else:
            build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
            subprocess.run(["cmake", "-S", SOURCE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                            "-DBRVEAN_MPI=OFF", "-DPython3_EXECUTABLE=" + sys.executable], check=True)
        jobs = str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", build, "--target", "_brvean", "-j", jobs], check=True)
        built = glob.glob(os.path.join(build, "python", "brvean", "_brvean*.so"))
        if len(built) != 1:
            sys.exit("setup.py: expected one _brvean module in %s/python/brvean, found %d" % (build, len(built)))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(built[0], target)


# setuptools' own files (its build tree, the egg-info) under build/pip, out
# of the checkout's tracked tree and apart from a CMake build in build/.
PIP_BUILD = os.path.join("build", "pip")
os.makedirs(os.path.join(SOURCE, PIP_BUILD), exist_ok=True)

setup(
    version=project_version(),
    options={"build": {"build_base": PIP_BUILD}, "egg_info": {"egg_base": PIP_BUILD}},
    packages=["brvean"],
    package_dir={"brvean": "python/brvean"},
    package_data={"brvean": ["__init__.pyi", "py.typed"]},
    ext_modules=[CMakeExtension("brvean._brvean")],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
