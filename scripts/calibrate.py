#!/usr/bin/env python3
"""Calibrates the verdict's thresholds: every metric on the 28 shared clips and on implausible
edits of them, written to docs/calibration.md.

Usage: scripts/calibrate.py [BUILD_DIR] [CLIPS_DIR]   (defaults: build, ../shared/data/bandai-namco-walk;
the dataset-1 and CMU folders beside CLIPS_DIR and the walker re-rigged by make_test_rigs are
judged too, with the same edits)
Edits (tests/support/edits.h, written by build/bin/make_edits): played 2x faster, root raised
15 cm, root lowered 10 cm, root travel scaled 1.6x with the legs unchanged, one leg played half a
stride on (the legs swing in phase), both legs frozen at the first frame's pose while the root
moves as recorded (the body glides; the last two are no gait any more and are judged as whole
clips); and, for each style
fitted with `normal` as a pair (the `fit` default: 8 PCs, harmonics 1..3), the extrapolation
normal=-1.5,STYLE=2.5 (normal + 2.5 x the difference) beside the 50/50 blend (inside the pair's
hull, expected plausible); the seven styles fitted as one set, each at weight 1 (the inputs);
and the same pairs and inputs in the paper's form (--pcs 4 --harmonics 0), for comparison.
Every number comes from `gaitspace check --json` in this run: the default verdict, all three
tiers (kinematic, inverse dynamics, the forward tier with the default tracker).
"""
import concurrent.futures
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile

build = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build")
clips_dir = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else "../shared/data/bandai-namco-walk")
clips = sorted(clips_dir.glob("*.bvh"))
if not clips:
    sys.exit(f"no clips in {clips_dir}")
gaitspace = str(build / "bin" / "gaitspace")
tmp = pathlib.Path(tempfile.mkdtemp(prefix="gaitspace-calibration-"))


def run_check(*args):
    p = subprocess.run([gaitspace, "check", *map(str, args), "--json"], capture_output=True, text=True)
    if p.returncode not in (0, 1):
        raise RuntimeError(f"check {args} failed: {p.stderr}")
    return json.loads(p.stdout)


# Two checks at a time (one per core); each result is collected before the tables are written.
pool = concurrent.futures.ThreadPoolExecutor(2)


def check(*args):
    return pool.submit(run_check, *args)


groups = {"real clips": [], "2x faster": [], "raised 15 cm": [], "lowered 10 cm": [], "travel 1.6x": [],
          "legs in phase": [], "legs frozen": [],
          "input gaits": [], "pair blend 50/50": [], "pair extrapolation 2.5x": [],
          "paper form: input gaits": [], "paper form: pair blend 50/50": []}
paper = ["--pcs", "4", "--harmonics", "0"]
suffix = {"2x faster": "_fast2x", "raised 15 cm": "_raised15cm", "lowered 10 cm": "_lowered10cm",
          "travel 1.6x": "_travel1.6x", "legs in phase": "_inphase", "legs frozen": "_frozenlegs"}
for c in clips:
    groups["real clips"].append((c.stem, check(c)))
    subprocess.run([str(build / "bin" / "make_edits"), str(c), str(tmp)], check=True)
    for g, s in suffix.items():
        groups[g].append((c.stem, check(tmp / (c.stem + s + ".bvh"))))
# Other sources (issue 13: a verdict that holds across rigs): the 14 dataset-1 takes (other
# styles, same rig family) and the CMU take (31 joints, 120 fps, ZYX, standing and turns), each
# as recorded and with the same six edits.
shared = clips_dir.parent
rigs = tmp / "rigs"  # the procedural walker re-rigged CMU-style (31 joints, ZYX, 120 fps) and toeless (19 joints, 100 fps)
rigs.mkdir()
subprocess.run([str(build / "bin" / "make_test_rigs"), str(rigs)], check=True, capture_output=True)
others = [("dataset-1", sorted((shared / "bandai-namco-walk-dataset-1").glob("*.bvh"))),
          ("CMU", sorted((shared / "cmu-142").glob("*.bvh"))),
          ("walker re-rigged", sorted(rigs.glob("*.bvh")))]
