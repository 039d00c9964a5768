"""The estimated set width, in em, of a math-mode LaTeX string (SymPy's output), for breaking the report's displays."""
from __future__ import annotations

import re

_TOKEN = re.compile(r"\\[A-Za-z]+\*?|\\.|\s+|.", re.S)
_SIZE = (1.0, 1.0, 0.7, 0.5)  # display, text, script, scriptscript
_FUNCTIONS = {"sin", "cos", "tan", "cot", "sec", "csc", "log", "ln", "exp", "sinh", "cosh", "tanh",
              "asin", "acos", "atan", "max", "min", "det", "arg", "sign"}
_SPACES = {",": 0.17, ":": 0.22, ";": 0.28, "!": -0.17, " ": 0.33, "quad": 1.0, "qquad": 2.0}
_DELIM_SIZERS = {"left", "right", "bigl", "bigr", "Bigl", "Bigr", "biggl", "biggr", "Biggl", "Biggr",
                 "big", "Big", "bigg", "Bigg"}
_STYLED = {"operatorname", "mathrm", "text", "textrm", "mathit", "mathbf", "mathtt", "mathsf",
           "boldsymbol", "mathcal", "mathbb", "texttt"}
_ACCENTS = {"dot", "ddot", "hat", "bar", "tilde", "vec", "overline", "widehat", "widetilde"}
_LARGE_OPS = {"int": 0.9, "sum": 1.45, "prod": 1.3, "oint": 0.9}


