"""Sweep the battery's capacity against the ultracapacitor's capacitance
for pacifica-phev on UDDS and US06, and plot the fuel, the final battery
SOC and the peak battery current, as PNG files.

    pip install "./crates/phevsim-py[dask]" matplotlib
    python examples/sweep_battery_ultracapacitor.py [OUT_DIR]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import phevsim  # noqa: E402

CAPACITIES_AH = [20, 25, 30, 35, 40, 45]
CAPACITANCES_F = [20, 40, 60, 80, 100]


def peak_battery_current_a(vehicle, design, cycle):
    history = phevsim.run(vehicle.with_values(design), phevsim.Cycle.builtin(cycle)).history
    return float(abs(history["battery_current_a"]).max())


def main(out_dir: pathlib.Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    vehicle = phevsim.Vehicle.builtin("pacifica-phev")
    grid = {"battery.capacity_ah": CAPACITIES_AH, "ultracapacitor.capacitance_f": CAPACITANCES_F}
    frame = phevsim.sweep(vehicle, grid, ["udds", "us06"])
    frame["peak_battery_current_a"] = [
        peak_battery_current_a(vehicle, {key: row[key] for key in grid}, row["cycle"]) for _, row in frame.iterrows()
    ]
    for metric, label in [
        ("fuel_used_kg", "fuel used (kg)"),
        ("final_battery_soc", "final battery SOC (-)"),
        ("peak_battery_current_a", "peak battery current (A)"),
    ]:
        figure, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
        for axis, cycle in zip(axes, ["udds", "us06"]):
            rows = frame[frame["cycle"] == cycle]
            for farad in CAPACITANCES_F:
                line = rows[rows["ultracapacitor.capacitance_f"] == farad]
                axis.plot(line["battery.capacity_ah"], line[metric], marker="o", label=f"{farad} F")
            axis.set_title(f"pacifica-phev, {cycle.upper()}")
            axis.set_xlabel("battery capacity (Ah)")
            axis.grid(True)
        axes[0].set_ylabel(label)
        axes[0].set_ylim(bottom=min(0.0, float(frame[metric].min())))
        axes[1].legend(title="ultracapacitor")
        figure.tight_layout()
        figure.savefig(out_dir / f"{metric}.png", dpi=120)
        plt.close(figure)
        print(f"wrote {out_dir / (metric + '.png')}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/sweep"))
