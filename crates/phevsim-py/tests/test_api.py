"""The Python API: round trips, agreement with the CLI, errors, threads and
a Dask sweep."""

import json
import os
import pathlib
import pickle
import shutil
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import phevsim

ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_a_spec_round_trips_through_dict_and_pickle():
    vehicle = phevsim.Vehicle.builtin("pacifica-phev")
    spec = vehicle.to_dict()
    assert spec["chassis"]["mass_kg"] == 2299.0
    again = pickle.loads(pickle.dumps(vehicle))
    assert again.to_dict() == spec
    changed = vehicle.with_values({"chassis.mass_kg": 2100, "battery.capacity_ah": 40})
    assert changed.to_dict()["chassis"]["mass_kg"] == 2100
    assert changed.to_dict()["battery"]["capacity_ah"] == 40
    assert vehicle.to_dict() == spec, "with_values returns a copy"


def test_the_module_examples_hold():
    # Regression: the module's example gave 0.0 kg of fuel for the hybrid
    # over UDDS, which burns 0.08 kg in blend mode.
    import doctest

    failures, tried = doctest.testmod(phevsim)
    assert tried > 0 and failures == 0


def test_cycles_from_names_files_and_arrays():
    udds = phevsim.Cycle.builtin("udds")
    assert len(udds) == 1370 and udds.duration_s == 1369.0
    time_s = np.arange(0.0, 61.0)
    cycle = phevsim.Cycle.from_arrays(time_s, np.minimum(0.5 * time_s, 15.0), name="ramp")
    assert cycle.name == "ramp" and len(cycle) == 61
    again = pickle.loads(pickle.dumps(cycle))
    assert again.duration_s == 60.0
    result = phevsim.run(phevsim.Vehicle.builtin("pacifica-stock"), cycle, mode="forward", model="longitudinal")
    assert result.summary["fuel_used_kg"] > 0
    assert result.history["time_s"][0] == 0.0 and result.history["time_s"].dtype == np.float64
    adaptive = phevsim.run(phevsim.Vehicle.builtin("pacifica-stock"), cycle, mode="forward")
    fixed = phevsim.run(phevsim.Vehicle.builtin("pacifica-stock"), cycle, mode="forward", fixed_step_s=0.01)
    assert fixed.summary["fuel_used_kg"] != adaptive.summary["fuel_used_kg"], "another integrator"
    assert fixed.summary["fuel_used_kg"] == pytest.approx(adaptive.summary["fuel_used_kg"], rel=0.005)
    with pytest.raises(phevsim.InputError, match="fixed_step_s = 0"):
        phevsim.run(phevsim.Vehicle.builtin("pacifica-stock"), cycle, mode="forward", fixed_step_s=0.0)
    with pytest.raises(phevsim.InputError, match="a backward run has no integrator"):
        phevsim.run(phevsim.Vehicle.builtin("pacifica-stock"), cycle, fixed_step_s=0.01)
    with pytest.raises(phevsim.InputError, match="fixed_step_s = 0.5: must be at most the vehicle's control period"):
        phevsim.run(phevsim.Vehicle.builtin("pacifica-stock"), cycle, mode="forward", fixed_step_s=0.5)


def test_a_run_gives_its_summary_history_and_frame():
    phev, udds = phevsim.Vehicle.builtin("pacifica-phev"), phevsim.Cycle.builtin("udds")
    result = phevsim.run(phev, udds, strategy="ev")
    assert result.summary["fuel_used_kg"] == 0.0
    assert 100 < result.summary["electricity_wh_per_km"] < 250
    blend = phevsim.run(phev, udds).summary
    assert blend["fuel_used_kg"] > 0.0 and blend["engine_on_time_s"] > 0.0
    history = result.history
    assert list(history)[0] == "time_s" and len(history["battery_soc"]) == len(history["time_s"])
    frame = result.to_pandas()
    assert frame.shape == (len(history["time_s"]), len(history))


def test_a_rust_panic_is_a_python_exception_not_an_abort():
    from phevsim import _native

    with pytest.raises(BaseException, match="a deliberate panic") as caught:
        _native._panic_for_tests()
    assert type(caught.value).__name__ == "PanicException"
    # The interpreter goes on: a run after it still works.
    assert phevsim.run(phevsim.Vehicle.builtin("pacifica-stock"), phevsim.Cycle.builtin("udds")).summary["fuel_used_kg"] > 0


