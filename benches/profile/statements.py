#!/usr/bin/env python3
"""Where one run's instructions go, statement by statement of a loop.

    python3 benches/profile/statements.py [--run backward-blend]
        [--source crates/phevsim/src/sim/backward/hybrid.rs] [--top 25]
        [--inside LINE]

Runs `target/release/examples/profile_runs RUN N` under callgrind at two
run counts and takes the difference over the runs between them, so that
loading the vehicle and the cycle drops out. Each executed instruction is
charged to the statement of `--source` it was inlined into (the outermost
frame in that file, from `addr2line -i`), so each statement's count holds
everything it calls that the compiler inlined; `--frame innermost`
charges the innermost frame instead, for a loop split over several
functions of one file (the stock car's). `--inside LINE` splits one
statement's count by the innermost line each instruction came from. The
divisions and square roots executed are counted beside the total: each
holds the divider several cycles.

Build the example first, for a processor valgrind decodes (valgrind 3.19
has no AVX-512); the release profile keeps the line tables read here:
    RUSTFLAGS="-C target-cpu=x86-64-v3" cargo build --release -p phevsim --example profile_runs
Needs valgrind, and addr2line and objdump (binutils). Counts repeat
exactly for the same binary and arguments; times are not measured.
"""

import argparse
import collections
import os
import re
import shutil
import subprocess
import sys
import tempfile

REPOSITORY = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def callgrind_counts(binary, run, runs):
    """Instructions executed at each address of `binary`'s own object."""
    with tempfile.TemporaryDirectory() as folder:
        output = os.path.join(folder, "callgrind.out")
        subprocess.run(
            [
                "valgrind",
                "--tool=callgrind",
                "--dump-instr=yes",
                "--compress-pos=no",
                "--compress-strings=no",
                f"--callgrind-out-file={output}",
                binary,
                run,
                str(runs),
            ],
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        name = os.path.basename(binary)
        counts = collections.Counter()
        in_binary = False
        after_call = False
        with open(output) as lines:
            for line in lines:
                if line.startswith("ob="):
                    in_binary = os.path.basename(line[3:].strip()) == name
                elif line.startswith("calls="):
                    # The next cost line is the call's inclusive cost.
                    after_call = True
                elif line.startswith("0x"):
                    fields = line.split()
                    if after_call:
                        after_call = False
                    elif in_binary and len(fields) >= 3:
                        counts[int(fields[0], 16)] += int(fields[2])
        return counts


def inline_chains(binary, addresses):
    """For each address, its source frames, innermost first."""
    text = "\n".join(hex(address) for address in addresses)
    result = subprocess.run(
        ["addr2line", "-e", binary, "-i", "-a"], input=text, capture_output=True, text=True, check=True
    )
    chains, current = {}, None
    for line in result.stdout.splitlines():
        if line.startswith("0x"):
            current = int(line, 16)
            chains[current] = []
        elif current is not None:
            chains[current].append(line.split(" (discriminator")[0])
    return chains


def mnemonics(binary):
    listing = subprocess.run(
        ["objdump", "-d", "--no-show-raw-insn", binary], capture_output=True, text=True, check=True
    ).stdout
    names = {}
    for line in listing.splitlines():
        match = re.match(r"\s*([0-9a-f]+):\s+(\S+)", line)
        if match:
            names[int(match.group(1), 16)] = match.group(2)
    return names


def short(frame):
    path, _, line = frame.rpartition(":")
    if "/library/" in path:
        path = path.split("/library/", 1)[1]
    elif path.startswith("/"):
        path = os.path.relpath(path, REPOSITORY)
    return f"{path}:{line}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default=os.path.join(REPOSITORY, "target/release/examples/profile_runs"))
    parser.add_argument("--run", default="backward-blend")
    parser.add_argument("--source", default="crates/phevsim/src/sim/backward/hybrid.rs")
    parser.add_argument("--low-runs", type=int, default=10)
    parser.add_argument("--high-runs", type=int, default=30)
    parser.add_argument("--intervals", type=int, default=1369, help="steps a run, to give counts a step (UDDS: 1369)")
    parser.add_argument("--top", type=int, default=25, help="rows of each list (the statements, and --inside's)")
    parser.add_argument("--inside", type=int, help="split this line's statement by the innermost source line")
    parser.add_argument(
        "--frame",
        choices=["outermost", "innermost"],
        default="outermost",
        help="charge to the outermost frame in the source file (a loop's statements) or the innermost (its helpers')",
    )
    arguments = parser.parse_args()
    if arguments.high_runs <= arguments.low_runs:
        sys.exit("--high-runs must be more than --low-runs")
    if not os.path.exists(arguments.binary):
        sys.exit(f"{arguments.binary} does not exist: build the profiling example first (--help)")
    for tool in ("valgrind", "addr2line", "objdump"):
        if shutil.which(tool) is None:
            sys.exit(f"{tool} is not installed")
    low = callgrind_counts(arguments.binary, arguments.run, arguments.low_runs)
    high = callgrind_counts(arguments.binary, arguments.run, arguments.high_runs)
    span = arguments.high_runs - arguments.low_runs
    per_run = {address: (high[address] - low[address]) / span for address in set(low) | set(high)}
    per_run = {address: count for address, count in per_run.items() if count > 0}
    chains = inline_chains(arguments.binary, sorted(per_run))
    names = mnemonics(arguments.binary)
    source = os.path.normpath(arguments.source)
    statements = collections.Counter()
    inside = collections.Counter()
    for address, count in per_run.items():
        frames = chains.get(address, [])
        statement = "(outside the source file)"
        depths = range(len(frames) - 1, -1, -1) if arguments.frame == "outermost" else range(len(frames))
        for depth in depths:
            if source in os.path.normpath(frames[depth]):
                statement = short(frames[depth])
                if arguments.inside is not None and statement.endswith(f":{arguments.inside}"):
                    inside[short(frames[0]) if depth > 0 else "(the statement itself)"] += count
                break
        statements[statement] += count
    total = sum(per_run.values())

    def executed(pattern):
        return sum(count for address, count in per_run.items() if re.fullmatch(pattern, names.get(address, "")))

    divisions = executed(r"v?divs[sd]|v?divp[sd]")
    roots = executed(r"v?sqrt[sp][sd]")
    steps = arguments.intervals
    print(
        f"{arguments.run}: {total:,.0f} instructions a run in the binary's own code (libm's and libc's left out), "
        f"{total / steps:,.1f} a step of {steps}"
    )
    print(f"divisions {divisions / steps:.1f} a step, square roots {roots / steps:.1f} a step")
    source_lines = []
    path = os.path.join(REPOSITORY, arguments.source)
    if os.path.exists(path):
        with open(path) as file:
            source_lines = file.read().splitlines()
    print(f"{'a step':>9} {'share':>6}  statement")
    for statement, count in statements.most_common(arguments.top):
        _, _, number = statement.rpartition(":")
        text = source_lines[int(number) - 1].strip() if number.isdigit() and int(number) <= len(source_lines) else ""
        print(f"{count / steps:9.1f} {100 * count / total:5.1f}%  {statement}  {text[:70]}")
    if arguments.inside is not None:
        print(f"\ninside line {arguments.inside}, by the innermost source line:")
        for line, count in inside.most_common(arguments.top):
            print(f"{count / steps:9.1f}  {line}")


if __name__ == "__main__":
    main()
