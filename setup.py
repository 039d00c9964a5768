"""The parts of the build pyproject.toml cannot declare: the compiled module flapsym._native (cffi, from
generated/c and generated/python) and the copy of generated/python/*.json and generated/casadi/*.casadi the Python
API and the simulator read when flapsym is installed rather than run from a checkout."""
import shutil
from pathlib import Path

from setuptools import setup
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


setup(cffi_modules=["build_native.py:ffibuilder"], cmdclass={"build_py": BuildWithDeclarations})
