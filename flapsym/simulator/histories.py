"""Time histories of flights as arrays with named columns and units, and the files they are written to.

A `History` is one flight: its samples (every point the integrator returns, the initial state first)
and, for a hover flight, its wingbeat starts with what the feedback read and set there. Column names and
units come from the model's declaration of flight_dynamics (generated/python/<model>.json beside the
functions flown): the state x and the inputs u as the generated functions take them.

`save(path, histories, summary)` writes NPZ (``.npz``) or CSV (``.csv``), whole or not at all (a
temporary file beside it, renamed over it). NPZ: for each history, its arrays under ``<label>/<name>``
(just ``<name>`` for an unlabelled one), each array's ``<name>_columns`` and ``<name>_units``, its
``attributes`` and the file's ``summary`` as JSON text (no pickles: ``np.load`` opens it as it is).
CSV: one row per sample, a ``flight`` column when there are labels, each column headed ``block.name
[unit]``; a ``start`` column (1 at a wingbeat start) and the starts' own columns filled on those rows
only. `load(path)` reads an NPZ back.
"""
from __future__ import annotations

import csv
import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .craft import Craft
from .flights import ERROR_UNITS, STATE_NAMES, Flight, error_states

FORMATS = (".npz", ".csv")
ERROR_COLUMNS = tuple(zip(STATE_NAMES, ERROR_UNITS))
INTEGRAL_COLUMNS = (("z_x", "m s"), ("z_y", "m s"), ("z_z", "m s"))  # the time integral of the position error


@dataclass
class History:
    """One flight's time histories: `series` sampled at `time` (each n x k), `at_starts` at the wingbeat
    starts `starts` (each m x k; `start_index` the sample at each start); `columns` gives each array's
    (name, unit) per column."""
    time: np.ndarray
    series: dict[str, np.ndarray]
    columns: dict[str, tuple[tuple[str, str], ...]]
    starts: np.ndarray = field(default_factory=lambda: np.zeros(0))
    start_index: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    at_starts: dict[str, np.ndarray] = field(default_factory=dict)
    label: str = ""
    attributes: dict = field(default_factory=dict)

    def arrays(self) -> dict[str, np.ndarray]:
        """Every array by its name: time, the series, starts, start_index and the starts' arrays."""
        return {"time": self.time, **self.series, "starts": self.starts, "start_index": self.start_index,
                **self.at_starts}


def declared_columns(craft: Craft) -> dict[str, tuple[tuple[str, str], ...]]:
    """(name, unit) of the state x and the inputs u, from the declaration of the model's flight_dynamics
    (inputs p, body, u, ..., t, x)."""
    inputs = craft.declaration["inputs"]
    u, x = inputs[2], inputs[-1]
    return {"state": tuple(zip(x["names"], x["units"])), "inputs": tuple(zip(u["names"], u["units"]))}


def of_flight(flight: Flight, label: str = "", attributes: dict | None = None) -> History:
    """A hover flight's histories: the state, its error about hover and the inputs in force at each sample
    (from that sample on: at a wingbeat start, those the start set); at each start the feedback's
    estimate of the averaged error state, the integral it read and whether the actuators limited it."""
    time = np.concatenate(flight.sample_times)
    xs = np.hstack(flight.samples)
    starts = np.array(flight.starts)
    index = _nearest(time, starts)
    inputs, integral, limited = (np.array(v) for v in zip(*flight.commands))
    in_force = inputs[np.searchsorted(index, np.arange(len(time)), side="right") - 1]
    declared = declared_columns(flight.craft)
    return History(time, {"state": xs.T.copy(), "error": error_states(xs, flight.qh), "inputs": in_force},
                   {**declared, "error": ERROR_COLUMNS, "estimate": ERROR_COLUMNS, "integral": INTEGRAL_COLUMNS,
                    "limited": (("limited", "1"),)},
                   starts, index, {"estimate": np.array(flight.estimates), "integral": integral,
                                   "limited": limited.astype(bool)[:, None]},
                   label, dict(attributes or {}))


def of_open_loop(craft: Craft, run, label: str = "", attributes: dict | None = None) -> History:
    """An open-loop run (open_loop.Run): the flapping state, the averaged model's from the same start and
    from the transformed one, at the same times."""
    state = declared_columns(craft)["state"]
    return History(run.times, {"state": run.states, "averaged": run.averaged, "transformed": run.transformed},
                   {"state": state, "averaged": state, "transformed": state}, label=label,
                   attributes={"period_s": run.period, **(attributes or {})})


def factor_label(factor: float) -> str:
    """A run's label by its period: T, T_2 for T/2, ... (a label is a key prefix: no slash)."""
    return "T" if factor == 1 else f"T_{1 / factor:g}"


