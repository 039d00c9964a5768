"""Sphinx configuration of flapsym's reference (built with warnings as errors: `make docs`)."""
import flapsym

project = "flapsym"
release = version = flapsym.__version__
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinx.ext.doctest", "sphinxarg.ext"]
napoleon_numpy_docstring = True
napoleon_google_docstring = False
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False}
html_theme = "alabaster"
exclude_patterns = ["_build"]
nitpicky = False
smartquotes_action = "qe"  # quotes and ellipses only: "--check" stays two hyphens, as typed
