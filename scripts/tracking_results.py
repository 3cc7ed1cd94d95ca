#!/usr/bin/env python3
"""Generates docs/results/tracking.md: the thesis' tracking study (chapter 4) on simulated data.

It simulates the track study (`touchtrack simulate track-study`) for the mug and the duck,
tracks every scene with our tracker and with the thesis' (`touchtrack track --tracker
default|thesis --tum`), scores each in the motion capture's frame through the calibration
pairs (`touchtrack eval --align`), and writes Table 4.2 for both beside the thesis' published
figures, with the error-against-distance plots of the first scene.

    scripts/tracking_results.py [--laps 3] [--orientations 6] [--directions 2] [--work DIR] [--jobs N]

The defaults are the full study (36,768 frames: 12 scenes of 1,532 per object; 46 minutes
on two cores here, most of it the thesis' tracker); --laps 0.5 --orientations 1 --directions 1
gives a quick look. --jobs scenes are tracked at once (default: the cores). After a change to
one tracker, --reuse --trackers default re-runs only ours on the study kept in --work.

For the mug it also reports the rotation error where the handle is in view (the camera's
azimuth about the mug's axis from the handle within 148°; beyond it the cup hides the handle)
and, for every reappearance of the handle (back within 120° after at least 15 frames beyond
150°), the frames until the rotation error is below 10°: the issue's 3° and 15-frame targets.
"""
import argparse
import concurrent.futures
import json
import math
import os
import pathlib
import shutil
import statistics
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parent.parent
BINARY = REPO / "build" / "release" / "apps" / "touchtrack" / "touchtrack"

# The thesis' Table 4.2 (VICON axes, mm): mean |error| ± SD, maximum.
THESIS = {
    "mug": {"X": (16.27, 12.51, 67.71), "Y": (24.04, 15.65, 74.50), "Z": (4.32, 3.06, 21.51)},
    "duck": {"X": (15.22, 13.57, 94.60), "Y": (28.73, 17.70, 125.61), "Z": (4.11, 3.80, 35.02)},
}


def run(*args: str) -> None:
    subprocess.run([str(BINARY), *args], check=True, stdout=subprocess.DEVNULL)


def rotation_of_quaternion(qx: float, qy: float, qz: float, qw: float) -> list:
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    x, y, z, w = qx / n, qy / n, qz / n, qw / n
    return [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
            2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
            2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]


def angle_between_deg(a: list, b: list) -> float:
    """The angle of a^T b, for row-major 3x3 rotations."""
    trace = sum(a[3 * r + c] * b[3 * r + c] for r in range(3) for c in range(3))
    return math.degrees(math.acos(max(-1.0, min(1.0, (trace - 1.0) / 2.0))))


def handle_figures(scene: pathlib.Path, tum: pathlib.Path) -> tuple:
    """Per frame of the scene: the rotation errors (deg) of the frames with the handle in view, and
    the frames from each reappearance of the handle until the error is below 10 degrees."""
    frames = json.loads((scene / "frames.json").read_text())
    truth = json.loads((scene / "scene_gt.json").read_text())
    estimates = {}
    for line in tum.read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        t, _tx, _ty, _tz, qx, qy, qz, qw = (float(v) for v in line.split())
        estimates[round(t, 4)] = rotation_of_quaternion(qx, qy, qz, qw)
    azimuth_deg, error_deg = [], []
    for im_id in sorted(frames, key=int):
        gt = truth[im_id][0]
        r, t = gt["cam_R_m2c"], gt["cam_t_m2c"]
        # The camera in the model frame: -R^T t; its azimuth about z from the handle (+x).
        cx = -(r[0] * t[0] + r[3] * t[1] + r[6] * t[2])
        cy = -(r[1] * t[0] + r[4] * t[1] + r[7] * t[2])
        azimuth_deg.append(math.degrees(math.atan2(cy, cx)))
        estimate = estimates.get(round(frames[im_id]["timestamp_s"], 4))
        error_deg.append(angle_between_deg(estimate, r) if estimate else float("nan"))
    in_view = [e for a, e in zip(azimuth_deg, error_deg) if abs(a) < 148.0 and not math.isnan(e)]
    recoveries, hidden = [], 0
    for i, a in enumerate(azimuth_deg):
        if abs(a) >= 150.0:
            hidden += 1
            continue
        if abs(a) > 120.0 or hidden < 15:
            if abs(a) <= 120.0:
                hidden = 0
            continue
        hidden = 0
        j = i
        while j < len(error_deg) and not error_deg[j] < 10.0:  # NaN (no pose) is not recovered
            j += 1
        recoveries.append(j - i)
    return in_view, recoveries


