"""Sampled trajectories → CSV and JSON for other tools (spreadsheets, plotting, players).

Both formats hold a time column [s] and one column per joint, each named with its unit:

* CSV: a header ``time [s],joint1 [rad],…,gripper [m]`` and one row per sample;
* JSON: ``{"format": "robopose-trajectory", "version": 1, "columns": [{"name": "time",
  "unit": "s"}, …], "data": [[t, q1, …], …]}`` with one sample per line.

Numbers are written in Python's shortest exact form, so reading a file back gives the very
same floats. Files are written atomically.
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robopose.config.atomic import write_text_atomic
from robopose.config.files import read_text
from robopose.errors import ConfigError, ModelError
from robopose.model import JointTree

FORMAT = "robopose-trajectory"
FORMAT_VERSION = 1
_HEADER = re.compile(r"^\s*(?P<name>[^\[\]]+?)\s*\[(?P<unit>[^\]]*)\]\s*$")


@dataclass(frozen=True)
class Trajectory:
    """Samples of a motion: ``times`` [s] shape (T,), ``q`` shape (T, N) in ``names`` order,
    each joint in its ``units`` entry (rad or m)."""

    names: tuple[str, ...]
    units: tuple[str, ...]
    times: np.ndarray
    q: np.ndarray

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=float).reshape(-1)
        q = np.asarray(self.q, dtype=float).reshape(len(times), -1) if len(times) else np.zeros(
            (0, len(self.names)))
        if q.shape[1] != len(self.names) or len(self.units) != len(self.names):
            raise ModelError(f"a trajectory of {len(self.names)} joints needs as many columns and units")
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(q))):
            raise ModelError("trajectory samples must be finite")
        object.__setattr__(self, "names", tuple(self.names))
        object.__setattr__(self, "units", tuple(self.units))
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "q", q)

    @classmethod
    def of(cls, tree: JointTree, times, q) -> Trajectory:
        """Samples of ``tree``'s joints, with the units their kinds imply."""
        return cls(tree.names, tuple(j.kind.unit for j in tree.joints), times, q)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Trajectory):
            return NotImplemented
        return (self.names == other.names and self.units == other.units
                and np.array_equal(self.times, other.times) and np.array_equal(self.q, other.q))

    __hash__ = None  # type: ignore[assignment]  # arrays inside: compared by value, not hashable


def _headers(traj: Trajectory) -> list[tuple[str, str]]:
    return [("time", "s"), *zip(traj.names, traj.units)]


def to_csv(traj: Trajectory) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([f"{n} [{u}]" for n, u in _headers(traj)])
    for t, row in zip(traj.times.tolist(), traj.q.tolist()):
        writer.writerow([repr(t), *map(repr, row)])
    return out.getvalue()


def to_json(traj: Trajectory) -> str:
    columns = json.dumps([{"name": n, "unit": u} for n, u in _headers(traj)])
    rows = ",\n".join("  " + json.dumps([t, *row]) for t, row in zip(traj.times.tolist(), traj.q.tolist()))
    return (f'{{"format": "{FORMAT}", "version": {FORMAT_VERSION},\n"columns": {columns},\n'
            f'"data": [\n{rows}\n]}}\n')


def write_csv(traj: Trajectory, path: str | Path) -> None:
    write_text_atomic(path, to_csv(traj))


def write_json(traj: Trajectory, path: str | Path) -> None:
    write_text_atomic(path, to_json(traj))


def export_trajectory(path: str | Path, tree: JointTree, times, q) -> Trajectory:
    """Write samples of ``tree``'s joints to ``path``; the suffix (.csv or .json) picks the format."""
    path = Path(path)
    traj = Trajectory.of(tree, times, q)
    writers = {".csv": write_csv, ".json": write_json}
    if path.suffix.lower() not in writers:
        raise ConfigError("unknown export format; use a .csv or .json file name", file=str(path))
    writers[path.suffix.lower()](traj, path)
    return traj


def _read(path: Path) -> str:
    return read_text(path)  # a regular file, size capped


def _number(text: str, file: str, line: int, column: str) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise ConfigError(f"expected a number, got {text!r}", file=file, line=line, key=column) from None
    if not math.isfinite(value):
        raise ConfigError(f"expected a finite number, got {text!r}", file=file, line=line, key=column)
    return value


def _build(headers: list[tuple[str, str]], rows: list[list[float]], file: str) -> Trajectory:
    if not headers or headers[0] != ("time", "s"):
        raise ConfigError("the first column must be 'time [s]'", file=file, line=1)
    data = np.array(rows, dtype=float).reshape(len(rows), len(headers))
    names = tuple(n for n, _ in headers[1:])
    return Trajectory(names, tuple(u for _, u in headers[1:]), data[:, 0], data[:, 1:])


def read_csv(path: str | Path) -> Trajectory:
    """Read a trajectory written by :func:`write_csv` (or any CSV in that layout)."""
    path = Path(path)
    lines = list(csv.reader(io.StringIO(_read(path))))
    if not lines:
        raise ConfigError("empty file; expected a header 'time [s],…'", file=str(path))
    headers = []
    for cell in lines[0]:
        match = _HEADER.match(cell)
        if not match:
            raise ConfigError(f"column header {cell!r} is not 'name [unit]'", file=str(path), line=1)
        headers.append((match["name"], match["unit"]))
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        if len(line) != len(headers):
            raise ConfigError(f"expected {len(headers)} values, got {len(line)}", file=str(path), line=number)
        rows.append([_number(v, str(path), number, headers[i][0]) for i, v in enumerate(line)])
    return _build(headers, rows, str(path))


def read_json(path: str | Path) -> Trajectory:
    """Read a trajectory written by :func:`write_json`."""
    path = Path(path)
    file = str(path)
    try:
        doc = json.loads(_read(path))
    except json.JSONDecodeError as exc:
        raise ConfigError(f"JSON syntax: {exc.msg}", file=file, line=exc.lineno) from None
    except RecursionError:  # thousands of nested brackets
        raise ConfigError("JSON: nested too deeply", file=file) from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise ConfigError(f"not a {FORMAT} file", file=file)
    if doc.get("version") != FORMAT_VERSION:
        raise ConfigError(f"unsupported version {doc.get('version')!r}", file=file, key="version")
    try:
        headers = [(str(c["name"]), str(c["unit"])) for c in doc["columns"]]
        rows = doc["data"]
    except (KeyError, TypeError):
        raise ConfigError("expected 'columns' (name, unit) and 'data'", file=file) from None
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != len(headers):
            raise ConfigError(f"expected {len(headers)} values", file=file, key=f"data[{i}]")
        for v in row:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ConfigError(f"expected finite numbers, got {v!r}", file=file, key=f"data[{i}]")
    return _build(headers, rows, file)
