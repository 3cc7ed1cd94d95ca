#!/usr/bin/env python3
"""Generates docs/results/touch.md: the thesis' touch study (chapter 5) on simulated data.

It simulates the touch study (`touchtrack simulate touch-study`: the mug with 1, 2, 4 and 6
zones, each participant touching each zone in turn, the full Kinect sensor model), runs
`touchtrack track --zones data/zones/mug_N.json` on every scene with each touch detector
(`--touch default|thesis`) and each pose source (`--tracker truth`: the true pose, so the touch
stage is measured alone; `--tracker default`: found and tracked, end to end), scores each set
with `touchtrack eval-touch` and writes Table 5.1 for all of them beside the thesis' published
figures, with the other figures of issue 6 and the contingency tables as SVG.

    scripts/touch_results.py [--participants 16] [--touches 10] [--hold-s 5] [--work DIR] [--reuse]
                             [--jobs N] [--images]

The study is not written as images: `simulate --truth-only` writes its ground truth (touch_gt.json
and the rest, no PNGs), and each track run reads its scene from the simulator as a recorded
sequence (`track --input sim://touch-study --sim-scene K --sim-unpaced` with the same settings):
the same frames, bit for bit, so the same results as from the images, without the PNG encoding
and decoding that took ~85 % of the time nor the ~400 KB a frame of disk. --images writes the
PNG dataset and tracks it from disk as before. --jobs track processes run at once (each also
simulates ahead on a second thread).

The defaults are the thesis' full study (16 participants, 10 touches of each zone held 5 s:
518,646 frames in 64 scenes, 372 MB of ground truth, each scene tracked 4 times). Measured on
the 2-core machine here, streamed: --participants 16 --touches 3 --hold-s 5 (156,845 frames)
took 34.5 minutes with --jobs 2, 6.3 ms of CPU a frame and run; the full study, which
docs/results/touch.md reports, took about 2 hours of both cores (two track processes at 150-180
frames a second each); from images it would need ~207 GB and about twice the time.
--participants 1 --touches 1 --hold-s 0.5 (4 scenes, 1664 frames) takes about a minute.
--reuse keeps what an earlier run left in --work (the study's ground truth and the complete
track outputs) and only tracks what is missing, then scores it again.
"""
import argparse
import concurrent.futures
import json
import os
import pathlib
import re
import shutil
import statistics
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parent.parent
BINARY = REPO / "build" / "release" / "apps" / "touchtrack" / "touchtrack"
ZONE_COUNTS = (1, 2, 4, 6)
MUG_COLOR = "25,40,110"  # the simulated mug's solid colour (sim.mug.color_*), as a user gives it with --color

# The thesis' Table 5.1 (16 participants): zone accuracy and false negatives, % (mean ± SD).
THESIS_ACCURACY = {1: (82.07, 19.18), 2: (77.80, 20.79), 4: (60.33, 24.46), 6: (51.19, 25.00)}
THESIS_FALSE_NEGATIVES = {1: 17.93, 2: 21.83, 4: 29.21, 6: 37.07}
# Issue 6's targets for the default detector.
TARGET_ACCURACY = {1: 97.0, 2: 97.0, 4: 95.0, 6: 95.0}

TOUCHES = ("default", "thesis")
POSES = ("truth", "default")  # --tracker
LABEL = {
    ("default", "truth"): "ours, true pose",
    ("thesis", "truth"): "thesis mode, true pose",
    ("default", "default"): "ours, tracked",
    ("thesis", "default"): "thesis mode, tracked",
}


