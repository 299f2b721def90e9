"""pip's build of idmpc (pyproject.toml): CMake builds the C++ libraries and the module
_idmpc; setup.py installs them into a staging prefix and assembles the package directory from
it: the module and __init__.py at its root, the C++ install tree (lib/, include/, share/ with
the models, lib/cmake/idmpc) inside it, where the module finds the libraries by its RPATH
($ORIGIN/lib) and the libraries find the models beside them (docs/python.md, "Packaging").

Environment:
  IDMPC_CMAKE_ARGS      more arguments for CMake's configure step
  IDMPC_BUILD_JOBS      the build's parallelism (default: the number of CPUs)
  IDMPC_PIP_BUILD_DIR   an existing, built CMake tree of this source to package instead of
                        building one (the test suite's pip test uses its own build tree)
"""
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


def version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(idmpc VERSION ([0-9.]+)", text).group(1)


def run(argv):
    print("idmpc setup.py:", " ".join(argv), flush=True)
    subprocess.run(argv, check=True)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        package = pathlib.Path(self.get_ext_fullpath(ext.name)).parent.resolve()
        temp = pathlib.Path(self.build_temp).resolve()
        given = os.environ.get("IDMPC_PIP_BUILD_DIR")
        if given:
            build = pathlib.Path(given).resolve()
            if not (build / "CMakeCache.txt").exists():
                raise RuntimeError(f"IDMPC_PIP_BUILD_DIR={given} is not a CMake build tree")
        else:
            build = temp / "cmake"
            run(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                 f"-DPython_EXECUTABLE={sys.executable}", "-DCMAKE_INSTALL_LIBDIR=lib",
                 "-DIDMPC_BUILD_TESTS=OFF", "-DIDMPC_BUILD_BENCHMARKS=OFF", "-DIDMPC_BUILD_APPS=OFF",
                 "-DIDMPC_BUILD_EXAMPLES=OFF", "-DIDMPC_BUILD_PYTHON=ON"]
                + shlex.split(os.environ.get("IDMPC_CMAKE_ARGS", "")))
            run(["cmake", "--build", str(build), "-j", os.environ.get("IDMPC_BUILD_JOBS", str(os.cpu_count() or 1))])
        staging = temp / "staging"
        shutil.rmtree(staging, ignore_errors=True)
        run(["cmake", "--install", str(build), "--prefix", str(staging)])
        self.assemble(staging, package)

    @staticmethod
    def assemble(staging, package):
        modules = list(staging.rglob("_idmpc*.so"))
        if len(modules) != 1:
            raise RuntimeError("idmpc: the CMake build gave no Python module (is pybind11-dev installed?)")
        python_dir = modules[0].parent
        libdir = next(staging.rglob("libidmpc_rbd.so*")).parent
        package.mkdir(parents=True, exist_ok=True)
        for f in python_dir.iterdir():
            shutil.copy2(f, package / f.name)
        shutil.rmtree(package / "lib", ignore_errors=True)
        shutil.copytree(libdir, package / "lib", symlinks=True, ignore=lambda d, names: [n for n in names if n.startswith("python")])
        for name in ("include", "share", "bin"):
            if (staging / name).is_dir():
                shutil.rmtree(package / name, ignore_errors=True)
                shutil.copytree(staging / name, package / name, symlinks=True)


setup(
    version=version(),
    packages=["idmpc"],
    package_dir={"idmpc": "python/idmpc"},
    ext_modules=[Extension("idmpc._idmpc", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build-pip"}},
    zip_safe=False,
)
