"""BENCHMARKS.md's sections as the benchmark scripts write them: a script prints its section, and with --write
replaces it in BENCHMARKS.md (from its "## " heading to the next one), keeping the rest of the file, so that
every number in a script's section is that script's, from one run. Writing is asked for, never the default:
a run to look at a number leaves the committed file alone (`make benchmark` passes --write)."""
from __future__ import annotations

import argparse
import os
import platform
import re
import shutil
import subprocess
from pathlib import Path

PATH = Path(__file__).resolve().parent.parent / "BENCHMARKS.md"


def write_section(text: str, path: Path = PATH) -> Path:
    """Replace the section whose heading is text's first line (appended if there is none)."""
    heading = text.splitlines()[0]
    if not heading.startswith("## "):
        raise ValueError(f"a section starts with its '## ' heading, not {heading!r}")
    old = path.read_text() if path.exists() else "# Benchmarks\n"
    pattern = re.compile(rf"^{re.escape(heading)}\n.*?(?=^## |\Z)", re.S | re.M)
    if pattern.search(old):
        new = pattern.sub(lambda _: text.rstrip() + "\n\n", old, count=1)
    else:
        new = old.rstrip() + "\n\n" + text
    path.write_text(new.rstrip() + "\n")
    return path


def section_parser(description: str) -> argparse.ArgumentParser:
    """The options of every script that has a section: --write, off unless given."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--write", action="store_true",
                        help=f"also write the section into {PATH.name} (default: print it only)")
    return parser


def timing_parser(description: str, rounds: int, runs: int) -> argparse.ArgumentParser:
    """The options of a timing benchmark: --write, --json FILE, --rounds N, --runs N."""
    parser = section_parser(description)
    parser.add_argument("--json", type=Path, help="also write the results to this file")
    parser.add_argument("--rounds", type=int, default=rounds, help=f"rounds a process (default {rounds})")
    parser.add_argument("--runs", type=int, default=runs, help=f"processes (default {runs})")
    return parser


def publish(text: str, write: bool, path: Path = PATH) -> None:
    """The section printed, and written into BENCHMARKS.md when asked (--write)."""
    print("\n" + text)
    if write:
        print(f"wrote {write_section(text, path)}")


def load_average() -> str:
    """The 1, 5 and 15 minute load averages and the number of cores: how busy the machine was."""
    return f"{', '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min) on {os.cpu_count()} cores"


def machine(*tools: str) -> str:
    """The CPU's model name, with gcc's version, `tools` and arm-none-eabi-gcc's where it is installed."""
    cpu = platform.processor() or platform.machine()
    for line in Path("/proc/cpuinfo").read_text().splitlines() if Path("/proc/cpuinfo").exists() else []:
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break

    def version(compiler: str) -> str:
        return subprocess.run([compiler, "-dumpfullversion"], capture_output=True, text=True, check=True).stdout.strip()

    named = [f"gcc {version('gcc')}", *tools]
    if shutil.which("arm-none-eabi-gcc"):
        named.append(f"arm-none-eabi-gcc {version('arm-none-eabi-gcc')}")
    return f"{cpu} ({', '.join(named)})"