def run(*args: str) -> str:
    done = subprocess.run([str(BINARY), *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if done.returncode != 0:
        sys.exit(f"touch_results: touchtrack {' '.join(args)} failed ({done.returncode}):\n{done.stdout}")
    return done.stdout


def touch_defaults() -> dict:
    """The default touch detector's parameters, name to default text, as `touchtrack params touch` lists them."""
    defaults = {}
    stage = None
    for line in run("params", "touch").splitlines():
        header = re.match(r"\[([\w.]+)\]", line)
        if header:
            stage = header.group(1)
        found = re.match(r"\s+(\w+) \(\w+, default ([^,]+),", line)
        if found and stage == "touch":
            defaults[found.group(1)] = found.group(2)
    return defaults


def millimetres(metres: str) -> str:
    return f"{float(metres) * 1000:g} mm"


def thesis_misses(n_zones: int) -> str:
    false_negatives = THESIS_FALSE_NEGATIVES[n_zones]
    wrong_zone = max(0.0, 100.0 - THESIS_ACCURACY[n_zones][0] - false_negatives)
    return f"{false_negatives:.1f} % / {wrong_zone:.1f} %"


def percent(x) -> str:
    return "–" if x is None else f"{100.0 * x:.1f} %"


def main() -> int:
    global BINARY
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--participants", type=int, default=16)
    parser.add_argument("--touches", type=int, default=10, help="touches of each zone per participant")
    parser.add_argument("--hold-s", type=float, default=5.0, help="seconds each touch is held")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--work", type=pathlib.Path, default=REPO / "build" / "touch-results")
    parser.add_argument("--out", type=pathlib.Path, default=REPO / "docs" / "results" / "touch.md")
    parser.add_argument("--reuse", action="store_true", help="score the study and track output already in --work")
    parser.add_argument("--images", action="store_true",
                        help="write the study's images and track them from disk (the default streams each scene "
                             "from the simulator: the same frames, no PNGs)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="track processes run at once (default: the number of CPUs)")
    parser.add_argument("--binary", type=pathlib.Path, default=BINARY,
                        help="the touchtrack to run (a copy keeps a long run safe from rebuilds)")
    args = parser.parse_args()
    BINARY = args.binary
    if not BINARY.exists():
        print(f"touch_results: {BINARY} is missing; run ./setup.sh build first", file=sys.stderr)
        return 1
    if args.jobs < 1:
        print(f"touch_results: --jobs {args.jobs}: expected at least 1 track process", file=sys.stderr)
        return 1
    data = args.work / "study"
    # The study's settings, for `simulate --set` and, streamed, for `track --sim-set`.
    study_settings = [f"sim.touch_study.n_participants={args.participants}",
                      f"sim.touch_study.touches_per_zone={args.touches}",
                      f"sim.touch_study.hold_s={args.hold_s}",
                      f"sim.touch_study.seed={args.seed}"]
    if not (args.reuse and data.is_dir()):
        shutil.rmtree(args.work, ignore_errors=True)
        args.work.mkdir(parents=True)
        simulated = run("simulate", "touch-study", "-o", str(data), *([] if args.images else ["--truth-only"]),
                        *[a for setting in study_settings for a in ("--set", setting)])
        print(simulated.strip().splitlines()[-1], flush=True)
    figures = args.out.parent / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    model = data / "models" / "obj_000001.ply"
    scenes = sorted((data / "test").iterdir())
    n_frames = sum(len(json.loads((s / "frames.json").read_text())) for s in scenes)

    def scene_input(scene: pathlib.Path) -> list:
        """track's --input for a scene: its folder of images, or the same scene simulated as it is read."""
        if (scene / "depth").is_dir():
            return ["--input", str(scene)]
        return ["--input", "sim://touch-study", "--sim-scene", str(int(scene.name)), "--sim-unpaced",
                *[a for setting in study_settings for a in ("--sim-set", setting)]]

    def track(touch: str, pose: str, scene: pathlib.Path, out: pathlib.Path) -> None:
        n_zones = json.loads((scene / "touch_gt.json").read_text())["n_zones"]
        partial = out.with_name(out.name + ".part")  # renamed when complete: --reuse never takes a cut-off run
        run("track", "--model", str(model), "--zones", str(REPO / "data" / "zones" / f"mug_{n_zones}.json"),
            "--color", MUG_COLOR, "--touch", touch, "--tracker", pose, *scene_input(scene), "--out", str(partial),
            "--overwrite")  # a .part an interrupted run left
        partial.replace(out)

    # Every track run first, --jobs at a time (each also simulates or decodes ahead on a thread of its own).
    def out_of(touch: str, pose: str, scene: pathlib.Path) -> pathlib.Path:
        return args.work / f"{touch}-{pose}-{scene.name}.jsonl"
    runs = [(touch, pose, scene) for touch in TOUCHES for pose in POSES for scene in scenes
            if not (args.reuse and out_of(touch, pose, scene).exists())]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(track, touch, pose, scene, out_of(touch, pose, scene)) for touch, pose, scene in runs]
        try:
            for n_done, future in enumerate(concurrent.futures.as_completed(futures), start=1):
                future.result()
                if n_done % 10 == 0 or n_done == len(futures):
                    print(f"tracked {n_done} of {len(futures)} scene runs", flush=True)
        except BaseException:
            pool.shutdown(cancel_futures=True)
            raise

    reports = {}
    times_ms = {}
    outs_of = {}
    for touch in TOUCHES:
        for pose in POSES:
            outs = []
            touch_ms = []
            for scene in scenes:
                out = out_of(touch, pose, scene)
                outs.append(out)
                with out.open() as lines:
                    for line in lines:
                        timings = json.loads(line).get("timings_ms")
                        if timings:
                            touch_ms.append(timings["touch"])
            evaluation = [a for out, scene in zip(outs, scenes) for a in ("--events", str(out), "--truth", str(scene))]
            report = args.work / f"{touch}-{pose}.json"
            run("eval-touch", *evaluation, "--json", str(report),
                "--picture", str(figures / f"touch-contingency-{touch}-{pose}.svg"))
            reports[(touch, pose)] = json.loads(report.read_text())
            outs_of[(touch, pose)] = outs
            times_ms[(touch, pose)] = touch_ms
            overall = reports[(touch, pose)]["overall"]
            print(f"{LABEL[(touch, pose)]}: accuracy {percent(overall['accuracy'])} over {overall['n_trials']} trials",
                  flush=True)

    def held_on(hover) -> str:
        """The share of the hover false touch frames in a touch held on into the contact (its touch_down early)."""
        if hover["false_touch_frames"] == 0:
            return "–"
        return f"{100.0 * hover['early_touch_down_frames'] / hover['false_touch_frames']:.0f} %"

    # Hover false touches per participant (ours, true pose), beside how high each hovers.
    by_participant = {}
    for scene, out in zip(scenes, outs_of[("default", "truth")]):
        truth = json.loads((scene / "touch_gt.json").read_text())
        by_participant.setdefault(truth["participant"], (truth["hover_height_mm"], []))[1].append((scene, out))
    touch = touch_defaults()
    hover_rows = []
    for participant, (height_mm, pairs) in sorted(by_participant.items()):
        report = args.work / f"hover-{participant}.json"
        run("eval-touch", *[a for scene, out in pairs for a in ("--events", str(out), "--truth", str(scene))],
            "--json", str(report))
        hover = json.loads(report.read_text())["overall"]["hover"]
        hover_rows.append(f"| {participant} | {height_mm:.1f} | {hover['frames']} | {percent(hover['share'])} | "
                          f"{held_on(hover)} |")

    def condition(key, n_zones):
        for c in reports[key]["conditions"]:
            if c["n_zones"] == n_zones:
                return c
        return None

    n_trials = reports[("default", "truth")]["overall"]["n_trials"]
    lines = [
        "# Touch detection: the thesis' touch study on simulated data",
        "",
        "Generated by `scripts/touch_results.py "
        f"--participants {args.participants} --touches {args.touches} --hold-s {args.hold_s:g}` "
        "(issue 6); do not edit by hand.",
        "",
        f"The simulated study (`touchtrack simulate touch-study`, seed {args.seed}): the built-in mug on a table "
        "in front of a simulated Kinect v1 with the full sensor model, its zones laid out as in the thesis' "
        "four conditions (1, 2, 4 and 6 zones, `data/zones/mug_N.json`, Table 5.1's sizes). "
        f"{args.participants} participant(s) each touch every zone {args.touches} time(s) and hold each touch "
        f"{args.hold_s:g} s, with hovers and approaches from varied directions: {n_trials} trials, "
        f"{n_frames} frames in {len(scenes)} scenes. "
        + ("This is the thesis' full study." if (args.participants, args.touches, args.hold_s) == (16, 10, 5.0) else
           "The thesis' study is 16 participants × 10 touches held 5 s (518,646 frames as simulated here); this smaller one "
           "is what fitted a working session, so its figures carry the sampling error of its trial count."),
        "",
        "Every scene is run through `touchtrack track --zones` with each touch detector (`--touch default`, "
        "ours; `--touch thesis`, the thesis' colour segmentation, hull and fingertip depth test) and each pose "
        "source (`--tracker truth`, the scene's true pose in every frame, which measures the touch stage alone; "
        "`--tracker default`, the mug found by the detector and tracked, end to end), and scored by "
        "`touchtrack eval-touch`. Both detectors are given the mug's colour (`--color`), as the thesis' user "
        "picks it; ours uses it only as a second cue. A trial counts for the zone of its first touch_down (the thesis' rule).",
        "",
        "## Table 5.1: zone accuracy",
        "",
        "| | " + " | ".join(f"{k} zone{'s' if k > 1 else ''}" for k in ZONE_COUNTS) + " |",
        "|---|" + "---|" * len(ZONE_COUNTS),
        "| thesis (published, 16 participants) | "
        + " | ".join(f"{THESIS_ACCURACY[k][0]:.1f} % (± {THESIS_ACCURACY[k][1]:.1f})" for k in ZONE_COUNTS) + " |",
    ]
    for key in (("default", "truth"), ("thesis", "truth"), ("default", "default"), ("thesis", "default")):
        cells = []
        for k in ZONE_COUNTS:
            c = condition(key, k)
            cells.append("–" if c is None else f"{percent(c['accuracy'])} (± {100.0 * c['accuracy_sd_over_scenes']:.1f})")
        lines.append(f"| {LABEL[key]} | " + " | ".join(cells) + " |")
    lines.append("| target (ours) | " + " | ".join(f"{TARGET_ACCURACY[k]:.0f} %" for k in ZONE_COUNTS) + " |")
    lines += [
        "",
        "± is the standard deviation over the scenes (participants) of a condition.",
        "",
        "Per condition, where the misses went (% of trials: no touch_down at all / a touch_down on another zone, "
        "of which on a neighbour of the instructed one):",
        "",
        "| | " + " | ".join(f"{k} zone{'s' if k > 1 else ''}" for k in ZONE_COUNTS) + " |",
        "|---|" + "---|" * len(ZONE_COUNTS),
        "| thesis (published) | " + " | ".join(thesis_misses(k) for k in ZONE_COUNTS) + " |",
    ]
    for key in (("default", "truth"), ("thesis", "truth"), ("default", "default"), ("thesis", "default")):
        cells = []
        for k in ZONE_COUNTS:
            c = condition(key, k)
            if c is None:
                cells.append("–")
                continue
            neighbour = c["neighbour_share_of_wrong_zone"]
            cells.append(f"{percent(c['false_negatives'])} / {percent(c['wrong_zone'])}"
                         + ("" if neighbour is None else f" ({percent(neighbour)})"))
        lines.append(f"| {LABEL[key]} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "## The other figures (all conditions together)",
        "",
        "| | hover false touches (% of hover frames; held on into the touch) | spurious up/down per 100 held touches | touch-down latency, "
        "frames (median / max) | touch-downs within 2 frames (% of held) | held touches never detected | "
        "contact error, mm (median) | touch stage, ms a frame (median) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for key in (("default", "truth"), ("thesis", "truth"), ("default", "default"), ("thesis", "default")):
        o = reports[key]["overall"]
        error = o["contact_error_mm"]
        median_ms = statistics.median(times_ms[key]) if times_ms[key] else float("nan")
        lines.append(
            f"| {LABEL[key]} | {percent(o['hover']['share'])} ({held_on(o['hover'])}) | {o['spurious']['per_100_held']:.1f} | "
            f"{o['latency_frames']['median']:.0f} / {o['latency_frames']['max']:.0f} | {percent(o['on_time_share'])} | "
            f"{o['latency_missed']} | "
            + ("–" if error["n"] == 0 else f"{error['median']:.1f}") + f" | {median_ms:.2f} |")
    lines += [
        "| target (ours) | ≤ 2 % | ≤ 1 | within 2 frames | 100 % | | ≤ 8 | ≤ 1 |",
        "",
        "A hover false touch is a frame detected touching while the finger hovers; \"held on into the touch\" is the "
        "share of those frames whose touch lasted unbroken into the trial's contact: a touch_down that came early, "
        "while the finger waited just above the zone it then touched, not a touch that began and ended in the hover. "
        "The contact error is the median distance between the true and the detected contact point, over the "
        "frames where both have one. The touch stage time is the "
        "pipeline's `timings_ms.touch` of every frame, on this machine, with the other runs of the script on the "
        "same cores.",
        "",
        "Hover false touches by participant (ours, true pose): each simulated participant hovers at one "
        "height, drawn between `hover_height_min_m` and `hover_height_max_m` (5–30 mm). A finger hovering about "
        "6 mm above the mug at 1 m is two of the Kinect's depth steps there (about 3 mm each) from the surface, "
        "and the gap the fit reads varies by millimetres from frame to frame and from zone to zone (where the "
        "fingertip ends along a finger pointing away from the camera is poorly seen): such a hover can read as a "
        "touch, and its touch_down then comes early (the last column). The radius the fit uses counts as much: seen "
        "face on, the gap is the surface's depth less the finger's front less twice the radius. It is the median "
        "of the sequence's free fits (`touch.estimate_radius`), which follows the geometry of the frames just seen "
        "(a finger lying along the mug, whose profile the depth steps flatten, reads too thick), until touches "
        f"held `touch.calibration_frames` ({touch['calibration_frames']}) contact frames calibrate it: the radius "
        "that made their gap zero. Single frames of sensor noise do not start a touch: that takes "
        f"`touch.min_down_frames` ({touch['min_down_frames']}) consecutive frames within `touch.enter_gap_m` "
        f"({millimetres(touch['enter_gap_m'])}), or within `touch.enter_max_gap_m` "
        f"({millimetres(touch['enter_max_gap_m'])}) with a mean within `touch.enter_mean_gap_m` "
        f"({millimetres(touch['enter_mean_gap_m'])}). A touch ends after "
        f"`touch.min_up_frames` ({touch['min_up_frames']}) frames farther than `touch.leave_gap_m` "
        f"({millimetres(touch['leave_gap_m'])}); a frame without a finger, or with one whose tip reaches no surface "
        f"within `touch.search_radius_m` ({millimetres(touch['search_radius_m'])}: the hand measured, the tip "
        f"hidden), is survived for `touch.max_missing_frames` ({touch['max_missing_frames']}).",
        "",
        "| participant | hover height, mm | hover frames | false touches | held on into the touch |",
        "|---|---|---|---|---|",
        *hover_rows,
        "",
        "## Contingency tables (Fig. 5.4)",
        "",
        "Instructed zone (rows) × detected zone or none (columns), per condition:",
        "",
    ]
    for key in (("default", "truth"), ("thesis", "truth"), ("default", "default"), ("thesis", "default")):
        lines.append(f"- {LABEL[key]}: ![{LABEL[key]}](figures/touch-contingency-{key[0]}-{key[1]}.svg)")
    lines.append("")
    args.out.write_text("\n".join(lines))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
