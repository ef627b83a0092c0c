"""Design sweeps: one run per design and cycle, locally on threads or on a
Dask cluster, gathered into one pandas DataFrame in a fixed order."""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

# Runs per Dask task. A backward UDDS run takes about 1 ms and a Dask task
# costs about 1 ms of scheduler time, so batches of 64 keep that overhead
# near 2 % for backward runs (docs/SWEEPS.md gives the measurement).
DEFAULT_BATCH_SIZE = 64

Design = Dict[str, Any]


def _designs(grid: Union[Mapping[str, Sequence[Any]], Sequence[Mapping[str, Any]]]) -> List[Design]:
    """A grid {"key.path": [values…]} as its Cartesian product, in order;
    or a list of designs as given."""
    if isinstance(grid, Mapping):
        keys = list(grid)
        return [dict(zip(keys, values)) for values in itertools.product(*(list(grid[key]) for key in keys))]
    return [dict(design) for design in grid]


def _run_one(vehicle, design: Design, cycle, how: Tuple[str, str, Optional[float]]) -> Dict[str, Any]:
    from . import run

    mode, model, fixed_step_s = how
    try:
        summary = run(vehicle.with_values(design), cycle, mode=mode, model=model, fixed_step_s=fixed_step_s).summary
        return {**summary, "error": None}
    except Exception as error:  # a bad design fills its row's error column
        return {"error": f"{type(error).__name__}: {error}"}


def _run_batch(vehicle, cycles: Dict[str, Any], batch: List[Tuple[int, Design, str]], how):
    return [(index, _run_one(vehicle, design, cycles[name], how)) for index, design, name in batch]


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
    runs go to its workers in batches of ``batch_size``; without one they
    run here on ``threads`` threads (default: one per CPU). The rows and
    their values are the same either way, in the same order. ``mode``,
    ``model`` and ``fixed_step_s`` are :func:`phevsim.run`'s, for every run.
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
    tasks = [(index, design, cycle.name) for index, design in enumerate(designs) for cycle in cycles]
    if batch_size < 1:
        raise ValueError(f"batch_size = {batch_size}: must be >= 1")
    how = (mode, model, fixed_step_s)
    if client is None:
        with ThreadPoolExecutor(max_workers=threads or os.cpu_count() or 1) as pool:
            results = list(pool.map(lambda task: _run_one(vehicle, task[1], by_name[task[2]], how), tasks))
    else:
        batches = [tasks[start : start + batch_size] for start in range(0, len(tasks), batch_size)]
        # The vehicle and the cycles go to every worker once, not with each batch.
        # Unique keys (hash=False): a key shared with an earlier sweep could be
        # released by that sweep's clean-up while this one needs it.
        vehicle_future = client.scatter(vehicle, broadcast=True, hash=False)
        cycles_future = client.scatter(by_name, broadcast=True, hash=False)
        futures = client.map(
            _run_batch, [vehicle_future] * len(batches), [cycles_future] * len(batches), batches,
            [how] * len(batches), pure=False,
        )
        results = [None] * len(tasks)
        for number, batch_results in enumerate(client.gather(futures)):
            for offset, (_, result) in enumerate(batch_results):
                results[number * batch_size + offset] = result
    rows = []
    for (index, design, name), result in zip(tasks, results):
        rows.append({"design": index, "cycle": name, **design, **result})
    frame = pandas.DataFrame(rows)
    columns = ["design", "cycle", *dict.fromkeys(key for design in designs for key in design)]
    rest = [column for column in frame.columns if column not in columns and column != "error"]
    return frame[[*columns, *rest, "error"]]
