#!/usr/bin/env python3
"""Side-by-side with FASTSim: FASTSim 3.1's conventional Pacifica and its
hybrid over UDDS, and `phevsim bench`, in one invocation; prints the ratios.

    python3 benches/peers/fastsim.py [--runs 30] [--rounds 11] [--venv DIR]

It installs fastsim==3.1.0 into a virtual environment of its own (default
`target/peers/fastsim-venv`, outside the source tree), and runs phevsim's
release binary through `cargo run --release` from the repository root.
The two are timed in turn, round by round: each round times FASTSim's runs
(--runs of each), then `phevsim bench --only backward` (as many), and takes
the ratio of their medians. A spell when the machine's neighbours are busy
moves one round's ratio, not the median over the rounds, which is what is
reported beside each round's, with the fastest run of each against the
other's (a busy neighbour only ever adds time).
RUST_BACKTRACE is set to 0 for FASTSim: at 1 it slows FASTSim 5-8x.
FASTSim 3.1 ships no plug-in hybrid; its hybrid is the 2016 Prius Two.
Not run by CI (it needs the package registry). docs/PERFORMANCE.md has the
numbers of the last run.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# Runs inside the FASTSim environment, one round for each line read: the
# median and minimum of N runs of each vehicle, ms, as one JSON line.
TIMER = r"""
import json, statistics, sys, time, warnings
warnings.simplefilter("ignore")
import fastsim as fsim
cycle = fsim.Cycle.from_resource("udds.csv")
vehicles = [("conventional", "2026_Chrysler_Pacifica_Select.yaml"), ("hybrid", "2016_TOYOTA_Prius_Two.yaml")]
loaded = {label: (name, fsim.Vehicle.from_resource(name)) for label, name in vehicles}
def once(vehicle):
    drive = fsim.SimDrive(vehicle, cycle)
    (drive.run if hasattr(drive, "run") else drive.walk)()
for name, vehicle in loaded.values():
    for _ in range(5):
        once(vehicle)
for line in sys.stdin:
    runs = int(line)
    out = {}
    for label, (name, vehicle) in loaded.items():
        seconds = []
        for _ in range(runs):
            start = time.perf_counter()
            once(vehicle)
            seconds.append(time.perf_counter() - start)
        # The median as `phevsim bench` takes it: of the middle two, their mean.
        out[label] = {"vehicle": name, "median_s": statistics.median(seconds), "min_s": min(seconds)}
    print(json.dumps(out), flush=True)
"""


def fastsim_python(environment: Path) -> Path:
    python = environment / "bin" / "python"
    if not python.exists():
        venv.create(environment, with_pip=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", "fastsim==3.1.0"], check=True)
    return python


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=30, help="timed runs of each, each round")
    parser.add_argument("--rounds", type=int, default=11, help="rounds, FASTSim then phevsim in each")
    parser.add_argument("--venv", type=Path, default=ROOT / "target" / "peers" / "fastsim-venv")
    arguments = parser.parse_args()
    if arguments.runs < 1 or arguments.rounds < 1:
        parser.error("--runs and --rounds must be at least 1")
    python = fastsim_python(arguments.venv)
    environment = {**os.environ, "RUST_BACKTRACE": "0"}
    bench = ["cargo", "run", "--release", "-q", "-p", "phevsim-cli", "--", "bench", "--only", "backward"]
    bench += ["--runs", str(arguments.runs), "--format", "json"]
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "phevsim-cli"], check=True, cwd=ROOT)
    pairs = [
        ("conventional", "backward-udds-pacifica-stock"),
        ("hybrid", "backward-udds-pacifica-phev-blend"),
    ]
    rounds = []
    with subprocess.Popen(
        [str(python), "-c", TIMER], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=environment
    ) as peer_process:
        for _ in range(arguments.rounds):
            peer_process.stdin.write(f"{arguments.runs}\n")
            peer_process.stdin.flush()
            peer = json.loads(peer_process.stdout.readline())
            ours = json.loads(subprocess.run(bench, check=True, capture_output=True, text=True, cwd=ROOT).stdout)
            by_name = {row["name"]: row for row in ours}
            rounds.append({label: (peer[label], by_name[name]) for label, name in pairs})
        peer_process.stdin.close()
    print(f"{arguments.rounds} rounds of {arguments.runs} runs each; FASTSim's median / phevsim's median, ms")
    print(f"{'round':>5}  " + "  ".join(f"{label + ' (FASTSim / phevsim = ratio)':>44}" for label, _ in pairs))
    for index, timings in enumerate(rounds, start=1):
        cells = []
        for label, _ in pairs:
            theirs, mine = timings[label]
            ratio = theirs["median_s"] / mine["median_s"]
            cells.append(f"{theirs['median_s'] * 1e3:12.3f} / {mine['median_s'] * 1e3:8.3f} = {ratio:7.2f}x")
        print(f"{index:>5}  " + "  ".join(f"{cell:>44}" for cell in cells))
    for label, _ in pairs:
        ratios = [timings[label][0]["median_s"] / timings[label][1]["median_s"] for timings in rounds]
        # Neighbours only ever add time: the fastest runs are the least disturbed.
        fastest = [min(timings[label][side]["min_s"] for timings in rounds) for side in (0, 1)]
        print(
            f"{label}, backward UDDS: median ratio over the rounds {statistics.median(ratios):.2f}x "
            f"(rounds {min(ratios):.2f}x to {max(ratios):.2f}x); fastest run against fastest "
            f"{fastest[0] * 1e3:.3f} / {fastest[1] * 1e3:.3f} ms = {fastest[0] / fastest[1]:.2f}x"
        )
    print(f"(FASTSim's hybrid: {rounds[0]['hybrid'][0]['vehicle']}; phevsim's: pacifica-phev in blend mode)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
