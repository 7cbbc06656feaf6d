#!/usr/bin/env python3
"""Paired benchmark runs on a noisy machine.

Runs each named Google Benchmark in turn, round after round, so that every
round measures all of them within a few seconds of each other, and reports
the median rate of each and the median of the per-round ratios to the first.

  bench/paired_runs.py [--rounds N] [--min-time S] BENCHMARK... -- NAME=BINARY ...

A BENCHMARK is the part of a benchmark's name after its binary's prefix, for
example lbs/normals/threads:2. Each binary runs `<prefix>/<BENCHMARK>/real_time`
where the prefix is what NAME=BINARY[:PREFIX] says ("skin" if not given).
Example (docs/benchmarks.md):

  bench/paired_runs.py --rounds 10 lbs/positions/threads:1 lbs/normals/threads:2 -- \
      kinema=build/bench/skinning_bench ozz=/path/ozz_skinning_bench:ozz
"""
import argparse
import json
import statistics
import subprocess
import sys


def rate(binary, name, min_time):
    out = subprocess.run(
        [binary, f"--benchmark_filter=^{name}$", f"--benchmark_min_time={min_time}",
         "--benchmark_repetitions=3", "--benchmark_report_aggregates_only=true",
         "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    # Some programs print their own lines before the JSON.
    runs = [b for b in json.loads(out[out.index("{"):])["benchmarks"] if b.get("aggregate_name") == "median"]
    if len(runs) != 1:
        sys.exit(f"paired_runs: {binary} has no benchmark named {name}")
    return runs[0]["items_per_second"] / 1e6


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rounds", type=int, default=10)
    parser.add_argument("--min-time", type=float, default=0.1)
    parser.add_argument("benchmarks", nargs="+")
    argv = sys.argv[1:]
    if "--" not in argv:
        sys.exit("paired_runs: give the benchmarks, then --, then NAME=BINARY[:PREFIX] ...")
    cut = argv.index("--")
    args = parser.parse_args(argv[:cut])
    benchmarks, programs = args.benchmarks, argv[cut + 1:]
    binaries = []
    for program in programs:
        name, _, rest = program.partition("=")
        binary, _, prefix = rest.partition(":")
        if not name or not binary:
            sys.exit(f"paired_runs: '{program}' is not NAME=BINARY[:PREFIX]")
        binaries.append((name, binary, prefix or "skin"))

    with open("/proc/loadavg") as f:
        print(f"load average before: {' '.join(f.read().split()[:3])}")
    for benchmark in benchmarks:
        rates = {name: [] for name, _, _ in binaries}
        for _ in range(args.rounds):
            for name, binary, prefix in binaries:
                rates[name].append(rate(binary, f"{prefix}/{benchmark}/real_time", args.min_time))
        first = binaries[0][0]
        print(f"\n{benchmark}  ({args.rounds} rounds; M vertices/s, median [min, max]; ratio = {first} / other, per round)")
        for name, _, _ in binaries:
            r = rates[name]
            line = f"  {name:>12}: {statistics.median(r):7.1f} [{min(r):.1f}, {max(r):.1f}]"
            if name != first:
                ratios = [a / b for a, b in zip(rates[first], r)]
                line += f"   ratio {statistics.median(ratios):.2f} [{min(ratios):.2f}, {max(ratios):.2f}]"
            print(line)
    with open("/proc/loadavg") as f:
        print(f"\nload average after: {' '.join(f.read().split()[:3])}")


if __name__ == "__main__":
    main()