def test_errors_map_to_their_exception_types(tmp_path):
    with pytest.raises(phevsim.InputError, match="unknown vehicle"):
        phevsim.Vehicle.builtin("no-such-car")
    assert issubclass(phevsim.InputError, ValueError)
    with pytest.raises(ValueError, match="chassis.mass_kg = -1"):
        phevsim.Vehicle.builtin("pacifica-stock").with_values({"chassis.mass_kg": -1})
    with pytest.raises(phevsim.InputError, match="no key `mass_lb`"):
        phevsim.Vehicle.builtin("pacifica-stock").with_values({"chassis.mass_lb": 3})
    # Regression: NaN reached the native side as a token JSON lacks
    # ("values: expected value at line 1 column 21"), naming no key.
    with pytest.raises(phevsim.InputError, match=r"chassis.mass_kg = nan: must be a finite number"):
        phevsim.Vehicle.builtin("pacifica-stock").with_values({"chassis.mass_kg": float("nan")})
    with pytest.raises(phevsim.InputError, match=r"chassis.mass_kg = \"heavy\": invalid type: string"):
        phevsim.Vehicle.builtin("pacifica-stock").with_values({"chassis.mass_kg": "heavy"})
    with pytest.raises(phevsim.InputError, match="is negative"):
        phevsim.Cycle.from_arrays([0.0, 1.0], [0.0, -1.0])
    with pytest.raises(phevsim.InputError, match="mode"):
        phevsim.run(phevsim.Vehicle.builtin("pacifica-stock"), phevsim.Cycle.builtin("udds"), mode="sideways")
    stiff = (ROOT / "scenarios/checks/coast-down-ers.toml").read_text() + "\n[solver]\nmethod = \"dormand-prince45\"\nmax_steps = 10\n"
    path = tmp_path / "stiff.toml"
    path.write_text(stiff)
    with pytest.raises(phevsim.SolverError, match="max_steps = 10"):
        phevsim.run_scenario(path)


def cli():
    for candidate in (os.environ.get("PHEVSIM_CLI"), ROOT / "target/release/phevsim", shutil.which("phevsim")):
        if candidate and pathlib.Path(candidate).is_file():
            return str(candidate)
    return None


@pytest.mark.skipif(cli() is None, reason="the phevsim command is not built (cargo build --release)")
def test_results_equal_the_cli_to_the_last_bit(tmp_path):
    scenario = ROOT / "scenarios/thesis/table-7.1-udds.toml"
    out = tmp_path / "cli"
    subprocess.run([cli(), "run", str(scenario), "--out", str(out)], check=True, capture_output=True)
    from_cli = json.loads((out / "summary.json").read_text())["validation"]
    from_python = phevsim.run_scenario(scenario)
    assert [(row["quantity"], row["phevsim"]) for row in from_python] == [
        (row["quantity"], row["phevsim"]) for row in from_cli
    ]
    drive = subprocess.run([cli(), "drive", "pacifica-phev", "udds", "--format", "json"], check=True, capture_output=True)
    metrics = json.loads(drive.stdout)["metrics"]
    summary = phevsim.run(phevsim.Vehicle.builtin("pacifica-phev"), phevsim.Cycle.builtin("udds")).summary
    assert summary == metrics


def test_runs_release_the_gil_and_threaded_results_equal_serial_ones():
    vehicle, cycle = phevsim.Vehicle.builtin("pacifica-phev"), phevsim.Cycle.builtin("udds")
    runs = 200
    serial = [phevsim.run(vehicle, cycle).summary for _ in range(runs)]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(lambda _: phevsim.run(vehicle, cycle).summary, range(runs)))
    assert threaded == serial
    # The GIL is released for the run: Python keeps running on this thread
    # while a forward run works on another. Were the GIL held, this loop
    # would stall for the whole run; released, its longest stall is a
    # scheduling hiccup. The scaling itself is measured outside the tests
    # (docs/PERFORMANCE.md): a speed-up asserted here failed on a busy
    # machine (1.30x once in CI, where 1.4x was asked). Regression: a
    # forward UDDS run took 0.198 s in CI on a fast machine, under the 0.2 s
    # that tells a held GIL from a hiccup; 5000 s of cruise take some 0.65 s.
    time_s = np.arange(5001.0)
    cruise = phevsim.Cycle.from_arrays(time_s, 12.0 + 4.0 * np.sin(time_s / 40.0), name="cruise")
    with ThreadPoolExecutor(max_workers=1) as pool:
        start = time.perf_counter()
        running = pool.submit(phevsim.run, vehicle, cruise, mode="forward")
        last, longest_stall_s = start, 0.0
        while not running.done():
            now = time.perf_counter()
            longest_stall_s, last = max(longest_stall_s, now - last), now
        assert running.result().summary["distance_km"] > 50
    run_s = time.perf_counter() - start
    assert run_s > 0.2 and longest_stall_s < 0.5 * run_s, (longest_stall_s, run_s)


