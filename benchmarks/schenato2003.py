"""Wall time of the schenato2003 catalogue, split into the symbolic derivation and the checks.

The derivation is every cached SymPy result the catalogue uses, built first; the checks are then the
rest of build_catalogue(): quadrature, the periodic-state numerics, the comparisons and their proofs.
Run from the repository root: python benchmarks/schenato2003.py [repeats]
"""
from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


def derive() -> None:
    from flapsym.derivation.schenato2003 import (
        averaging, delayed_stall, linearisation, model, pwm, rigid_body, thorax, triangle_wave,
    )

    rigid_body.equations_of_motion()
    rigid_body.attitude_kinematics_residual()
    rigid_body.planar_reduction()
    for convention in ("stated", "swapped"):
        delayed_stall.total_wrench(convention)
        averaging.average_wrench(convention)
        linearisation.input_map(convention)
        linearisation.first_order_wrench(convention)
    linearisation.input_map_pinv()
    triangle_wave.stroke()
    thorax.transfer_functions()
    thorax.characteristics()
    thorax.eigenvalues()
    thorax.underdamped_eigenvalues()
    pwm.table1()
    pwm.symmetric_wrench()
    pwm.centred_two_sided_coefficient()
    pwm.square_wave_coefficient_closed()
    model.instantaneous_wrench()


def one_run() -> tuple[float, float, float]:
    t0 = time.perf_counter()
    from flapsym.derivation.schenato2003.verification import build_catalogue

    t1 = time.perf_counter()
    derive()
    t2 = time.perf_counter()
    cat = build_catalogue()
    t3 = time.perf_counter()
    assert not cat.failed
    return t1 - t0, t2 - t1, t3 - t2


if __name__ == "__main__":
    if sys.argv[1:] == ["--once"]:
        print(" ".join(f"{v:.3f}" for v in one_run()))
        sys.exit(0)
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    runs = []
    for _ in range(repeats):  # a fresh process each time: no SymPy cache carried over
        out = subprocess.run([sys.executable, __file__, "--once"], check=True, capture_output=True, text=True)
        runs.append([float(x) for x in out.stdout.split()])
    for label, k in (("import", 0), ("derivation", 1), ("checks", 2)):
        vals = [r[k] for r in runs]
        print(f"{label:10s} median {statistics.median(vals):6.2f} s  (runs: {', '.join(f'{v:.2f}' for v in vals)})")