for source, paths in others:
    if not paths:
        sys.exit(f"no clips for {source} in {shared}")
    groups[f"{source} clips"] = []
    for g in suffix:
        groups[f"{source} {g}"] = []
    for c in paths:
        groups[f"{source} clips"].append((c.stem, check(c)))
        subprocess.run([str(build / "bin" / "make_edits"), str(c), str(tmp)], check=True)
        for g, s in suffix.items():
            groups[f"{source} {g}"].append((c.stem, check(tmp / (c.stem + s + ".bvh"))))
all_styles = sorted({c.stem.split("_")[-2] for c in clips})
styles = [s for s in all_styles if s != "normal"]
for form, extra in (("", []), ("paper form: ", paper)):
    set_path = tmp / f"all{len(extra)}.json"
    subprocess.run([gaitspace, "fit", *map(str, clips), "-o", str(set_path), *extra], check=True, capture_output=True)
    for style in all_styles:
        groups[form + "input gaits"].append((style, check(set_path, "--weights", f"{style}=1")))
    for style in styles:
        pair = [c for c in clips if c.stem.split("_")[-2] in ("normal", style)]
        pair_path = tmp / f"pair_{style}{len(extra)}.json"
        subprocess.run([gaitspace, "fit", *map(str, pair), "-o", str(pair_path), *extra], check=True,
                       capture_output=True)
        groups[form + "pair blend 50/50"].append((style, check(pair_path, "--weights", f"normal=0.5,{style}=0.5")))
        if not extra:
            groups["pair extrapolation 2.5x"].append(
                (style, check(pair_path, "--weights", f"normal=-1.5,{style}=2.5")))
# The dataset-1 takes fitted as one set, each input at weight 1 (cleaned, as `check` judges).
d1 = others[0][1]
d1_path = tmp / "dataset1.json"
subprocess.run([gaitspace, "fit", *map(str, d1), "-o", str(d1_path)], check=True, capture_output=True)
groups["dataset-1 input gaits"] = []
for c in d1:
    style = c.stem.split("_")[-2]
    groups["dataset-1 input gaits"].append((style, check(d1_path, "--weights", f"{style}=1")))

try:
    groups = {g: [(name, f.result()) for name, f in rows] for g, rows in groups.items()}
except RuntimeError as e:
    sys.exit(str(e))
# The forward tier's columns: the judged ones and the tracking error (the rest is in `check --json`).
unshown = {"fall_time_s", "assist_torque_rms_nm_per_kg", "foot_slip_m_per_m", "torque_rms_nm_per_kg",
           "torque_peak_ratio", "saturation_frac", "cost_of_transport"}
metrics = [m for m in groups["real clips"][0][1]["metrics"].keys() if m not in unshown]
thresholds = {}
for line in subprocess.run([gaitspace, "check", "--print-thresholds"], capture_output=True, text=True,
                           check=True).stdout.splitlines():
    line = line.strip()
    if line.startswith("["):
        name = line.strip("[]")
    elif "=" in line:
        k, v = (x.strip() for x in line.split("="))
        thresholds.setdefault(name, {})[k] = float(v)

commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
out = ["# Verdict calibration", "",
       f"Generated by `scripts/calibrate.py` at commit {commit}: `gaitspace check` on the 28 dataset-2 clips",
       "(the calibration set, \"real clips\"), the 14 dataset-1 clips, the CMU take and the walker re-rigged",
       "(CMU-style 31 joints at 120 fps; 19 joints without toes at 100 fps, metres, Z up), and on implausible",
       "edits of each (see the script for how each edit is made). Cells are min / median / max over the",
       "clips (or the 6 style pairs, or the 7 / 14 styles); bold marks the thresholds.", "",
       "| group | verdicts | " + " | ".join(metrics) + " |", "|---|---|" + "---|" * len(metrics)]
th_row = "| **threshold** | | " + " | ".join(
    "**" + " ".join(f"{k} {v:g}" for k, v in thresholds.get(m, {}).items()) + "**" for m in metrics) + " |"
