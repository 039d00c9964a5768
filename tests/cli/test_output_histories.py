"""`flapsym simulate --output-histories FILE`: the flights' time histories written to NPZ or CSV, loadable
and the same flights flapsym.simulate flies; nothing written (nor a temporary file left) on bad input or
a diverged run. schenato2003 over a few wingbeats: each command here takes a second or two."""
from __future__ import annotations

import csv
import json
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import flapsym
from flapsym.cli.main import main
from flapsym.simulator import histories

ROOT = Path(__file__).resolve().parents[2]


def simulate(*argv) -> int:
    return main(["simulate", "--paper", "schenato2003", "--quiet", *argv])


def test_hover_writes_each_nominal_flight(tmp_path):
    """Each nominal flight's histories with the --json figures as the summary. The command flies the six
    nominal flights as one system (CVODES at 1e-10 / sqrt(6)), flapsym.simulate one alone (1e-10): the
    first agrees with it to ~2e-9 of each column's largest value, compared at 1e-6. Its batch of one is
    flapsym.simulate's seed 2003 flown alone in both: the same figures to the bit."""
    out, figures = tmp_path / "hover.npz", tmp_path / "hover.json"
    assert simulate("--scenario", "hover", "--wingbeats", "20", "--batch", "1", "--json", str(figures),
                    "--output-histories", str(out)) == 0
    flown, summary = histories.load(out)
    assert summary == json.loads(figures.read_text())
    assert [h.label for h in flown] == [f"perturbation{i}_{p}" for i in (1, 2) for p in ("T", "T_2", "T_4")]
    assert [h.attributes["factor"] for h in flown[:3]] == [1.0, 0.5, 0.25]
    alone = flapsym.simulate("schenato2003", wingbeats=20)
    first = flown[0]
    assert first.time.shape == alone.time.shape and first.columns == alone.columns
    for name, values in alone.histories[0].series.items():
        scale = np.abs(values).max(axis=0) + 1e-300
        assert np.all(np.abs(first.series[name] - values) <= 1e-6 * scale), name
    member = flapsym.simulate("schenato2003", wingbeats=summary["batch"]["wingbeats"], seed=2003)
    assert summary["batch"]["worst_residual"] == member.summary["residual"]


def test_the_readmes_command_writes_a_csv_of_each_periods_run(tmp_path):
    """The README's --output-histories command, run as written in an empty directory: a CSV with each
    period's open-loop run, the same samples (every bit: repr) as flapsym.simulate's."""
    text = (ROOT / "README.md").read_text()
    line = next(x for x in text.splitlines() if x.startswith(".venv/bin/flapsym simulate") and "--output-histories" in x)
    argv = shlex.split(line)[1:]
    done = subprocess.run([sys.executable, "-m", "flapsym", *argv], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    target = tmp_path / argv[argv.index("--output-histories") + 1]
    rows = list(csv.reader(target.open()))
    header, body = rows[0], rows[1:]
    assert header[:4] == ["flight", "period_s", "factor", "time [s]"] and "transformed.q_w [1]" in header
    run = flapsym.simulate("schenato2003", "open-loop", wingbeats=int(argv[argv.index("--wingbeats") + 1]))
    assert sorted({r[0] for r in body}) == sorted(h.label for h in run.histories) == ["T", "T_2", "T_4", "T_8"]
    for h in run.histories:
        mine = [r for r in body if r[0] == h.label]
        assert [float(r[3]) for r in mine] == h.time.tolist()
        column = header.index("averaged.p_z [m]")
        assert [float(r[column]) for r in mine] == h.series["averaged"][:, 2].tolist()
    assert list(tmp_path.iterdir()) == [target]  # nothing else written, no temporary file left


def _mfi_with(tmp_path: Path, **values) -> Path:
    lines = (ROOT / "flapsym" / "vehicles" / "mfi.toml").read_text().splitlines()
    for key, value in values.items():
        lines[lines.index(f"[{key}]") + 1] = f"value = {value}"
    path = tmp_path / "edited.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("case", ["suffix", "directory", "wingbeats", "cortex-m4", "diverges"])
def test_nothing_is_written_on_bad_input_or_divergence(tmp_path, capsys, case):
    """A bad suffix or directory, a bad option, the processor-in-the-loop controller (whose flights are
    compared, not kept) exit 2; a run that diverges exits 1. None writes the file or leaves a temporary
    one; a file already there keeps its bytes."""
    out = tmp_path / "runs" / "flight.npz"
    out.parent.mkdir()
    argv = ["--scenario", "open-loop", "--wingbeats", "3"]
    if case == "suffix":
        out = out.with_suffix(".txt")
    elif case == "directory":
        out = tmp_path / "absent" / "flight.npz"
    elif case == "wingbeats":
        argv[-1] = "0"
    elif case == "cortex-m4":
        argv = ["--scenario", "hover", "--controller", "cortex-m4"]
    else:  # an inertia a million times too small: the body rates leave their envelope in a few wingbeats
        argv += ["--vehicle", str(_mfi_with(tmp_path, inertia_xx="1e-15", inertia_yy="1e-15", inertia_zz="0.34e-15"))]
    if out.parent.is_dir():
        out.write_bytes(b"kept")
    code = simulate(*argv, "--output-histories", str(out))
    err = capsys.readouterr().err
    assert code == (1 if case == "diverges" else 2), err
    expect = {"suffix": "a histories file ends in .npz or .csv", "directory": "no directory",
              "wingbeats": "--wingbeats must be between 1 and 10000", "cortex-m4": "not with --controller cortex-m4",
              "diverges": "the rate left its envelope"}[case]
    assert expect in err
    if out.parent.is_dir():
        assert out.read_bytes() == b"kept" and sorted(p.name for p in out.parent.iterdir()) == [out.name]
    else:
        assert not out.parent.exists()


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_a_write_that_fails_halfway_leaves_the_old_file(tmp_path, monkeypatch, suffix):
    """The histories go to a temporary file beside the target, renamed over it only when whole: a write
    that fails after its first bytes leaves the file as it was and no temporary file behind."""
    run = flapsym.simulate("schenato2003", wingbeats=2)
    target = tmp_path / f"flight{suffix}"
    target.write_bytes(b"kept")

    def halfway(f, *args, **kwargs):
        f.write("time [s]\n" if suffix == ".csv" else b"PK")
        raise RuntimeError("disk full")

    monkeypatch.setattr(histories, "_csv", halfway)
    monkeypatch.setattr(np, "savez_compressed", halfway)
    with pytest.raises(RuntimeError, match="disk full"):
        run.save(target)
    assert target.read_bytes() == b"kept" and [p.name for p in tmp_path.iterdir()] == [target.name]