def main() -> int:
    global BINARY
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--laps", type=float, default=3.0)
    parser.add_argument("--orientations", type=int, default=6)
    parser.add_argument("--directions", type=int, default=2)
    parser.add_argument("--work", type=pathlib.Path, default=REPO / "build" / "tracking-results")
    parser.add_argument("--out", type=pathlib.Path, default=REPO / "docs" / "results" / "tracking.md")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="scenes tracked at once")
    parser.add_argument("--binary", type=pathlib.Path, default=BINARY,
                        help="the touchtrack to run (a copy keeps a long run safe from rebuilds)")
    parser.add_argument("--reuse", action="store_true",
                        help="keep --work: its simulated study (made with the same --laps, --orientations, "
                             "--directions) and the outputs of the trackers not named in --trackers")
    parser.add_argument("--trackers", default="default,thesis",
                        help="the trackers to run (comma-separated); with --reuse the others' outputs are read")
    args = parser.parse_args()
    BINARY = args.binary
    run_trackers = {name for name in args.trackers.split(",") if name}
    if not run_trackers <= {"default", "thesis"}:
        print(f"tracking_results: --trackers {args.trackers}: expected default, thesis or both", file=sys.stderr)
        return 2
    if run_trackers != {"default", "thesis"} and not args.reuse:
        print("tracking_results: --trackers without both needs --reuse (the other's outputs come from --work)",
              file=sys.stderr)
        return 2
    if not BINARY.exists():
        print(f"tracking_results: {BINARY} is missing; run ./setup.sh build first", file=sys.stderr)
        return 1
    if not args.reuse:
        shutil.rmtree(args.work, ignore_errors=True)
    args.work.mkdir(parents=True, exist_ok=True)
    figures = args.out.parent / "figures"
    figures.mkdir(parents=True, exist_ok=True)

    def simulate(obj: str) -> None:
        if args.reuse and (args.work / obj / "test").is_dir():
            return
        run("simulate", "track-study", "-o", str(args.work / obj), "--object", obj,
            "--set", f"sim.track_study.laps={args.laps}",
            "--set", f"sim.track_study.n_orientations={args.orientations}",
            "--set", f"sim.track_study.n_directions={args.directions}")

    def track_and_score(obj: str, scene: pathlib.Path, tracker: str) -> dict:
        tum = args.work / f"{obj}-{scene.name}-{tracker}.txt"
        report = args.work / f"{obj}-{scene.name}-{tracker}.json"
        if tracker not in run_trackers:
            if not report.exists():
                raise SystemExit(f"tracking_results: --reuse: {report} is missing; run {tracker} too (--trackers)")
            return json.loads(report.read_text())
        run("track", "--model", obj, "--input", str(scene), "--tracker", tracker, "--tum", str(tum),
            "--out", str(args.work / f"{obj}-{scene.name}-{tracker}.jsonl"), "--overwrite")  # without --reuse: run again
        eval_args = ["eval", "--estimate", str(tum), "--truth", str(scene / "mocap_groundtruth.txt"),
                     "--align", str(args.work / obj / "calibration_pairs.tsv"), "--model", obj, "--json", str(report)]
        if scene.name == "000001":
            eval_args += ["--plots", str(figures / f"{obj}-{tracker}")]
        run(*eval_args)
        return json.loads(report.read_text())

    objects = ("mug", "duck")
    tasks = {}  # (object, tracker) -> futures, in scene order
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for future in [pool.submit(simulate, obj) for obj in objects]:
            future.result()
        for obj in objects:
            for scene in sorted((args.work / obj / "test").iterdir()):
                for tracker in ("default", "thesis"):
                    tasks.setdefault((obj, tracker), []).append(pool.submit(track_and_score, obj, scene, tracker))
        results = {key: [future.result() for future in futures] for key, futures in tasks.items()}

    lines = ["# Tracking: the thesis' chapter 4 study, simulated", "",
             f"Generated by `scripts/tracking_results.py --laps {args.laps} --orientations {args.orientations} "
             f"--directions {args.directions}`: the track study of `touchtrack simulate track-study` (full Kinect v1 "
             "sensor model), each scene tracked from detection, scored in the motion capture's frame through the 40 "
             "noisy calibration pairs (Horn's method), as the thesis scored its own. Per axis: mean |error| ± SD over "
             "all scenes' frames, maximum, in mm.", ""]
    for obj in ("mug", "duck"):
        lines += [f"## The {obj}", "", "| axis | thesis (Table 4.2) | thesis' tracker, simulated | ours |", "|---|---|---|---|"]
        for axis in ("X", "Y", "Z"):
            key = axis.lower()
            cells = [f"{THESIS[obj][axis][0]:.2f} ± {THESIS[obj][axis][1]:.2f}, max {THESIS[obj][axis][2]:.2f}"]
            for tracker in ("thesis", "default"):
                reports = results[(obj, tracker)]
                means = [r["position"][key]["mean_abs"] for r in reports]
                maxima = [r["position"][key]["max_abs"] for r in reports]
                cells.append(f"{statistics.mean(means):.2f} (scenes' mean), max {max(maxima):.2f}")
            lines.append(f"| {axis} | " + " | ".join(cells) + " |")
        for tracker in ("thesis", "default"):
            reports = results[(obj, tracker)]
            matched = sum(r["n_matched"] for r in reports)
            total = sum(r["n_truth"] for r in reports)
            angle = statistics.mean(r["angle_deg"]["mean_abs"] for r in reports)
            lines.append("")
            lines.append(f"- {'ours' if tracker == 'default' else 'thesis tracker'}: poses in {matched} of {total} frames; "
                         f"rotation error {angle:.1f}° mean (the turn about a symmetry axis counts while unobservable)")
        if obj == "mug":
            lines.append("")
            for tracker in ("thesis", "default"):
                in_view, recoveries = [], []
                for scene in sorted((args.work / obj / "test").iterdir()):
                    seen, back = handle_figures(scene, args.work / f"{obj}-{scene.name}-{tracker}.txt")
                    in_view += seen
                    recoveries += back
                median = f"{statistics.median(in_view):.1f}°" if in_view else "–"
                times = "time" if len(recoveries) == 1 else "times"
                back_text = (f"the handle came back into view {len(recoveries)} {times}, the rotation was within 10° "
                             f"{statistics.median(recoveries):.0f} frames after it (median), {max(recoveries)} at most"
                             if recoveries else "the handle never came back into view")
                lines.append(f"- {'ours' if tracker == 'default' else 'thesis tracker'}: rotation error median "
                             f"{median} in the {len(in_view)} frames with the handle in view; {back_text}")
            lines.append("- target (ours): median ≤ 3° with the handle in view; within 15 frames of its return")
        lines += ["", f"Figures (first scene): `figures/{obj}-default/`, `figures/{obj}-thesis/` "
                      "(position and rotation error against distance and against angular speed).", ""]
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
