"""phevsim: plug-in hybrid vehicles with a battery and an ultracapacitor.

Every quantity is SI and every name carries its unit (``mass_kg``,
``speed_mps``). A run releases the GIL, so threads scale.

>>> import phevsim
>>> result = phevsim.run(phevsim.Vehicle.builtin("pacifica-phev"), phevsim.Cycle.builtin("udds"))
>>> round(result.summary["fuel_used_kg"], 3)
0.08
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

from . import _native
from ._native import InputError, SolverError

__all__ = [
    "Cycle",
    "InputError",
    "Result",
    "SolverError",
    "Vehicle",
    "run",
    "run_scenario",
    "sweep",
]


def _require_finite(path: str, value: Any) -> None:
    """JSON has no NaN or infinity (``json.dumps`` writes a token the
    native side cannot read): refuse them here, naming the key."""
    if isinstance(value, float) and not math.isfinite(value):
        raise InputError(f"{path} = {value}: must be a finite number")
    if isinstance(value, (list, tuple)):
        for index, item in enumerate(value):
            _require_finite(f"{path}[{index}]", item)
    if isinstance(value, Mapping):
        for key, item in value.items():
            _require_finite(f"{path}.{key}", item)


class Vehicle:
    """A validated vehicle spec. Build one with :meth:`builtin` or
    :meth:`from_toml`; :meth:`with_values` returns a changed, validated copy."""

    __slots__ = ("_native",)

    def __init__(self, native: _native.Vehicle) -> None:
        self._native = native

    @classmethod
    def builtin(cls, name: str) -> "Vehicle":
        """A built-in vehicle: ``"pacifica-stock"`` or ``"pacifica-phev"``."""
        return cls(_native.Vehicle.builtin(name))

    @classmethod
    def from_toml(cls, path: "os.PathLike[str] | str") -> "Vehicle":
        """A vehicle spec file (TOML), validated."""
        return cls(_native.Vehicle.from_toml(os.fspath(path)))

    @property
    def name(self) -> str:
        return self._native.name

    def to_dict(self) -> Dict[str, Any]:
        """The spec as nested dicts, keyed as in the TOML file."""
        return json.loads(self._native.to_json())

    def with_values(self, values: Mapping[str, Any]) -> "Vehicle":
        """A validated copy with each ``"section.key"`` path set, e.g.
        ``{"chassis.mass_kg": 2100, "battery.capacity_ah": 40}``. An unknown
        path or a value the spec refuses raises :class:`InputError`."""
        values = dict(values)
        for path, value in values.items():
            _require_finite(path, value)
        return Vehicle(self._native.with_values_json(json.dumps(values)))

    def __repr__(self) -> str:
        return f"Vehicle({self.name!r})"

    def __reduce__(self):  # picklable, for process pools and Dask workers
        return (_vehicle_from_json, (self._native.to_json(),))


def _vehicle_from_json(text: str) -> Vehicle:
    return Vehicle(_native.Vehicle.from_json(text))


class Cycle:
    """A validated drive cycle: speed (m/s) against time (s), with an
    optional grade (fraction, rise over run, positive uphill)."""

    __slots__ = ("_native",)

    def __init__(self, native: _native.Cycle) -> None:
        self._native = native

    @classmethod
    def builtin(cls, name: str) -> "Cycle":
        """A built-in EPA cycle: ``"udds"``, ``"hwfet"`` or ``"us06"``."""
        return cls(_native.Cycle.builtin(name))

    @classmethod
    def from_file(cls, path: "os.PathLike[str] | str") -> "Cycle":
        """A cycle file: phevsim CSV, EPA text or FASTSim CSV."""
        return cls(_native.Cycle.from_file(os.fspath(path)))

    @classmethod
    def from_arrays(
        cls,
        time_s: Sequence[float],
        speed_mps: Sequence[float],
        grade: Optional[Sequence[float]] = None,
        *,
        name: str = "arrays",
    ) -> "Cycle":
        """A cycle from arrays (NumPy or any sequence of numbers)."""

        def raw(values: Sequence[float]) -> bytes:
            return np.ascontiguousarray(values, dtype="<f8").tobytes()

        return cls(_native.Cycle.from_bytes(name, raw(time_s), raw(speed_mps), None if grade is None else raw(grade)))

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def duration_s(self) -> float:
        return self._native.duration_s

    def __len__(self) -> int:
        return len(self._native)

    def __repr__(self) -> str:
        return repr(self._native)

    def __reduce__(self):  # picklable, for process pools and Dask workers
        return (_cycle_from_bytes, self._native.to_bytes())


def _cycle_from_bytes(name: str, time_s: bytes, speed_mps: bytes, grade: Optional[bytes]) -> Cycle:
    return Cycle(_native.Cycle.from_bytes(name, time_s, speed_mps, grade))


class Result:
    """One run: :attr:`summary` (unit-suffixed metrics) and :attr:`history`
    (NumPy arrays by column name, ``time_s`` first), read on first use.

    A backward run's row is timed at the start of its cycle interval:
    speeds, torques and powers are held over the interval, while what
    accrues or is stored (``fuel_used_kg``, ``distance_m``, the SOCs) is
    at its end, so the last row holds the run's totals. A forward run's
    row is the plant's state at its instant, beside the powertrain's
    signals of the control tick that starts there (its fuel, SOCs and
    work through the tick's end)."""

    __slots__ = ("_native", "_summary", "_history")

    def __init__(self, native: _native.RunOutcome) -> None:
        self._native = native
        self._summary: Optional[Dict[str, float]] = None
        self._history: Optional[Dict[str, np.ndarray]] = None

    @property
    def summary(self) -> Dict[str, float]:
        if self._summary is None:
            self._summary = self._native.summary()
        return self._summary

    @property
    def history(self) -> Dict[str, np.ndarray]:
        if self._history is None:
            self._history = {name: np.frombuffer(raw, dtype="<f8") for name, raw in self._native.columns()}
        return self._history

    def to_pandas(self):
        """The history as a pandas DataFrame (pandas is imported here)."""
        import pandas

        return pandas.DataFrame(self.history)

    def to_polars(self):
        """The history as a polars DataFrame (polars is imported here)."""
        import polars

        return polars.DataFrame(self.history)

    def __repr__(self) -> str:
        return f"Result({len(self.summary)} metrics)"


def run(
    vehicle: Vehicle,
    cycle: Cycle,
    *,
    mode: str = "backward",
    model: str = "ers",
    strategy: Optional[str] = None,
    fixed_step_s: Optional[float] = None,
) -> Result:
    """Runs ``vehicle`` over ``cycle``.

    ``mode`` is ``"backward"`` (quasi-static, the cycle met where the
    powertrain can) or ``"forward"`` (the PID driver on the plant, ``model``
    ``"ers"`` or ``"longitudinal"``). ``strategy`` sets a hybrid's
    ``control.hybrid.mode``: ``"ev"``, ``"blend"`` (the built-in hybrid's)
    or ``"charge-sustaining"``. ``fixed_step_s`` integrates a forward run by
    fixed-step classical Runge–Kutta at that step in seconds (``0.01``, the
    control period, is the fast choice, and the longest: the integrator
    stops at every control tick) instead of adaptive Dormand–Prince; a
    backward run, which has no integrator, refuses it.
    The GIL is released while it runs.
    """
    if strategy is not None:
        vehicle = vehicle.with_values({"control.hybrid.mode": strategy})
    return Result(_native.run(vehicle._native, cycle._native, mode, model, fixed_step_s))


def run_scenario(path: "os.PathLike[str] | str", out_dir: "os.PathLike[str] | str | None" = None) -> List[Dict[str, Any]]:
    """Runs a scenario file and returns its validation rows (dicts with
    ``quantity``, ``unit``, ``thesis``, ``empirical``, ``analytic``,
    ``phevsim``, ``tolerance`` and ``pass``). Its files go to ``out_dir``,
    or to a temporary folder that is removed."""
    if out_dir is not None:
        os.makedirs(out_dir, exist_ok=True)
        return json.loads(_native.run_scenario_json(os.fspath(path), os.fspath(out_dir)))
    with tempfile.TemporaryDirectory() as folder:
        return json.loads(_native.run_scenario_json(os.fspath(path), folder))


from ._sweep import sweep  # noqa: E402  (sweep builds on the names above)