def _nearest(time: np.ndarray, at: np.ndarray) -> np.ndarray:
    """The index of the sample nearest each of the times `at` (a start is a sample's time to an ulp)."""
    i = np.clip(np.searchsorted(time, at), 1, max(len(time) - 1, 1))
    return np.where(np.abs(time[i - 1] - at) <= np.abs(time[np.minimum(i, len(time) - 1)] - at), i - 1, i)


def check_path(path: Path) -> Path:
    """The path of a histories file, its suffix one of FORMATS and its directory there (ValueError else)."""
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise ValueError(f"a histories file ends in {' or '.join(FORMATS)}, got {str(path)!r}")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise ValueError(f"{str(path)!r}: no directory {str(parent)!r} to write it into")
    return path


def save(path: Path, histories: list[History], summary: dict | None = None) -> Path:
    """Write the histories (NPZ or CSV by the suffix), whole or not at all."""
    path = check_path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".", prefix=f".{path.name}.")
    try:
        if path.suffix.lower() == ".npz":
            with os.fdopen(fd, "wb") as f:
                np.savez_compressed(f, **_npz(histories, summary))
        else:
            with os.fdopen(fd, "w", newline="", encoding="utf-8") as f:
                _csv(f, histories)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp's file is the owner's alone; the file written is not
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _npz(histories: list[History], summary: dict | None) -> dict[str, np.ndarray]:
    out = {"summary": np.array(json.dumps(summary))} if summary is not None else {}
    for h in histories:
        prefix = f"{h.label}/" if h.label else ""
        for name, values in h.arrays().items():
            out[prefix + name] = np.asarray(values)
        for name, cols in h.columns.items():
            out[f"{prefix}{name}_columns"] = np.array([c for c, _ in cols], str)
            out[f"{prefix}{name}_units"] = np.array([u for _, u in cols], str)
        # which arrays are the samples' and which the starts' (np.array of str: no pickle)
        out[prefix + "series"] = np.array(list(h.series), str)
        out[prefix + "at_starts"] = np.array(list(h.at_starts), str)
        out[prefix + "attributes"] = np.array(json.dumps(h.attributes))
    return out


def load(path: Path) -> tuple[list[History], dict | None]:
    """The histories and the summary of an NPZ that save() wrote."""
    with np.load(Path(path), allow_pickle=False) as data:
        summary = json.loads(str(data["summary"])) if "summary" in data.files else None
        histories = []
        for key in (k for k in data.files if k == "attributes" or k.endswith("/attributes")):
            label = key[:-len("/attributes")] if "/" in key else ""
            prefix = f"{label}/" if label else ""
            series, at_starts = (data[prefix + k].tolist() for k in ("series", "at_starts"))
            columns = {n: tuple(zip(data[f"{prefix}{n}_columns"].tolist(), data[f"{prefix}{n}_units"].tolist()))
                       for n in series + at_starts}
            histories.append(History(data[prefix + "time"], {n: data[prefix + n] for n in series}, columns,
                                     data[prefix + "starts"], data[prefix + "start_index"],
                                     {n: data[prefix + n] for n in at_starts}, label,
                                     json.loads(str(data[key]))))
    return histories, summary


def _csv(f, histories: list[History]) -> None:
    first = histories[0]
    labelled = any(h.label for h in histories)
    scalars = [k for k, v in first.attributes.items() if isinstance(v, (int, float)) and not isinstance(v, bool)]
    header = (["flight"] if labelled else []) + scalars + ["time [s]"]
    header += [f"{name}.{c} [{u}]" for name in first.series for c, u in first.columns[name]]
    if first.at_starts:
        header += ["start"] + [f"{name}.{c} [{u}]" for name in first.at_starts for c, u in first.columns[name]]
    writer = csv.writer(f)
    writer.writerow(header)
    for h in histories:
        ahead = ([h.label] if labelled else []) + [repr(float(h.attributes[k])) for k in scalars]
        series = np.hstack([h.time[:, None]] + [np.asarray(v, float).reshape(len(h.time), -1) for v in h.series.values()])
        starts = np.hstack([np.asarray(v, float).reshape(len(h.starts), -1) for v in h.at_starts.values()]) \
            if h.at_starts else None
        row_of_start = {int(i): k for k, i in enumerate(h.start_index)}
        for i, row in enumerate(series):
            cells = ahead + [repr(float(v)) for v in row]
            if starts is not None:
                k = row_of_start.get(i)
                cells += ["0"] + [""] * starts.shape[1] if k is None else ["1"] + [repr(float(v)) for v in starts[k]]
            writer.writerow(cells)
