#!/usr/bin/env python3
"""Runs touchtrack_bench pinned to one core and prints each of our benchmarks beside the
peers measured in the same run, as medians and ratios (peer time / our time).

    bench/compare.py [build/release/bench/touchtrack_bench] [extra benchmark flags...]
"""
import json
import subprocess
import sys

# Our benchmark -> the peers doing the same work on the same input.
PAIRS = {
    "BM_UnprojectNoNormals": ["BM_PeerOpenCvDepthTo3d"],
    "BM_Unproject": ["BM_PeerOpenCvDepthTo3dAndNormals"],
}


def main() -> int:
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/release/bench/touchtrack_bench"
    command = ["taskset", "-c", "1", binary, "--benchmark_format=json", *sys.argv[2:]]
    report = json.loads(subprocess.run(command, check=True, capture_output=True, text=True).stdout)
    medians = {}
    for entry in report["benchmarks"]:
        if entry.get("aggregate_name") == "median":
            medians[entry["run_name"].split("/")[0]] = entry["real_time"]  # milliseconds (Unit set per benchmark)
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