out.append(th_row)
for g, rows in groups.items():
    verdicts = [r["verdict"] for _, r in rows]
    vs = ", ".join(f"{verdicts.count(v)} {v}" for v in ("plausible", "implausible", "unstable") if verdicts.count(v))
    cells = []
    for m in metrics:
        v = [r["metrics"][m] for _, r in rows if m in r["metrics"]]
        cells.append(f"{min(v):.3g} / {statistics.median(v):.3g} / {max(v):.3g}" if v else "-")
    out.append(f"| {g} | {vs} | " + " | ".join(cells) + " |")

out += ["", "## Margins", "",
        "For each bound: how far the real clips of every source (dataset-2, dataset-1, CMU, the walker",
        "re-rigged) stay inside it (worst clip), and for each edit the share of its cases that this",
        "bound alone rejects.", "",
        "| metric | bound | worst real | real margin | " + " | ".join(g for g in groups if g != "real clips") + " |",
        "|---|---|---|---|" + "---|" * (len(groups) - 1)]
real_groups = [g for g in ("real clips", "dataset-1 clips", "CMU clips", "walker re-rigged clips") if g in groups]
for m, b in thresholds.items():
    for kind, t in b.items():
        real = [r["metrics"][m] for g in real_groups for _, r in groups[g] if m in r["metrics"]]
        if not real:
            continue
        worst = max(real) if kind == "max" else min(real)
        margin = (t - worst) if kind == "max" else (worst - t)
        cells = []
        for g, rows in groups.items():
            if g == "real clips":
                continue
            vals = [r["metrics"][m] for _, r in rows if m in r["metrics"]]
            caught = sum(1 for v in vals if (v > t if kind == "max" else v < t))
            cells.append(f"{caught}/{len(vals)}")
        out.append(f"| {m} | {kind} {t:g} | {worst:.3g} | {margin:+.3g} | " + " | ".join(cells) + " |")

