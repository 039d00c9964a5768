"""Build the report's PDF with latexmk, in a build directory outside generated/ (the PDF is not committed).

TeX is a Debian tool, not a Python dependency: when it is missing the caller gets `TexMissing` naming
the packages to install.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

DEBIAN_PACKAGES = "texlive-latex-base texlive-latex-recommended latexmk"
TOOLS = ("latexmk", "pdflatex")
MAIN = "flapsym-derivations"
# Overfull boxes up to this wide are invisible in print; anything wider counts as running off the page.
OVERFULL_LIMIT_PT = 20.0
MAX_BUILDS = 4  # latexmk invocations before giving up on references that never settle


class TexMissing(RuntimeError):
    """latexmk or pdflatex is not on PATH."""


class TexFailed(RuntimeError):
    """latexmk ran and failed; the message ends with the tail of the log."""


def missing_tools() -> list[str]:
    return [t for t in TOOLS if shutil.which(t) is None]


def require_tex() -> None:
    missing = missing_tools()
    if missing:
        raise TexMissing(f"{' and '.join(missing)} not found: the PDF needs TeX Live; install the Debian "
                         f"packages {DEBIAN_PACKAGES} (e.g. apt-get install {DEBIAN_PACKAGES})")


def build_pdf(source: Path, build: Path, timeout: float = 900) -> Path:
    """Copy the rendered report (the .tex and its figures) into `build` and run latexmk there.

    latexmk judges an unchanged .aux by its size and modification time in whole seconds, so a pass
    that moves a page reference within the same second can end the build early; while the last
    pass's log still asks for a rerun, latexmk is run again with -g (force one more pass)."""
    require_tex()
    build.mkdir(parents=True, exist_ok=True)
    shutil.copytree(source, build, dirs_exist_ok=True)
    env = dict(os.environ, SOURCE_DATE_EPOCH="0", FORCE_SOURCE_DATE="1")  # no build date in the PDF
    cmd = ["latexmk", "-pdf", "-interaction=nonstopmode", "-halt-on-error", "-file-line-error", f"{MAIN}.tex"]
    pdf, log = build / f"{MAIN}.pdf", build / f"{MAIN}.log"
    for attempt in range(MAX_BUILDS):
        proc = subprocess.run(cmd if attempt == 0 else cmd[:1] + ["-g"] + cmd[1:], cwd=build, env=env,
                              capture_output=True, text=True, timeout=timeout)
        if proc.returncode != 0 or not pdf.exists():
            tail = log.read_text(errors="replace")[-3000:] if log.exists() else proc.stdout[-3000:]
            raise TexFailed(f"latexmk failed (exit {proc.returncode}) in {build}:\n{tail}")
        if not asks_for_rerun(log.read_text(errors="replace")):
            return pdf
    raise TexFailed(f"cross-references did not settle after {MAX_BUILDS} latexmk runs in {build}")


def asks_for_rerun(log_text: str) -> bool:
    return bool(re.search(r"Rerun to get|Rerun LaTeX|Table widths have changed", log_text))


def overfull_boxes(log_text: str) -> list[tuple[float, str]]:
    """(width in pt, the log line) of every overfull box wider than OVERFULL_LIMIT_PT."""
    out = []
    for m in re.finditer(r"^Overfull \\[hv]box \((\d+(?:\.\d+)?)pt too (?:wide|high)\).*$", log_text, re.M):
        if float(m.group(1)) > OVERFULL_LIMIT_PT:
            out.append((float(m.group(1)), m.group(0)))
    return out


def undefined_references(log_text: str) -> list[str]:
    pattern = r"^(?:LaTeX Warning: (?:Reference|Citation) .* undefined.*|LaTeX Warning: There were undefined.*)$"
    return re.findall(pattern, log_text, re.M)


def shrunk_lines(log_text: str) -> int:
    """How many display lines the template's \\fitline had to shrink (each is logged once per pass)."""
    return len(re.findall(r"^flapsym: a display line of", log_text, re.M))
