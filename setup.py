"""The parts of the build pyproject.toml cannot declare: the compiled module flapsym._native (cffi, from
generated/c and generated/python) and the copy of generated/python/*.json and generated/casadi/*.casadi the Python
API and the simulator read when flapsym is installed rather than run from a checkout."""
import shutil
import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent


class BuildWithDeclarations(build_py):
    """build_py, and generated/python/*.json and generated/casadi/*.casadi as flapsym/_generated/."""

    def run(self):
        super().run()
        for subdir, pattern in (("python", "*.json"), ("casadi", "*.casadi")):
            target = Path(self.build_lib) / "flapsym" / "_generated" / subdir
            target.mkdir(parents=True, exist_ok=True)
            for path in sorted((ROOT / "generated" / subdir).glob(pattern)):
                shutil.copyfile(path, target / path.name)


class BuildKernelsFirst(build_ext):
    """build_ext, after compiling the object of generated/python/kernels.c that flapsym._native links
    (with its own flags; build_native.py), only when the extension is built."""

    def run(self):
        sys.path.insert(0, str(ROOT))
        import build_native

        build_native.compile_kernels()
        super().run()


setup(cffi_modules=["build_native.py:ffibuilder"],
      cmdclass={"build_py": BuildWithDeclarations, "build_ext": BuildKernelsFirst})