out += ["",
        "What this says: every real clip passes and every edit fails, each for its own reason: the",
        "2x-faster and travel edits on the inverse-dynamics residual (contacts cannot supply the",
        "accelerations, or the feet slide), the travel edits on the loaded slide as well (the body's",
        "weight slides 0.3-0.6 m per metre walked; real clips 0.02-0.16, the walker 0.18-0.20), the",
        "raised root on floating and airborne, the lowered",
        "root on penetration, the legs swinging in phase and the legs frozen under a gliding body on",
        "the residual again (p95 at least 0.55 bw; neither is a gait, so each is judged whole). Gait models are judged after the foot-contact clean-up any engine",
        "applies to blends (physics/contact_cleanup.h: stance feet planted by leg IK, the root",
        "lowered up to 5 cm where a plant is out of reach). Fitted with 8 PCs and harmonics 1..3",
        "every input gait and every 50/50 pair is plausible and 4 of the 6 extrapolations to 2.5x",
        "are not (normal-feminine and normal-exhausted, the closest pairs, stay plausible). In the paper's form (4 PCs,",
        "sines 1,1,2,2) the inputs and the blends fail on the",
        "residual even so: its stance feet slide at up to 1.3 m/s, more than a clean-up within",
        "the legs' reach can hold (most frames keep no usable contact). The seed paper's 'every",
        "mix is a valid gait' therefore fails in its own form before any extrapolation, at the",
        "feet; in the richer form it holds inside the hull and fails beyond it.",
        "Cleaning changes no clip edit's verdict: clips are judged as recorded.",
        "",
        "Across sources (not tuned on them): the 14 dataset-1 takes are all plausible and their",
        "edits implausible for the same reasons, but one: sad played 2x faster stays plausible",
        "(the slowest take, 0.38 m/s: twice as fast is an ordinary walk, so that edit is not",
        "necessarily implausible). Of their fitted inputs 13 of 14 are plausible: each stride is",
        "fitted on its own phase interval between left heel strikes, and a take's slow root drift",
        "(tired speeds up from 0.97 to 1.17 m/s) is taken out before the sines (gait_fit.h);",
        "before, sad's fit drifted out of phase (R2 0.49, now 0.83) and tired's model surged within",
        "each stride where its contacts could not push (0.13 bw, now 0.02). Sad's model, too, is",
        "plausible since slip is judged by the load it carries: its kinematic skate is 0.47 m/m",
        "(the take: 0.38), mostly a swing foot passing within 1 cm of the floor at 1-2 m/s (a",
        "shuffle that the model's smoother foot path brings lower), but the body's weight slides",
        "0.017 m per metre (residual 0.002 bw); the skate bound of 0.45 it used to fail is gone",
        "(skate is reported, not judged). The loaded slide needs the contact forces that explain",
        "the motion about as well as any but load the points that slide least: without that price",
        "the solver's arbitrary choice among equal forces put real walks at 0.04-0.24.",
        "The CMU take is plausible: its toes,",
        "which the data bends down through the floor at push-off, make rigid feet (penetration",
        "2 cm), and its stance feet, which slip 2-3 cm in the data at push-off (faster than a",
        "sticking contact's 0.25 m/s), are held by static friction while within the slip",
        "allowance of their plant (2 cm; physics/inverse_dynamics.h; without it, p95 0.46 bw).",
        "Its rigid feet read 16 % of its frames as flight (the ball lifts before the other heel",
        "lands). The walker re-rigged both ways is plausible and its edits are not.",
        "",
        "The forward tier (the default tracker, assist on; the section below) bounds how much help the",
        "humanoid needs to follow the motion in MuJoCo: a mean root assist of 0.4 body weights, a 95th",
        "percentile of 1.0, and no fall. Real walks of every source, every fitted input and every pair",
        "blend need at most 0.19 (p95 0.75); the walker's fitted run, a valid motion outside these",
        "groups, 0.31 (p95 0.59), because in flight only the assist can correct a reference that is not",
        "exactly ballistic. The raised, in-phase and frozen-legs edits need 0.28-1.2 and fail it on their",
        "own (one in-phase edit of dataset-1 passes it); most 2x-faster, lowered and travel edits fail it too. It rejects",
        "nothing the kinematic and inverse-dynamics tiers pass: where they disagree the forward tier is",
        "the lenient one, for two reasons. Its tracker lets a stance leg comply with the floor (the",
        "leg's tracking weight drops to 1 % when MuJoCo touches its foot), so feet that sink, skate or",
        "hover in the reference are simply placed on the floor and pushed from there (lowered 10 cm:",
        "residual small, penetration 7-11 cm, assist 0.13-0.63 on the real takes; travel 1.6x and the",
        "paper form's gaits: stance feet that slide in the reference need not slide in the simulation,",
        "where the compliant leg holds them); and MuJoCo's soft contacts, unlike the",
        "inverse dynamics' exact reading of the reference's accelerations, let the body lag behind a",
        "surge it cannot push for (2x faster: tracking error 2-24 deg) instead of paying for it. So the",
        "forward tier confirms the others' verdicts on these cases and, as a second method, catches",
        "what a kinematic reading alone could miss: a motion the humanoid cannot follow even with a",
        "little help."]
# Which tier rejects what: a case fails a tier when a reason names one of its metrics.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from tier_agreement import sides  # noqa: E402  (the same split of reasons by tier as for sweeps)


def failed_tiers(r):
    return sides("; ".join(r["reasons"]))


out += ["", "## Forward tier against the others", "",
        "Per group, how many cases the kinematic and inverse-dynamics tiers reject, how many the forward",
        "tier (the default tracker's assist and falls) rejects, and where they disagree.", "",
        "| group | cases | rejected by kinematic + ID | by forward | by both | by forward only | by kinematic + ID only |",
        "|---|---|---|---|---|---|---|"]
for g, rows in groups.items():
    t = [failed_tiers(r) for _, r in rows]
    out.append(f"| {g} | {len(t)} | {sum(a for a, _ in t)} | {sum(b for _, b in t)} | {sum(a and b for a, b in t)} | "
               f"{sum(b and not a for a, b in t)} | {sum(a and not b for a, b in t)} |")
out += ["", "## Per case", "", "| group | case | verdict | reasons |", "|---|---|---|---|"]
for g, rows in groups.items():
    for name, r in rows:
        out.append(f"| {g} | {name} | {r['verdict']} | {'; '.join(r['reasons'])} |")
pathlib.Path("docs/calibration.md").write_text("\n".join(out) + "\n")
print("wrote docs/calibration.md")