class _Measure:
    """Estimate the set width of a math-mode LaTeX string, in em at display size."""

    def __init__(self, tex: str) -> None:
        self.tokens = [t for t in _TOKEN.findall(tex) if not t.isspace()]
        self.i = 0

    def _next(self) -> str | None:
        if self.i >= len(self.tokens):
            return None
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def _peek(self) -> str | None:
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def group_tokens(self) -> list[str]:
        """The tokens of the next argument: a braced group (without its braces) or one token."""
        tok = self._next()
        if tok != "{":
            return [] if tok is None else [tok]
        depth, out = 1, []
        while (tok := self._next()) is not None:
            if tok == "{":
                depth += 1
            elif tok == "}":
                depth -= 1
                if depth == 0:
                    break
            out.append(tok)
        return out

    def arg(self, level: int) -> float:
        return _measure_tokens(self.group_tokens(), level)

    def seq(self, level: int) -> float:
        size = _SIZE[min(level, 3)]
        total = 0.0
        last_script = None  # width of the script just set, when a second one may stack on it
        stacked_limits = False
        while (tok := self._next()) is not None:
            if tok in "^_":
                w = self.arg(min(max(level, 1) + 1, 3))
                if stacked_limits:
                    total += max(0.0, w - (last_script or 0.0))
                    last_script = max(w, last_script or 0.0)
                    continue
                total += w if last_script is None else max(0.0, w - last_script)
                last_script = w if last_script is None else max(w, last_script)
                continue
            last_script = None
            if tok == "{":
                self.i -= 1
                total += self.arg(level)
                stacked_limits = False
                continue
            if tok.startswith("\\"):
                total += self._command(tok[1:], level, size)
                stacked_limits = tok[1:] == "limits" or (stacked_limits and tok[1:] in _LARGE_OPS)
                if tok[1:] in _LARGE_OPS and self._peek() == "\\limits":
                    stacked_limits = True
                if stacked_limits:
                    last_script = 0.0
                continue
            stacked_limits = False
            total += _char_width(tok, level) * 1.0
        return total

    def _command(self, name: str, level: int, size: float) -> float:
        if name in ("frac", "dfrac", "tfrac", "binom"):
            inner = level + 1 if name != "dfrac" else 1
            num, den = self.arg(inner), self.arg(inner)
            return max(num, den) + 0.25 * size
        if name in _DELIM_SIZERS:
            delim = self._next() or "."
            if delim == ".":
                return 0.0
            return (0.5 if delim in ("\\{", "\\}", "\\langle", "\\rangle") else 0.42) * size
        if name == "sqrt":
            if self._peek() == "[":
                while self._next() not in ("]", None):
                    pass
            return self.arg(level) + 0.85 * size
        if name in _STYLED:
            inner = self.group_tokens()
            letters = sum(1 for t in inner if not t.startswith("\\") and t not in "{}")
            extra = 0.17 * size if name == "operatorname" else 0.0
            return 0.5 * size * letters + _measure_tokens([t for t in inner if t.startswith("\\")], level) + extra
        if name in _ACCENTS:
            return self.arg(level)
        if name in _FUNCTIONS:
            return (0.45 * len(name) + 0.17) * size
        if name in _SPACES:
            return _SPACES[name] * size
        if name in _LARGE_OPS:
            return _LARGE_OPS[name] * (1.0 if level == 0 else 0.7) * size
        if name == "limits":
            return 0.0
        if name == "begin":
            return self._environment(level)
        if name in ("cdot",):
            return (0.28 + (0.44 if level < 2 else 0.0)) * size
        if name in ("times", "pm", "mp"):
            return (0.78 + (0.44 if level < 2 else 0.0)) * size
        if name in ("ldots", "cdots", "dots"):
            return 1.2 * size
        if name in ("infty",):
            return 1.0 * size
        if name in ("{", "}", "%", "#", "$", "_", "&"):
            return 0.5 * size
        if name and name[0].isupper():  # \Gamma, \Omega, ...
            return 0.75 * size
        return 0.6 * size  # \alpha, \partial, and anything else of one glyph

    def _environment(self, level: int) -> float:
        """A matrix-like environment: the sum of its column widths and the gaps between them."""
        self.group_tokens()  # the environment's name
        depth, body = 0, []
        while (tok := self._next()) is not None:
            if tok == "\\begin":
                depth += 1
            elif tok == "\\end":
                if depth == 0:
                    self.group_tokens()
                    break
                depth -= 1
            body.append(tok)
        rows, row, cell, brace = [], [], [], 0
        for tok in body:
            if tok == "{":
                brace += 1
            elif tok == "}":
                brace -= 1
            if brace == 0 and tok == "&":
                row.append(cell)
                cell = []
            elif brace == 0 and tok == "\\\\":
                row.append(cell)
                rows.append(row)
                row, cell = [], []
            else:
                cell.append(tok)
        if cell or row:
            row.append(cell)
            rows.append(row)
        ncols = max((len(r) for r in rows), default=0)
        cols = [max((_measure_tokens(r[j], max(level, 1)) for r in rows if j < len(r)), default=0.0)
                for j in range(ncols)]
        return sum(cols) + 1.0 * max(ncols - 1, 0)


def _char_width(tok: str, level: int) -> float:
    size = _SIZE[min(level, 3)]
    spaced = level < 2  # binary and relation spacing vanishes in scripts
    if tok in "+-":
        return (0.78 + (0.44 if spaced else 0.0)) * size
    if tok in "=<>":
        return (0.78 + (0.56 if spaced else 0.0)) * size
    if tok == ",":
        return (0.28 + (0.17 if spaced else 0.0)) * size
    if tok in "()[]":
        return 0.39 * size
    if tok in ".|'!;:":
        return 0.28 * size
    if tok.isdigit():
        return 0.5 * size
    if tok.isupper():
        return 0.74 * size
    if tok.isalpha():
        return 0.53 * size
    if tok == "&" or tok == "}":
        return 0.0
    return 0.5 * size


def _measure_tokens(tokens: list[str], level: int) -> float:
    m = _Measure("")
    m.tokens = tokens
    return m.seq(level)


def width(tex: str) -> float:
    """Estimated width in em of a display-style formula (good to about 15 % on SymPy's output)."""
    return _Measure(tex).seq(0)
