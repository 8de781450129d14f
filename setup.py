"""pip install --no-build-isolation . : the rangebrep Python module, built
by CMake (python/CMakeLists.txt) for the interpreter pip runs under.

RANGEBREP_BUILD_DIR names a CMake build folder to build it in (one already
configured is reused, as the tests do); by default build-python/cmake.
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = Path(__file__).resolve().parent


def version():
    text = (SOURCE / "CMakeLists.txt").read_text()
    return re.search(r"project\(rangebrep VERSION ([0-9.]+)", text).group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = Path(os.environ.get("RANGEBREP_BUILD_DIR",
                                    SOURCE / "build-python" / "cmake"))
        if not (build / "CMakeCache.txt").exists():
            subprocess.run(
                ["cmake", "-S", str(SOURCE), "-B", str(build),
                 "-DCMAKE_BUILD_TYPE=Release",
                 "-DRANGEBREP_PYTHON_EXECUTABLE=" + sys.executable,
                 "-DRANGEBREP_BUILD_TESTS=OFF",
                 "-DRANGEBREP_BUILD_BENCHMARKS=OFF"], check=True)
        subprocess.run(["cmake", "--build", str(build), "--target",
                        "rangebrep_python", "-j", str(os.cpu_count() or 1)],
                       check=True)
        suffix = Path(self.get_ext_filename(ext.name)).name
        built = build / "python" / suffix
        if not built.exists():
            sys.exit(f"setup.py: CMake built no {built} (is pybind11-dev "
                     "installed, and python3-dev for this interpreter?)")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)


setup(
    name="rangebrep",
    version=version(),
    description="Exact boundary representations of polyhedral objects "
                "from range images",
    long_description=(SOURCE / "README.md").read_text(),
    long_description_content_type="text/markdown",
    license="see the repository",
    python_requires=">=3.9",
    install_requires=["numpy"],
    ext_modules=[CMakeExtension("rangebrep")],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build-python"}},
    zip_safe=False,
)
