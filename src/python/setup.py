"""Builds the extension sotbench._sotbench with the project's CMake build and puts it, with the
learned trackers' module when the build has libtorch, into the package (src/python/README.md).

SOTBENCH_BUILD_DIR=DIR uses an already configured build folder (only `cmake --build DIR --target
_sotbench`); without it the build goes to <repository>/build/pip, configured for this interpreter.
"""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("SOTBENCH_BUILD_DIR", "")
        if not build:
            build = os.path.join(ROOT, "build", "pip")
            subprocess.check_call(["cmake", "-S", ROOT, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                                   "-DSOTBENCH_BENCHMARKS=OFF", "-DPython3_EXECUTABLE=" + sys.executable])
        subprocess.check_call(["cmake", "--build", build, "--target", "_sotbench"])
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        built = os.path.join(build, "python", "sotbench")
        names = [n for n in os.listdir(built) if n.startswith("_sotbench.") and n.endswith(".so")]
        if len(names) != 1:
            raise RuntimeError("expected one _sotbench*.so in %s, found %s" % (built, names))
        shutil.copy2(os.path.join(built, names[0]), target)
        learned = os.path.join(build, "src", "cli", "libsotbench_learned.so")
        if os.path.exists(learned):  # found beside the extension (src/core/modules.hpp)
            shutil.copy2(learned, os.path.dirname(target))


setup(ext_modules=[Extension("sotbench._sotbench", sources=[])], cmdclass={"build_ext": CMakeBuild})
