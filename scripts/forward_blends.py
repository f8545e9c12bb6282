#!/usr/bin/env python3
"""The forward tier on fitted gaits: the 7 dataset-2 styles (take 001) fitted as one set, each
input at weight 1 and each 50/50 pair with normal, 10 cycles, feet cleaned (`check`'s default).
Prints one Markdown row per motion: verdict, assisted whole_body (assist mean / p95, tracking deg
/ cm, simulated s) and the unassisted time to the fall of whole_body and balance_feedback.

Usage: scripts/forward_blends.py [BUILD_DIR] [CLIPS_DIR]
(defaults: build, ../shared/data/bandai-namco-walk). Used for docs/contact_law.md.
"""
import json
import pathlib
import subprocess
import sys
import tempfile

build = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build")
clips = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else "../shared/data/bandai-namco-walk")
gaitspace = str(build / "bin" / "gaitspace")
styles = ["normal", "active", "elderly", "exhausted", "feminine", "masculine", "youthful"]
paths = [clips / f"dataset-2_walk_{s}_001.bvh" for s in styles]
missing = [str(p) for p in paths if not p.exists()]
if missing:
    sys.exit(f"missing clips: {', '.join(missing)}")
gait_set = pathlib.Path(tempfile.mkdtemp(prefix="gaitspace-forward-")) / "set.json"
subprocess.run([gaitspace, "fit", *map(str, paths), "--name", *styles, "-o", str(gait_set)], check=True,
               capture_output=True)


def check(weights, *extra):
    p = subprocess.run([gaitspace, "check", str(gait_set), "--weights", weights, "--cycles", "10", "--json", *extra],
                       capture_output=True, text=True)
    if p.returncode not in (0, 1):
        sys.exit(f"check {weights} {extra} failed: {p.stderr}")
    return json.loads(p.stdout)


print("| motion | verdict | assist mean / p95, bw | tracking deg / cm | simulated, s | "
      "unassisted: whole_body / balance_feedback, s |")
print("|---|---|---|---|---|---|")
for w in [f"{s}=1" for s in styles] + [f"normal=0.5,{s}=0.5" for s in styles[1:]]:
    on = check(w, "--controller", "whole_body")
    off = check(w, "--controller", "whole_body", "--assist", "off")
    bf = check(w, "--controller", "balance_feedback", "--assist", "off")
    m = on["metrics"]
    print(f"| {w} | {on['verdict']} | {m['assist_force_mean_bw']:.3f} / {m['assist_force_p95_bw']:.2f} | "
          f"{m['tracking_error_deg']:.1f} / {100 * m['tracking_error_m']:.1f} | {m['fall_time_s']:.1f} | "
          f"{off['metrics']['fall_time_s']:.2f} / {bf['metrics']['fall_time_s']:.2f} |", flush=True)
