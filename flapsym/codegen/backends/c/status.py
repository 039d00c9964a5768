"""The status codes every generated function returns (include/flapsym/status.h is rendered from these)."""
from __future__ import annotations

# (name, value, meaning); 0 is success, errors are negative
CODES = (
    ("FLAPSYM_OK", 0, "success: every output was written"),
    ("FLAPSYM_ERR_NULL", -1, "a pointer argument is NULL"),
    ("FLAPSYM_ERR_NONFINITE", -2, "an input is NaN or infinite"),
    ("FLAPSYM_ERR_DOMAIN", -3, "an input is outside its documented domain (e.g. omega <= 0, |delta| >= omega/2)"),
    ("FLAPSYM_ERR_SINGULAR", -4, "the requested matrix is singular at this point"),
    ("FLAPSYM_ERR_RANGE", -5, "a result is not finite (overflow)"),
)
VALUE = {name: value for name, value, _ in CODES}
