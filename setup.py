"""The parts of the build pyproject.toml cannot declare: the compiled module flapsym._native (cffi, from
generated/c and generated/python) and the copy of generated/python/*.json the Python API reads when
flapsym is installed rather than run from a checkout."""
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent


class BuildWithDeclarations(build_py):
    """build_py, and the declarations of generated/python/ as flapsym/_generated/python/."""

    def run(self):
        super().run()
        target = Path(self.build_lib) / "flapsym" / "_generated" / "python"
        target.mkdir(parents=True, exist_ok=True)
        for path in sorted((ROOT / "generated" / "python").glob("*.json")):
            shutil.copyfile(path, target / path.name)


setup(cffi_modules=["build_native.py:ffibuilder"], cmdclass={"build_py": BuildWithDeclarations})