def test_a_dask_sweep_equals_the_serial_one_and_records_a_bad_design():
    distributed = pytest.importorskip("dask.distributed")
    vehicle = phevsim.Vehicle.builtin("pacifica-phev")
    grid = [{"battery.capacity_ah": ah, "ultracapacitor.capacitance_f": farad} for ah in (25, 30, 35, 40) for farad in (30, 60, 90)]
    grid.append({"battery.capacity_ah": -5.0, "ultracapacitor.capacitance_f": 60})
    grid.extend({"battery.capacity_ah": 32 + ah, "ultracapacitor.capacitance_f": 45} for ah in range(12))
    cycles = ["udds", "us06"]
    serial = phevsim.sweep(vehicle, grid, cycles, threads=1)
    assert len(grid) >= 25 and len(serial) == 2 * len(grid)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            clustered = phevsim.sweep(vehicle, grid, cycles, client=client, batch_size=8)
    assert clustered.equals(serial), "bit-identical, in the same order"
    bad = serial[serial["battery.capacity_ah"] == -5.0]
    assert len(bad) == 2 and bad["error"].str.contains("battery.capacity_ah = -5").all()
    good = serial[serial["error"].isna()]
    assert len(good) == 2 * (len(grid) - 1) and (good["fuel_used_kg"] >= 0.0).all()
    # Blend mode: US06's hard accelerations start the engine in every design.
    assert (good[good["cycle"] == "us06"]["fuel_used_kg"] > 0.0).all()


def test_a_local_sweep_is_its_runs_alone_on_any_thread_count_and_a_nan_design_keeps_its_rows():
    vehicle = phevsim.Vehicle.builtin("pacifica-phev")
    grid = [{"battery.capacity_ah": ah, "chassis.mass_kg": mass} for ah in (30, 40) for mass in (2200.0, 2400.0)]
    grid.insert(1, {"battery.capacity_ah": float("nan"), "chassis.mass_kg": 2300.0})
    cycles = ["udds", "hwfet"]
    one = phevsim.sweep(vehicle, grid, cycles, threads=1)
    assert one.equals(phevsim.sweep(vehicle, grid, cycles, threads=2)), "the same rows on two threads"
    assert list(one["design"]) == [index for index in range(len(grid)) for _ in cycles]
    assert list(one["cycle"]) == cycles * len(grid)
    bad = one[one["design"] == 1]
    assert bad["error"].str.startswith("InputError: battery.capacity_ah = nan: must be a finite number").all()
    good = one[one["error"].isna()]
    assert len(good) == 2 * (len(grid) - 1)
    # A design's vehicle is built once for both cycles: each row is still,
    # to the bit, its design run alone.
    for _, row in good.iterrows():
        alone = phevsim.run(vehicle.with_values(grid[row["design"]]), phevsim.Cycle.builtin(row["cycle"]))
        for name, value in alone.summary.items():
            assert row[name] == value, (row["design"], row["cycle"], name)


def test_a_forward_sweep_takes_a_fixed_step_and_its_rows_are_the_runs():
    vehicle = phevsim.Vehicle.builtin("pacifica-stock")
    launch = phevsim.Cycle.from_arrays([0.0, 10.0, 30.0, 40.0], [0.0, 10.0, 10.0, 0.0], name="launch")
    grid = {"chassis.mass_kg": [2100.0, 2300.0]}
    frame = phevsim.sweep(vehicle, grid, launch, mode="forward", fixed_step_s=0.01, threads=2)
    for mass, fuel in zip(frame["chassis.mass_kg"], frame["fuel_used_kg"]):
        alone = phevsim.run(vehicle.with_values({"chassis.mass_kg": mass}), launch, mode="forward", fixed_step_s=0.01)
        assert fuel == alone.summary["fuel_used_kg"]
    refused = phevsim.sweep(vehicle, grid, launch, mode="forward", fixed_step_s=0.5, threads=1)
    assert refused["error"].str.contains("fixed_step_s = 0.5: must be at most").all()
