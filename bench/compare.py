#!/usr/bin/env python3
"""Runs touchtrack_bench pinned to one core and prints each of our benchmarks beside the
peers measured in the same run, as medians and ratios (peer time / our time).

    bench/compare.py [build/release/bench/touchtrack_bench] [extra benchmark flags...]

With --baseline OTHER_BINARY, compares two builds instead (say, before and after a change):
the two binaries run alternately, --rounds times each, so that load from other work on the
machine falls on both alike, and each benchmark's median is printed per binary as the
median over the rounds with the spread (lowest and highest round), wall time and CPU time:

    bench/compare.py --baseline build/before/bench/touchtrack_bench --rounds 5 \\
        build/release/bench/touchtrack_bench --benchmark_filter=Simulate
"""
import argparse
import json
import statistics
import subprocess
import sys

# Our benchmark -> the peers doing the same work on the same input.
PAIRS = {
    "BM_UnprojectNoNormals": ["BM_PeerOpenCvDepthTo3d"],
    "BM_Unproject": ["BM_PeerOpenCvDepthTo3dAndNormals"],
    # touchtrack_peer_bench (-DTOUCHTRACK_PEERS=ON), times per-scene medians (this script
    # reads a benchmark's median aggregate with --benchmark_repetitions, else its single run;
    # each peer's time_ratio counter prints the same ratio).
    **{f"BM_PeerDetectOurs_{o}/iterations:1/manual_time": [f"BM_PeerDetect{p}_{o}/iterations:1/manual_time"
                                                           for p in ("Ppf", "Open3dFpfh", "PclObjRec")]
       for o in ("Mug", "Duck")},
}


def run(binary: str, flags: list[str]) -> dict[str, tuple[float, float]]:
    """Benchmark name -> (median real time, median CPU time) in the benchmark's unit (ms)."""
    command = ["taskset", "-c", "1", binary, "--benchmark_format=json", *flags]
    report = json.loads(subprocess.run(command, check=True, capture_output=True, text=True).stdout)
    medians = {}
    runs: dict[str, list[tuple[float, float]]] = {}  # without repetitions, each run's own time
    for entry in report["benchmarks"]:
        name = entry["run_name"].removesuffix("/repeats:" + str(entry.get("repetitions", "")))
        if entry.get("aggregate_name") == "median":
            medians[name] = (entry["real_time"], entry["cpu_time"])
        elif entry.get("run_type", "iteration") == "iteration":
            runs.setdefault(name, []).append((entry["real_time"], entry["cpu_time"]))
    for name, times in runs.items():
        if name not in medians:
            medians[name] = (statistics.median(t[0] for t in times), statistics.median(t[1] for t in times))
    return medians


def compare_builds(baseline: str, binary: str, rounds: int, flags: list[str]) -> int:
    results: dict[str, dict[str, list[tuple[float, float]]]] = {baseline: {}, binary: {}}
    for _ in range(rounds):
        for which in (baseline, binary):
            for name, times in run(which, flags).items():
                results[which].setdefault(name, []).append(times)
    names = sorted(set(results[baseline]) | set(results[binary]))
    print(f"{'benchmark':34} {'':6} {'wall ms: median [lo, hi]':>28} {'cpu ms: median [lo, hi]':>28}")
    for name in names:
        for label, which in (("before", baseline), ("after", binary)):
            rows = results[which].get(name)
            if not rows:
                continue
            wall = [r[0] for r in rows]
            cpu = [r[1] for r in rows]
            print(f"{name:34} {label:6} {statistics.median(wall):10.3f} [{min(wall):6.3f}, {max(wall):6.3f}]"
                  f" {statistics.median(cpu):10.3f} [{min(cpu):6.3f}, {max(cpu):6.3f}]")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(add_help=True)
    parser.add_argument("--baseline", help="another touchtrack_bench to compare with, run alternately")
    parser.add_argument("--rounds", type=int, default=5, help="alternating runs of each binary (with --baseline)")
    args, rest = parser.parse_known_args()
    binary = "build/release/bench/touchtrack_bench"
    if rest and not rest[0].startswith("-"):
        binary = rest.pop(0)
    if args.baseline:
        return compare_builds(args.baseline, binary, args.rounds, rest)

    medians = {name: times[0] for name, times in run(binary, rest).items()}
    print(f"{'benchmark':40} {'median ms':>10}")
    for name, time_ms in medians.items():
        print(f"{name:40} {time_ms:10.3f}")
    print()
    for ours, peers in PAIRS.items():
        for peer in peers:
            if ours in medians and peer in medians:
                print(f"{peer} / {ours} = {medians[peer] / medians[ours]:.1f}x")
            elif ours in medians:
                print(f"{peer}: not built (its library is not installed)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
