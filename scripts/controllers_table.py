#!/usr/bin/env python3
"""Writes docs/controllers.md from the forward-tier measurement table.

Usage: build/bin/controllers_test --gtest_also_run_disabled_tests --gtest_filter='ForwardTable.*' > TABLE
       scripts/controllers_table.py TABLE
Every number comes from that run (each clip's whole steady segment, 1 ms steps).
"""
import csv
import pathlib
import statistics
import subprocess
import sys
import textwrap

rows = [r for r in csv.reader(open(sys.argv[1])) if r and r[0].startswith("dataset")]
kinds = []
by = {}
for r in rows:
    clip, kind = r[0].removeprefix("dataset-2_walk_").removesuffix(".bvh"), r[1]
    if kind not in kinds:
        kinds.append(kind)
    by.setdefault(kind, {})[clip] = [float(x) for x in r[2:14]]
cols = ["fell", "fall_time_s", "assist_mean", "assist_p95", "assist_torque", "tracking_deg", "tracking_m", "slip",
        "torque_rms", "peak_ratio", "saturation", "cot"]


def cell(kind, name, fmt):
    v = [x[cols.index(name)] for x in by[kind].values()]
    return " / ".join(fmt.format(f(v)) for f in (min, statistics.median, max))


commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
out = ["# Controllers on the 28 shared clips (forward-simulation tier)", "",
       f"Measured at commit {commit} by `build/bin/controllers_test --gtest_also_run_disabled_tests",
       "--gtest_filter=ForwardTable.*` and `scripts/controllers_table.py` (each clip's whole steady",
       "segment, 5.7-10.9 s, 1 ms steps; the humanoid, reference and metrics of `gaitspace check",
       "--controller`). Cells: min / median / max over the clips. `whole_body` is the default",
       "tracker (MuJoCo's own contact law with the swing clearance, docs/contact_law.md) with its root",
       "residual applied (assist on); `_off` without the residual; `whole_body_hold` its first version",
       "(`--contact-law hold`); `balance_feedback` SIMBICON-style swing-hip foot placement around",
       "`whole_body`; `root_assist` a PD root force + torque assist; `root_torque_assist` torque only.", "",
       "| controller | fell | survival (s) | assist force mean (bw) | assist force p95 (bw) | tracking (deg) | tracking (m) | saturation |",
       "|---|---|---|---|---|---|---|---|"]
for k in kinds:
    fell = sum(1 for x in by[k].values() if x[0] == 1)
    out.append(f"| {k} | {fell}/{len(by[k])} | {cell(k, 'fall_time_s', '{:.2f}')} | {cell(k, 'assist_mean', '{:.2f}')} | "
               f"{cell(k, 'assist_p95', '{:.2f}')} | {cell(k, 'tracking_deg', '{:.1f}')} | {cell(k, 'tracking_m', '{:.3f}')} | "
               f"{cell(k, 'saturation', '{:.4f}')} |")
wb = list(by["whole_body"].values())
med = {n: statistics.median(x[cols.index(n)] for x in wb) for n in ("assist_mean", "assist_p95", "tracking_deg", "tracking_m")}
met = {"assist_mean": 0.1, "assist_p95": 0.3, "tracking_deg": 3.0, "tracking_m": 0.03}
count = {n: sum(1 for x in wb if x[cols.index(n)] <= t) for n, t in met.items()}
every = sum(1 for x in wb if all(x[cols.index(n)] <= t for n, t in met.items()))
held = {k: sum(1 for x in by[k].values() if x[0] == 0) for k in ("whole_body_off", "balance_feedback_off")}
held_clips = {k: ", ".join(c for c, x in by[k].items() if x[0] == 0) or "none" for k in held}
summary = (
    "Targets for the default controller on real walks (issues 4 and 14): assist mean <= 0.1 and p95 <= 0.3 body "
    "weights, tracking <= 3 deg and <= 3 cm. At the median of these whole segments: assist mean "
    f"{med['assist_mean']:.3f} bw, p95 {med['assist_p95']:.2f}, {med['tracking_deg']:.1f} deg, "
    f"{100 * med['tracking_m']:.1f} cm (2.5 s of 43 clips: docs/contact_law.md). Clips within each target: assist "
    f"mean {count['assist_mean']}, p95 {count['assist_p95']}, degrees {count['tracking_deg']}, centimetres "
    f"{count['tracking_m']} of {len(wb)}; all four {every}. Without assist, {held['whole_body_off']} of {len(wb)} stay "
    f"up their whole segment ({held_clips['whole_body_off']}), with SIMBICON-style foot placement "
    f"{held['balance_feedback_off']} ({held_clips['balance_feedback_off']}); the others fall within a few seconds "
    "(DESIGN §4.1 prototypes: 1.1-3.5 s). The default verdict judges the default tracker with assist on by bounds "
    "calibrated like the others (docs/calibration.md: assist mean <= 0.4 and p95 <= 1.0 bw, no fall; real walks at "
    "most 0.19 / 0.75, the walker's fitted run 0.31): bounds on how much help a motion needs, not the targets, "
    "which the tracker does not meet on every clip. The other controllers, and this one unassisted, are reported, "
    "not judged: unassisted nearly every clip falls, so survival still measures the controller as much as the "
    "motion (the DESIGN's lesson from the naive-PD prototype).")
out += ["", *textwrap.wrap(summary, 96), "",
        "## Per clip", "",
        "| clip | " + " | ".join(f"{k}: assist mean / p95 (bw), tracking (deg)" if not k.endswith("_off") else f"{k}: survival (s)" for k in kinds if k in ("whole_body", "whole_body_off", "balance_feedback_off")) + " |",
        "|---|" + "---|" * 3]
for clip in by["whole_body"]:
    w = by["whole_body"][clip]
    out.append(f"| {clip} | {w[2]:.2f} / {w[3]:.2f}, {w[5]:.1f} | {by['whole_body_off'][clip][1]:.2f} | "
               f"{by['balance_feedback_off'][clip][1]:.2f} |")
pathlib.Path("docs/controllers.md").write_text("\n".join(out) + "\n")
print("wrote docs/controllers.md")
