"""The status codes every generated function returns (include/flapsym/status.h is rendered from these,
and src/status.c's flapsym_status_string from their names and meanings)."""
from __future__ import annotations

# (name, value, meaning); 0 is success, errors are negative (nothing written), a positive code is a
# success with a remark (every output written)
CODES = (
    ("FLAPSYM_OK", 0, "success: every output was written"),
    ("FLAPSYM_LIMITED", 1, "a hover controller's update: the inputs were written, limited to the actuators' ranges (the integral held)"),
    ("FLAPSYM_ERR_NULL", -1, "a pointer argument is NULL"),
    ("FLAPSYM_ERR_NONFINITE", -2, "an input is NaN or infinite"),
    ("FLAPSYM_ERR_DOMAIN", -3, "an input is outside its documented domain (e.g. omega <= 0, |delta| >= omega/2)"),
    ("FLAPSYM_ERR_SINGULAR", -4, "the requested matrix is singular at this point"),
    ("FLAPSYM_ERR_RANGE", -5, "a result is not finite (overflow)"),
    ("FLAPSYM_ERR_TIME", -6, "a hover controller's time before its last sample or update"),
    ("FLAPSYM_ERR_NO_SAMPLE", -7, "a hover controller's update (or next start) before any sample"),
    ("FLAPSYM_ERR_TAG", -8, "a hover controller's memory not initialised by this vehicle's init (its tag)"),
    ("FLAPSYM_ERR_NOT_DUE", -9, "a hover controller's update when no wing's wingbeat ends"),
)
VALUE = {name: value for name, value, _ in CODES}
# what flapsym_status_string gives for a code not above: the caller still has the number to log
UNKNOWN = "unknown flapsym status"


def string(name: str) -> str:
    """flapsym_status_string's text for a code: its name (to grep the header for) and its meaning."""
    meaning = next(m for n, _, m in CODES if n == name)
    return f"{name}: {meaning}"


def c_literal(text: str) -> str:
    """A C string literal of plain ASCII text."""
    if not text.isascii() or any(ord(ch) < 32 for ch in text):
        raise ValueError(f"a status text must be printable ASCII: {text!r}")
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
