"""Catalogue text (titles, notes, conventions, check names, ids) made safe for LaTeX.

The report is set in Computer Modern with the OT1 encoding (the Type 1 fonts that texlive-latex-base
ships; T1 would need cm-super), where <, >, | and the ASCII accents are not text glyphs: each special
character is replaced by a command that sets it from OT1, OMS or math fonts, never from TS1 (textcomp),
whose Computer Modern glyphs exist only as bitmaps. Ids go in typewriter type, whose OT1 font has every
ASCII glyph, so they are set character for character and `pdftotext` gives them back unchanged.
"""
from __future__ import annotations

import math
import re

# Roman text: the ten TeX specials, and the ASCII characters OT1 roman sets as something else.
_ROMAN = {
    "\\": r"\textbackslash{}",
    "{": r"\{",
    "}": r"\}",
    "%": r"\%",
    "#": r"\#",
    "&": r"\&",
    "$": r"\ensuremath{\$}",  # \textdollar, like \textasciicircum, would load a TS1 (bitmap) font
    "_": r"\_\allowbreak{}",
    "^": r"\^{}",  # accents on nothing
    "~": r"\~{}",
    "<": r"\ensuremath{<}",
    ">": r"\ensuremath{>}",
    "|": r"\ensuremath{|}",
    "*": r"*\allowbreak{}",  # SymPy text of long products in notes: allow breaks where spaces are none
    "/": r"/\allowbreak{}",
}
_ROMAN_RE = re.compile("|".join(re.escape(k) for k in _ROMAN))

# Typewriter: characters TeX would interpret, set by their slot in the (ASCII-ordered) OT1 cmtt font.
_TYPEWRITER_SPECIALS = set("\\{}%#&$_^~")


def escape(text: str) -> str:
    """Catalogue prose for LaTeX roman text; also keeps '--' and '``' from becoming ligatures."""
    out = _ROMAN_RE.sub(lambda m: _ROMAN[m.group(0)], str(text))
    out = out.replace("--", "-{}-").replace("``", "`{}`")
    return out.replace("\n", " ")


def typewriter(text: str) -> str:
    """An id for \\texttt: each TeX special character as \\char<slot>, so it is a glyph, not a command."""
    out = []
    for ch in str(text):
        if ch in _TYPEWRITER_SPECIALS:
            out.append(r"{\char%d}" % ord(ch))
        elif ch == " ":
            out.append(r"\ ")
        else:
            out.append(ch)
    return "".join(out)


def label(*parts: object) -> str:
    """A cross-reference key: only letters and digits survive, so callers include an index to keep
    keys of similar ids distinct."""
    return ":".join(re.sub(r"[^A-Za-z0-9]+", "-", str(p)) for p in parts)


def number(value: float, digits: int = 4) -> str:
    """A float for math mode: 1.5e-16 as 1.5 \\times 10^{-16}; plain below 1e4 and above 1e-3."""
    v = float(value)
    if math.isnan(v):
        return r"\mathrm{NaN}"
    if math.isinf(v):
        return r"\infty" if v > 0 else r"-\infty"
    if v == 0:
        return "0"
    if 1e-3 <= abs(v) < 1e4:
        return f"{v:.{digits}g}"
    mantissa, exponent = f"{v:.{digits - 1}e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    exp = int(exponent)
    if mantissa in ("1", "-1"):
        return ("-" if mantissa == "-1" else "") + r"10^{%d}" % exp
    return r"%s \times 10^{%d}" % (mantissa, exp)
