#!/usr/bin/env python3
"""Side-by-side with FASTSim: FASTSim 3.1's conventional Pacifica and its
hybrid over UDDS, and `phevsim bench`, in one invocation; prints the ratios.

    python3 benches/peers/fastsim.py [--runs 30] [--venv DIR]

It installs fastsim==3.1.0 into a virtual environment of its own (default
`target/peers/fastsim-venv`, outside the source tree), and runs phevsim's
release binary through `cargo run --release` from the repository root.
RUST_BACKTRACE is set to 0 for FASTSim: at 1 it slows FASTSim 5-8x.
FASTSim 3.1 ships no plug-in hybrid; its hybrid is the 2016 Prius Two.
Not run by CI (it needs the package registry). docs/PERFORMANCE.md has the
numbers of the last run.
"""

import argparse
import json
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# Run inside the FASTSim environment: median and minimum of N runs, ms.
TIMER = r"""
import json, sys, time, warnings
warnings.simplefilter("ignore")
import fastsim as fsim
runs = int(sys.argv[1])
cycle = fsim.Cycle.from_resource("udds.csv")
out = {}
for label, name in [("conventional", "2026_Chrysler_Pacifica_Select.yaml"), ("hybrid", "2016_TOYOTA_Prius_Two.yaml")]:
    vehicle = fsim.Vehicle.from_resource(name)
    def once():
        drive = fsim.SimDrive(vehicle, cycle)
        (drive.run if hasattr(drive, "run") else drive.walk)()
    for _ in range(5):
        once()
    seconds = []
    for _ in range(runs):
        start = time.perf_counter()
        once()
        seconds.append(time.perf_counter() - start)
    seconds.sort()
    out[label] = {"vehicle": name, "median_s": seconds[len(seconds) // 2], "min_s": seconds[0]}
print(json.dumps(out))
"""


def fastsim_python(environment: Path) -> Path:
    python = environment / "bin" / "python"
    if not python.exists():
        venv.create(environment, with_pip=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", "fastsim==3.1.0"], check=True)
    return python


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=30)
    parser.add_argument("--venv", type=Path, default=ROOT / "target" / "peers" / "fastsim-venv")
    arguments = parser.parse_args()
    python = fastsim_python(arguments.venv)
    environment = {**os.environ, "RUST_BACKTRACE": "0"}
    peer = json.loads(
        subprocess.run([str(python), "-c", TIMER, str(arguments.runs)], check=True, capture_output=True, text=True, env=environment).stdout
    )
    ours = json.loads(
        subprocess.run(
            ["cargo", "run", "--release", "-q", "-p", "phevsim-cli", "--", "bench", "--runs", str(arguments.runs), "--format", "json"],
            check=True, capture_output=True, text=True, cwd=ROOT,
        ).stdout
    )
    by_name = {row["name"]: row for row in ours}
    pairs = [
        ("conventional, backward UDDS", peer["conventional"], by_name["backward-udds-pacifica-stock"]),
        ("hybrid, backward UDDS", peer["hybrid"], by_name["backward-udds-pacifica-phev-blend"]),
    ]
    print(f"{'':32} {'FASTSim median':>15} {'phevsim median':>15} {'FASTSim/phevsim':>16}")
    for label, theirs, mine in pairs:
        ratio = theirs["median_s"] / mine["median_s"]
        print(f"{label:32} {theirs['median_s'] * 1e3:12.3f} ms {mine['median_s'] * 1e3:12.3f} ms {ratio:15.2f}x")
    print(f"(FASTSim's hybrid: {peer['hybrid']['vehicle']}; phevsim's: pacifica-phev in blend mode)")
    for row in ours:
        print(f"phevsim {row['name']}: median {row['median_s'] * 1e3:.3f} ms, {row['realtime_factor']:.0f}x real time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
