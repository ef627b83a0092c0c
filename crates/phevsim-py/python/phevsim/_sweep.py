"""Design sweeps: one run per design and cycle, locally on threads or on a
Dask cluster, gathered into one pandas DataFrame in a fixed order."""

from __future__ import annotations

import itertools
import json
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

# Runs per Dask task (whole designs). A backward UDDS run takes about a third
# of a millisecond and a Dask task 1–2 ms of scheduler time, so tasks of 64
# runs keep that overhead under a tenth (docs/SWEEPS.md's measurements).
DEFAULT_BATCH_SIZE = 64

Design = Dict[str, Any]


def _designs(grid: Union[Mapping[str, Sequence[Any]], Sequence[Mapping[str, Any]]]) -> List[Design]:
    """A grid {"key.path": [values…]} as its Cartesian product, in order;
    or a list of designs as given."""
    if isinstance(grid, Mapping):
        keys = list(grid)
        return [dict(zip(keys, values)) for values in itertools.product(*(list(grid[key]) for key in keys))]
    return [dict(design) for design in grid]


def _rows(vehicle, designs: List[Design], cycles: List[Any], how, threads: Optional[int]) -> List[Dict[str, Any]]:
    """Each design over each cycle, design by design: its summary and
    ``error`` (None, or why that run failed), as ``run(vehicle.with_values(
    design), cycle, …)`` gives them. The runs go to the library's own sweep
    in one call, with the GIL released, on ``threads`` threads (one per CPU
    without): each design's vehicle is built once for all of its cycles."""
    from . import _native, _require_finite

    mode, model, fixed_step_s = how
    refused: Dict[int, str] = {}
    texts = []
    for index, design in enumerate(designs):
        try:  # as Vehicle.with_values checks and sends a design
            for path, value in design.items():
                _require_finite(path, value)
            texts.append(json.dumps(design))
        except Exception as error:  # a bad design fills its rows' error column
            refused[index] = f"{type(error).__name__}: {error}"
    runs = iter(
        _native.sweep_rows(
            vehicle._native, "[" + ",".join(texts) + "]", [cycle._native for cycle in cycles],
            mode, model, fixed_step_s, threads,
        )
    )
    rows = []
    for index in range(len(designs)):
        for _ in cycles:
            if index in refused:
                rows.append({"error": refused[index]})
                continue
            summary, error = next(runs)
            rows.append({**summary, "error": None} if error is None else {"error": error})
    return rows


def _run_batch(vehicle, cycles: List[Any], batch: List[Design], how) -> List[Dict[str, Any]]:
    # One thread: a Dask worker's threads are its parallelism.
    return _rows(vehicle, batch, cycles, how, threads=1)


def sweep(
    vehicle,
    grid: Union[Mapping[str, Sequence[Any]], Sequence[Mapping[str, Any]]],
    cycles,
    *,
    client=None,
    mode: str = "backward",
    model: str = "ers",
    fixed_step_s: Optional[float] = None,
    batch_size: int = DEFAULT_BATCH_SIZE,
    threads: Optional[int] = None,
):
    """Runs ``vehicle`` changed by each design of ``grid`` over each of
    ``cycles`` and returns a pandas DataFrame: one row per (design, cycle),
    with ``design`` (its index), ``cycle``, the swept key paths, the summary
    metrics and ``error`` (None, or why that run failed; the sweep goes on).

    ``grid`` is ``{"battery.capacity_ah": [30, 35, 40], …}`` (the Cartesian
    product) or a list of designs. With a ``dask.distributed.Client`` the
    runs go to its workers in tasks of about ``batch_size`` runs (whole
    designs, each over every cycle); without one they run here, in the
    library's own sweep with the GIL released, on ``threads`` threads
    (default: one per CPU). The rows and their values are the same either
    way, in the same order. ``mode``, ``model`` and ``fixed_step_s`` are
    :func:`phevsim.run`'s, for every run.
    """
    import pandas

    from . import Cycle

    if isinstance(cycles, (Cycle, str)):
        cycles = [cycles]
    cycles = [Cycle.builtin(cycle) if isinstance(cycle, str) else cycle for cycle in cycles]
    by_name = {cycle.name: cycle for cycle in cycles}
    if len(by_name) != len(cycles):
        raise ValueError("cycles: two cycles share a name")
    designs = _designs(grid)
    if batch_size < 1:
        raise ValueError(f"batch_size = {batch_size}: must be >= 1")
    how = (mode, model, fixed_step_s)
    if client is None:
        results = _rows(vehicle, designs, cycles, how, threads or None)
    else:
        # Whole designs per task, about batch_size runs: a design's vehicle is
        # built once for all of its cycles.
        per_batch = max(1, batch_size // max(1, len(cycles)))
        batches = [designs[start : start + per_batch] for start in range(0, len(designs), per_batch)]
        # The vehicle and the cycles go to every worker once, not with each batch.
        # Unique keys (hash=False): a key shared with an earlier sweep could be
        # released by that sweep's clean-up while this one needs it.
        vehicle_future = client.scatter(vehicle, broadcast=True, hash=False)
        cycles_future = client.scatter(cycles, broadcast=True, hash=False)
        futures = client.map(
            _run_batch, [vehicle_future] * len(batches), [cycles_future] * len(batches), batches,
            [how] * len(batches), pure=False,
        )
        results = [result for batch_results in client.gather(futures) for result in batch_results]
    tasks = [(index, design, cycle.name) for index, design in enumerate(designs) for cycle in cycles]
    rows = []
    for (index, design, name), result in zip(tasks, results):
        rows.append({"design": index, "cycle": name, **design, **result})
    frame = pandas.DataFrame(rows)
    columns = ["design", "cycle", *dict.fromkeys(key for design in designs for key in design)]
    rest = [column for column in frame.columns if column not in columns and column != "error"]
    return frame[[*columns, *rest, "error"]]
