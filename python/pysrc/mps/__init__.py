"""mps from Python: Moving Particle Semi-implicit simulation of dam breaks and wall loads.

``mps.run(case, l0=None, **overrides)`` runs a case exactly as ``mps run`` does (the same
digest) and returns a :class:`Run` whose tables are pandas DataFrames when pandas is
installed, else dicts of NumPy arrays. ``mps.Solver(case)`` steps a case and hands out its
particle fields as NumPy arrays. Case keys are set with ``**overrides``, a double
underscore for the dot (``model__source="density"``), or ``set={"model.source":
"density"}``. Bad input raises :class:`CaseError` (a ``ValueError``) naming the key; a run
that fails raises :class:`RunError`.
"""

import json

import numpy as np

from . import _core
from ._core import CaseError, RunError

__all__ = ["run", "Run", "Solver", "CaseError", "RunError", "cases"]


def cases():
    """The names of the bundled cases."""
    return list(_core.BUNDLED)


def _value(v):
    """A Python value as TOML text for ``--set``."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    raise CaseError(f"cannot set a case key to {v!r}: give a number, a bool or a string")


def _sets(overrides, extra):
    pairs = [(k.replace("__", "."), v) for k, v in overrides.items()]
    pairs += list((extra or {}).items())
    return [f"{k}={_value(v)}" for k, v in pairs]


def _table(columns):
    arrays = {k: np.asarray(v) for k, v in columns.items()}
    try:
        import pandas as pd
    except ImportError:
        return arrays
    return pd.DataFrame(arrays)


class Snapshot:
    """One particle snapshot: ``t`` (s), ``step`` and its fields as NumPy arrays
    (``kind`` 0 fluid, 1 wall, 2 dummy, 3 retired; ``x``, ``y``, ``u``, ``v``, ``p``,
    ``n``, ``surface``, and ``z``, ``w`` in 3D)."""

    def __init__(self, t, step, fields):
        self.t = t
        self.step = step
        self.fields = {k: np.asarray(v) for k, v in fields.items()}

    def __getattr__(self, name):
        try:
            return self.__dict__["fields"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __repr__(self):
        return f"Snapshot(t={self.t:.4f}, step={self.step}, particles={len(self.fields['x'])})"


class Run:
    """A finished run: ``digest`` (as ``mps run`` prints it), ``summary`` (the dict of
    ``summary.json``), ``front`` (``front.csv``), ``probes`` (``probes.csv``, or None),
    ``snapshots`` (a list of :class:`Snapshot`) and ``out`` (the folder, or None)."""

    def __init__(self, raw):
        self.digest = raw["digest"]
        self.summary = json.loads(raw["summary"])
        self.front = _table(raw["front"])
        self.probes = None if raw["probes"] is None else _table(raw["probes"])
        self.snapshots = [Snapshot(t, k, f) for (t, k, f) in raw["snapshots"]]
        self.out = raw["out"]

    def __repr__(self):
        s = self.summary
        return f"Run({s['case']!r}, steps={s['steps']}, digest={self.digest!r})"


def run(case, l0=None, end_time=None, out=None, threads=None, set=None, **overrides):
    """Runs ``case`` (a bundled name or a ``.toml`` path) as ``mps run`` does.

    ``l0`` refines the spacing (and scales ``dt``), ``end_time`` overrides the case's,
    ``out`` keeps the output folder (by default a temporary one is removed), ``threads``
    sets the threads (the same bits for any count). Returns a :class:`Run`.
    """
    raw = _core.run_case(case, l0, end_time, _sets(overrides, set), out, threads)
    return Run(raw)


class Solver:
    """A case stepped from Python, built as ``mps run`` starts it.

    ``step(n)`` takes ``n`` steps and returns their CG iterations; ``x``, ``y``, ``u``,
    ``v``, ``p``, ``kind`` (and ``z``, ``w`` in 3D) are the particle fields as NumPy
    arrays; ``time``, ``steps`` and ``digest`` as in ``mps run``.
    """

    def __init__(self, case, l0=None, set=None, **overrides):
        self._s = _core.Solver(case, l0, _sets(overrides, set))
        self._fields = None

    def step(self, n=1):
        self._fields = None
        return np.asarray(self._s.step(n))

    def fields(self):
        """Every field as a dict of NumPy arrays."""
        if self._fields is None:
            self._fields = {k: np.asarray(v) for k, v in self._s.fields().items()}
        return self._fields

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        if name in ("time", "steps", "digest", "name", "dt"):
            return getattr(self._s, name)
        try:
            return self.fields()[name]
        except KeyError:
            raise AttributeError(name) from None

    def __repr__(self):
        return f"Solver({self._s.name!r}, t={self._s.time:.4f}, steps={self._s.steps})"
