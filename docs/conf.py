"""Sphinx configuration of flapsym's reference (built with warnings as errors: `make docs`)."""
import sys
from pathlib import Path

import flapsym

sys.path.insert(0, str(Path(__file__).parent))  # c_headers.py, the C library page's directive

project = "flapsym"
release = version = flapsym.__version__
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinx.ext.doctest", "sphinxarg.ext", "c_headers"]
napoleon_numpy_docstring = True
napoleon_google_docstring = False
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False}
html_theme = "alabaster"
exclude_patterns = ["_build"]
nitpicky = False
smartquotes_action = "qe"  # quotes and ellipses only: "--check" stays two hyphens, as typed
