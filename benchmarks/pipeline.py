"""Wall time of `flapsym verify --paper doman2009` (split into derivation, quadrature and comparison) and
of cold and warm `flapsym regenerate`, each against a peer measured in the same run.

Run: .venv/bin/python benchmarks/pipeline.py   (prints a table; numbers go to BENCHMARKS.md)
Peers: `python -c "import sympy"` (the floor of any SymPy run), and SymPy's plain time-domain integrate
of one cycle average (the approach the wing-phase change of variable replaces).
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PY = sys.executable

SPLIT = r"""
import json, time, warnings
t0 = time.perf_counter()
from flapsym.derivation.doman2009 import allocation, cycle_average, model
t_import = time.perf_counter()
cycle_average.average_wrench(); cycle_average.average_wrench_jacobian()
allocation.hover_frequency(); allocation.effectiveness_inverse(); model.instantaneous_wrench()
t_derive = time.perf_counter()
from flapsym.derivation.doman2009 import verification
quad = verification.run_quadrature()
t_quad = time.perf_counter()
verification.build_catalogue.__globals__["run_quadrature"] = lambda: quad
cat = verification.build_catalogue()
t_end = time.perf_counter()
print(json.dumps({"import": t_import - t0, "derivation": t_derive - t_import, "quadrature": t_quad - t_derive,
                  "comparison": t_end - t_quad, "total": t_end - t0}))
"""

PEER_INTEGRATE = r"""
import time, sympy as sp
t = sp.Symbol('t', nonnegative=True); w = sp.Symbol('omega', positive=True); d = sp.Symbol('delta', positive=True)
k = sp.Symbol('k_L', positive=True)
sg = d * w / (w - 2 * d); xi = -2 * sp.pi * d / (w - 2 * d)
t0 = time.perf_counter()
up = sp.integrate(k * (w - d)**2 * sp.sin((w - d) * t)**2, (t, 0, sp.pi / (w - d)))
down = sp.integrate(k * (w + sg)**2 * sp.sin((w + sg) * t + xi)**2, (t, sp.pi / (w - d), 2 * sp.pi / w))
x = sp.simplify(w / (2 * sp.pi) * (up + down))
print(time.perf_counter() - t0)
"""


def timed(cmd: list[str], cwd: Path, env: dict | None = None) -> float:
    """Wall seconds of one command; its CPU seconds are kept in CPU[-1] (wall is inflated on a loaded
    machine, CPU time much less so)."""
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=dict(os.environ, **(env or {})))
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    CPU.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return wall


CPU: list[float] = []


def main() -> None:
    rows = []
    verify = timed([PY, "-m", "flapsym.cli.main", "verify", "--paper", "doman2009", "--quiet"], ROOT)
    verify_cpu = CPU[-1]
    split = json.loads(subprocess.run([PY, "-c", SPLIT], cwd=ROOT, check=True, capture_output=True,
                                      text=True).stdout)
    import_sympy = timed([PY, "-c", "import sympy"], ROOT)
    naive = float(subprocess.run([PY, "-c", PEER_INTEGRATE], cwd=ROOT, check=True, capture_output=True,
                                 text=True).stdout)
    rows.append(("flapsym verify --paper doman2009", verify, "target 20 s", verify / 20.0))
    rows.append(("  the same, CPU seconds", verify_cpu, "target 20 s", verify_cpu / 20.0))
    for k in ("import", "derivation", "quadrature", "comparison"):
        rows.append((f"  of which {k}", split[k], "", split[k] / split["total"]))
    rows.append(("peer: python -c 'import sympy'", import_sympy, "verify / peer", verify / import_sympy))
    rows.append(("peer: sympy integrate in time, X average of one wing", naive, "verify / peer", verify / naive))
    with tempfile.TemporaryDirectory() as tmp:
        proj = Path(tmp) / "flapsym"
        shutil.copytree(ROOT, proj, ignore=shutil.ignore_patterns(".venv", ".git", ".flapsym-cache", "build",
                                                                  "__pycache__", ".generated-*"))
        cold = timed([PY, "-m", "flapsym.cli.main", "regenerate", "--quiet"], proj)
        warm = timed([PY, "-m", "flapsym.cli.main", "regenerate", "--quiet"], proj)
        check = timed([PY, "-m", "flapsym.cli.main", "regenerate", "--check", "--quiet"], proj)
    rows.append(("flapsym regenerate, cold (empty cache)", cold, "target 60 s", cold / 60.0))
    rows.append(("flapsym regenerate, warm (cached)", warm, "target 3 s; warm / cold", warm / cold))
    rows.append(("flapsym regenerate --check, warm", check, "warm / peer", check / import_sympy))
    load = os.getloadavg()[0]
    rows.append((f"(load average during the run: {load:.2f} on {os.cpu_count()} cores)", 0.0, "", None))
    width = max(len(r[0]) for r in rows)
    print(f"{'measure'.ljust(width)}  {'seconds':>8}  ratio")
    for name, secs, what, ratio in rows:
        r = "" if ratio is None else f"{ratio:.3f} ({what})" if what else f"{ratio:.3f}"
        print(f"{name.ljust(width)}  {secs:8.2f}  {r}")


if __name__ == "__main__":
    main()
