#!/usr/bin/env bash
# The CLI contract (DESIGN §5) on the real binary: exit codes, one-line errors naming the file
# and line, --help everywhere, info on every shared clip, convert round trips.
# Usage: cli_test.sh PATH/TO/gaitspace SHARED_CLIPS_DIR PATH/TO/make_test_rigs PATH/TO/make_edits
bin=$1
clips=$2
make_rigs=$3
make_edits=$4
source "$(dirname "$0")/../support/script_checks.sh"
check() { run "$@"; }  # check NAME EXPECTED_EXIT COMMAND...

[[ -d $clips ]] || { echo "shared clips missing: $clips"; exit 1; }

check "top help" 0 "$bin" --help
for sub in info convert synth demo fit blend check sweep plot export merge experiment report render crowd; do check "$sub --help" 0 "$bin" "$sub" --help; done
# `view` runs the viewer binary beside gaitspace; a build without it (the sanitized one) says so.
if [[ -x $(dirname "$bin")/gaitspace-viewer ]]; then
  check "view --help" 0 "$bin" view --help
else
  check "view --help without the viewer" 2 "$bin" view --help
  one_line_error "view without the viewer" "gaitspace-viewer.*GAITSPACE_BUILD_VIEWER=ON"
fi
check "no subcommand" 2 "$bin"
check "unknown subcommand" 2 "$bin" frobnicate
check "info without clip" 2 "$bin" info
check "info bad --units" 2 "$bin" info "$clips/dataset-2_walk_normal_001.bvh" --units furlong

# info on every shared clip, text and JSON.
for clip in "$clips"/*.bvh; do
  check "info $(basename "$clip")" 0 "$bin" info "$clip"
  check "info --json $(basename "$clip")" 0 "$bin" info --json "$clip"
  if ! python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["units"]=="cm" and d["up"]=="y" and 1.4<d["standing_height_m"]<2.0 and 0.9<d["stride_period_s"]<1.6, d' "$tmp/out"; then
    failed=$((failed + 1)); echo "FAIL info --json fields for $clip"
  else
    passed=$((passed + 1))
  fi
done

# Other rigs: CMU-style 31 joints ZYX 120 fps in CMU units; 19 joints ZXY 100 fps, metres, Z up.
check "make test rigs" 0 "$make_rigs" "$tmp"
check "info cmu-like" 0 "$bin" info --json "$tmp/cmu_like_120fps.bvh"
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["joints"]==31 and d["units"]=="cmu" and d["up"]=="y" and abs(d["fps"]-120)<1e-6 and d["rotation_orders"]=={"ZYX":31} and abs(d["stride_period_s"]-1.0909)<0.011, d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL info fields for the CMU-like rig"; fi
check "info rig19" 0 "$bin" info --json "$tmp/rig19_100fps.bvh"
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["joints"]==19 and d["units"]=="m" and d["up"]=="z" and abs(d["fps"]-100)<1e-6 and d["rotation_orders"]=={"ZXY":19} and abs(d["stride_period_s"]-1.0909)<0.011, d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL info fields for the 19-joint rig"; fi

# Bad input: one line FILE:LINE: what, exit 2.
good="$clips/dataset-2_walk_normal_001.bvh"
head -c 3000 "$good" >"$tmp/truncated.bvh"
check "truncated" 2 "$bin" info "$tmp/truncated.bvh"
one_line_error "truncated message" "^gaitspace: $tmp/truncated.bvh:[0-9]+: "
sed '200s/ [^ ]*$/ abc/' "$good" >"$tmp/nonnumeric.bvh"
check "non-numeric" 2 "$bin" info "$tmp/nonnumeric.bvh"
one_line_error "non-numeric message" "nonnumeric.bvh:200: value 'abc' is not a number"
sed 's/^Frame Time:.*/Frame Time: 0/' "$good" >"$tmp/zerotime.bvh"
check "zero frame time" 2 "$bin" info "$tmp/zerotime.bvh"
one_line_error "zero frame time message" "zerotime.bvh:[0-9]+: Frame Time must be positive"
head -c 4096 /dev/urandom >"$tmp/garbage.bvh"
check "binary garbage" 2 "$bin" info "$tmp/garbage.bvh"
one_line_error "garbage message" "garbage.bvh:[0-9]+: "
check "missing file" 2 "$bin" info "$tmp/nope.bvh"
one_line_error "missing file message" "nope.bvh: cannot open"

# convert: to metres and Z up and back gives the same info.
check "convert to m/z" 0 "$bin" convert "$good" "$tmp/mz.bvh" --to-units m --to-up z
check "info converted" 0 "$bin" info --json "$tmp/mz.bvh"
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["units"]=="m" and d["up"]=="z", d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL converted clip not detected as m/z"; fi
check "convert back" 0 "$bin" convert "$tmp/mz.bvh" "$tmp/back.bvh" --to-units cm --to-up y
check "convert unwritable" 2 "$bin" convert "$good" /nonexistent-dir/out.bvh

# synth.
check "synth list" 0 "$bin" synth --list-styles
check "synth" 0 "$bin" synth --style normal --cycles 3 -o "$tmp/walk.bvh"
check "info synth" 0 "$bin" info --json "$tmp/walk.bvh"
check "synth unknown style" 2 "$bin" synth --style moonwalk -o "$tmp/x.bvh"
check "synth bad speed" 2 "$bin" synth --speed -3 -o "$tmp/x.bvh"
check "synth bad duty" 2 "$bin" synth --duty 0.1 -o "$tmp/x.bvh"
check "blend bad --feet" 2 "$bin" blend "$tmp/walk.bvh" --weights normal=1 --feet dirty --bvh "$tmp/x.bvh"
check "synth a run" 0 "$bin" synth --style run --cycles 4 -o "$tmp/run.bvh"
check "check a run" 0 "$bin" check "$tmp/run.bvh" --json
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); m=d["metrics"]; assert d["plausible"] and m["flight_frac"]>0.05 and m["airborne_frac"]==0, m' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL a run's flight is not flight"; cat "$tmp/out"; fi
check "info a run" 0 "$bin" info --json "$tmp/run.bvh"
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["run"] and d["flight_fraction"]>0.02 and d["duty_factor"]<0.5, d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL info does not see the run's flight"; cat "$tmp/out"; fi
# A jog's flight is low (its feet stay within the contact height) but neither foot is planted.
check "synth a jog" 0 "$bin" synth --style jog --cycles 4 -o "$tmp/jog.bvh"
check "info a jog" 0 "$bin" info --json "$tmp/jog.bvh"
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["run"] and d["flight_fraction"]>0.05, d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL info does not see the jog's flight"; cat "$tmp/out"; fi
check "info a walk" 0 "$bin" info --json "$tmp/walk.bvh"
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert not d["run"] and d["flight_fraction"]==0 and d["duty_factor"]>0.55, d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL info sees flight in a walk"; cat "$tmp/out"; fi
# A run is fitted in the run form (16 x 8) unless the form is given, and its model is a plausible run.
check "fit a run" 0 "$bin" fit "$tmp/run.bvh" -o "$tmp/runset.json" --json
if python3 -c 'import json,sys; g=json.load(open(sys.argv[1]))["gaits"][0]; assert g["run_form"] and g["pcs"]==16 and g["harmonics"]==8, g' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL a run not fitted in the run form"; cat "$tmp/out"; fi
check "check a fitted run" 0 "$bin" check "$tmp/runset.json" --weights run=1 --cycles 4
check "fit a run, form given" 0 "$bin" fit "$tmp/run.bvh" -o "$tmp/runset3.json" --harmonics 3 --json
if python3 -c 'import json,sys; g=json.load(open(sys.argv[1]))["gaits"][0]; assert not g["run_form"] and g["pcs"]==8 and g["harmonics"]==3, g' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL a given form not kept"; cat "$tmp/out"; fi
check "synth without -o" 2 "$bin" synth

# fit and blend.
for sub in fit blend; do check "$sub --help" 0 "$bin" "$sub" --help; done
check "fit two styles" 0 "$bin" fit "$clips/dataset-2_walk_normal_001.bvh" "$clips/dataset-2_walk_elderly_001.bvh" -o "$tmp/set.json" --json
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); g=d["gaits"]; assert [x["name"] for x in g]==["normal","elderly"]; assert all(0.9<x["period_s"]<1.3 and x["variance_explained"]>0.8 and x["fit_r2"]>0.3 and x["compression_ratio"]>10 and x["rms_angle_error_deg"]<12 and x["rms_position_error_m"]<0.2 and x["speed_mps"]>0.5 and x["frequency_hz"]>0.7 for x in g), g' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL fit --json fields"; cat "$tmp/out"; fi
check "blend to bvh" 0 "$bin" blend "$tmp/set.json" --weights normal=0.5,elderly=0.5 --bvh "$tmp/blend.bvh" --cycles 3 --fps 30 -o "$tmp/blend.json"
check "info blend bvh" 0 "$bin" info --json "$tmp/blend.bvh"
check "blend of the blend set" 0 "$bin" blend "$tmp/blend.json" --weights blend=1
check "extrapolate" 0 "$bin" blend "$tmp/set.json" --weights elderly=2.5 --bvh "$tmp/x.bvh"
# crowd: the evaluator against the naive per-gait baseline, bad input refused.
check "crowd --help" 0 "$bin" crowd --help
check "crowd without weights" 2 "$bin" crowd "$tmp/set.json"
one_line_error "crowd mode message" "exactly one of --weights and --random"
check "crowd unknown gait" 2 "$bin" crowd "$tmp/set.json" --weights tired=1
one_line_error "crowd unknown gait message" "unknown gait 'tired'"
check "crowd no characters" 2 "$bin" crowd "$tmp/set.json" --random --characters 0
check "crowd bad range" 2 "$bin" crowd "$tmp/set.json" --random --range 2:1
check "crowd random" 0 "$bin" crowd "$tmp/set.json" --random --characters 200 --seconds 0.5 --json
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["characters"]==200 and d["gaits"]==2 and d["frames"]==30 and d["poses_per_s"]>d["baseline_poses_per_s"]>0 and d["max_angle_vs_baseline_rad"]<1e-4, d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL crowd --json fields"; cat "$tmp/out"; fi
check "crowd one blend" 0 "$bin" crowd "$tmp/set.json" --weights elderly=1.5 --characters 100 --seconds 0.2
grep -qE '^crowd: 100 characters x 12 frames .* 2 gaits, 1 shared series \([0-9]+ B/character\): .* poses/s' "$tmp/out" && ok || bad "crowd summary line: $(cat "$tmp/out")"
check "crowd one blend, own series" 0 "$bin" crowd "$tmp/set.json" --weights elderly=1.5 --characters 100 --seconds 0.2 --own-series
grep -qE ' 2 gaits, a series each \([0-9]+ B/character\): ' "$tmp/out" && ok || bad "crowd own-series line: $(cat "$tmp/out")"
# 8 shared blends over 3000 characters: 24 B each plus 9 tables (~170 KB each here), far below a
# series each (~1.9 KB).
check "crowd shared blends" 0 "$bin" crowd "$tmp/set.json" --random --blends 8 --characters 3000 --seconds 0.1 --json
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["shared_series"]==8 and d["bytes_per_character"]<1000 and d["max_angle_vs_baseline_rad"]<1e-4, d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL crowd --blends fields"; cat "$tmp/out"; fi
check "crowd blends without random" 2 "$bin" crowd "$tmp/set.json" --weights elderly=1 --blends 3
one_line_error "crowd blends message" "--blends needs --random"
check "blend unknown gait" 2 "$bin" blend "$tmp/set.json" --weights tired=1
one_line_error "unknown gait message" "unknown gait 'tired' \\(the set has: normal, elderly\\)"
check "blend bad weight" 2 "$bin" blend "$tmp/set.json" --weights normal=abc
check "blend not a set" 2 "$bin" blend "$good" --weights normal=1
one_line_error "not a set message" "not valid JSON"
head -c 6000 "$good" >"$tmp/short.bvh"
sed -i '/^Frames:/,$d' "$tmp/short.bvh"
printf 'Frames: 0\nFrame Time: 0.0333333\n' >>"$tmp/short.bvh"
check "fit a clip without frames" 2 "$bin" fit "$tmp/short.bvh" -o "$tmp/none.json"
one_line_error "no frames message" "short.bvh: clip of 0 frames has no gait to find"
awk '/^Frames:/ {print "Frames:\t40"; next} {print} /^Frame Time:/ {n = NR} n && NR >= n + 40 {exit}' "$good" >"$tmp/40frames.bvh"
check "fit a 1.3 s clip" 2 "$bin" fit "$tmp/40frames.bvh" -o "$tmp/none.json"
one_line_error "short clip message" "40frames.bvh: no walking or running found \\(fewer than two steady steps\\): 0-39 "
# Clips of one style (same name) are fitted together into one gait.
check "fit two clips of one style" 0 "$bin" fit "$good" "$clips/dataset-2_walk_normal_002.bvh" -o "$tmp/pair.json" --json
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); g=d["gaits"]; assert len(g)==1 and g[0]["name"]=="normal" and len(g[0]["files"])==2 and g[0]["fit_r2"]>0.5, d' "$tmp/out"; then
  passed=$((passed + 1))
else
  failed=$((failed + 1)); echo "FAIL pair fitted as one gait"; cat "$tmp/out"
fi
check "fit synth walk" 0 "$bin" fit "$tmp/walk.bvh" -o "$tmp/walkset.json"
check "fit one name on two skeletons" 2 "$bin" fit "$good" "$tmp/walk.bvh" --name normal --name normal -o "$tmp/mixed.json"
one_line_error "two skeletons message" "gait 'normal': [^ ]*walk.bvh: skeleton differs"

# What is exported is what was judged, on real data: a line sweep between two styles (four takes
# each), its plausible rows exported, and every file checked back as a clip is plausible too.
check "fit normal and active" 0 "$bin" fit "$clips"/dataset-2_walk_normal_00?.bvh "$clips"/dataset-2_walk_active_00?.bvh \
  --name normal normal normal normal active active active active -o "$tmp/na.json"
run "sweep normal:active" "0|1" "$bin" sweep "$tmp/na.json" --line normal:active --range -0.5:1.5 --step 0.5 --cycles 4 --quiet -o "$tmp/na.csv"
check "export the line" 0 "$bin" export "$tmp/na.csv" --plausible -o "$tmp/naexp" --set "$tmp/na.json" --cycles 4
# Under the sanitizers (GAITSPACE_SANITIZED) the first file only: each check costs ~20 s there and
# runs the code the first one ran.
exported=0
for f in "$tmp"/naexp/blend_*.bvh; do
  [[ -e $f ]] || continue
  exported=$((exported + 1))
  [[ -n ${GAITSPACE_SANITIZED:-} && $exported -gt 1 ]] && continue
  check "check exported $(basename "$f")" 0 "$bin" check "$f"
done
(( exported >= 3 )) && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL only $exported blends exported"; }

# Several clips with one that holds no gait: it is named and left out, the rest is fitted (exit 1);
# --strict makes it an error (exit 2).
check "fit with a clip left out" 1 "$bin" fit "$good" "$tmp/40frames.bvh" -o "$tmp/left.json" --json
if grep -q "40frames.bvh: left out: no walking" "$tmp/err" && [[ -s $tmp/left.json ]] &&
   python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["gaits"])==1 and d["left_out"][0].endswith("40frames.bvh"), d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL fit with a clip left out"; cat "$tmp/err"; fi
check "fit --strict with a clip without a gait" 2 "$bin" fit "$good" "$tmp/40frames.bvh" -o "$tmp/strict.json" --strict
one_line_error "strict message" "40frames.bvh: no walking or running found"
# The long CMU take: standing, walking, a turn-around and a stop; info lists the segments and the parts left out.
cmu=$(dirname "$clips")/cmu-142/142_03.bvh
check "info cmu take" 0 "$bin" info --json "$cmu"
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["segment"]["num_cycles"]>=2 and len(d["segments"])>=2 and any("standing" in p["why"] for p in d["left_out"]) and any("turn" in p["why"] for p in d["left_out"]) and sum(s["chosen"] for s in d["segments"])==1, d' "$tmp/out"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL info of the CMU take"; cat "$tmp/out"; fi
check "fit cmu take" 0 "$bin" fit "$cmu" -o "$tmp/cmu.json"
check "info --speed of a travelling clip" 2 "$bin" info "$good" --speed 1.2
one_line_error "speed message" "normal_001.bvh: --speed is for clips that walk in place"
check "info --segment beyond the segments" 2 "$bin" info "$good" --segment 9
check "check --segment of a set" 2 "$bin" check "$tmp/set.json" --weights normal=1 --segment 1

# check: verdicts, exit codes 0 / 1 / 2, JSON, thresholds, trace.
check "check a real clip" 0 "$bin" check "$good" --json --cycles 4
if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["plausible"] is True and d["verdict"]=="plausible" and d["reasons"]==[] and 0<=d["metrics"]["id_residual_mean_bw"]<0.1 and "penetration_m" in d["metrics"], d
b=d["body"]; assert abs(b["floor_m"])<0.05 and len(b["feet"])==2 and [f["side"] for f in b["feet"]]==["left","right"], b
for f in b["feet"]: assert 0.15<f["footprint_m"]<0.35 and len(f["boxes"])==2 and all(0<x["length_m"]<0.3 and 0<x["width_m"]<0.15 for x in f["boxes"]), f' "$tmp/out"; then
  passed=$((passed + 1))
else
  failed=$((failed + 1)); echo "FAIL check json"; cat "$tmp/out"
fi
"$make_edits" "$good" "$tmp" || { failed=$((failed + 1)); echo "FAIL make_edits"; }
check "check a raised clip" 1 "$bin" check "$tmp/dataset-2_walk_normal_001_raised15cm.bvh" --cycles 4
grep -q "reason: float_m" "$tmp/out" && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL raised reason"; cat "$tmp/out"; }
grep -q "reason: assist_force_mean_bw" "$tmp/out" && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL raised forward reason"; cat "$tmp/out"; }
check "check a sped-up clip" 1 "$bin" check "$tmp/dataset-2_walk_normal_001_fast2x.bvh" --json --cycles 4
grep -q '"verdict": "implausible"' "$tmp/out" && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL fast verdict"; }
printf '[float_m]\nmax = "off"\n[airborne_frac]\nmax = "off"\n[id_residual_mean_bw]\nmax = 2\n[id_residual_p95_bw]\nmax = 3\n[assist_force_mean_bw]\nmax = 2\n[assist_force_p95_bw]\nmax = "off"\n' >"$tmp/loose.toml"
check "check with relaxed thresholds" 0 "$bin" check "$tmp/dataset-2_walk_normal_001_raised15cm.bvh" --thresholds "$tmp/loose.toml" --cycles 4
printf '[float_m]\nmaximum = 1\n' >"$tmp/bad.toml"
check "check bad thresholds" 2 "$bin" check "$good" --thresholds "$tmp/bad.toml"
one_line_error "bad thresholds message" "bad.toml:2: float_m.maximum: expected min or max"
check "check print thresholds" 0 "$bin" check --print-thresholds
grep -q '^\[id_residual_mean_bw\]' "$tmp/out" && grep -q '^\[assist_force_mean_bw\]' "$tmp/out" && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL print thresholds"; }
check "check print thresholds, pd" 0 "$bin" check --controller pd --print-thresholds
grep -q '^\[id_residual_mean_bw\]' "$tmp/out" && ! grep -q '^\[assist_force_mean_bw\]' "$tmp/out" && passed=$((passed + 1)) \
  || { failed=$((failed + 1)); echo "FAIL pd thresholds still bound the forward tier"; cat "$tmp/out"; }
check "check trace" 0 "$bin" check "$good" --cycles 2 --controller none --trace "$tmp/trace.csv"
[[ $(head -1 "$tmp/trace.csv") == time_s,contacts,* && $(wc -l <"$tmp/trace.csv") -gt 1000 ]] && passed=$((passed + 1)) \
  || { failed=$((failed + 1)); echo "FAIL trace"; head -2 "$tmp/trace.csv"; }
check "check a set without weights" 2 "$bin" check "$tmp/set.json"
one_line_error "set without weights message" "needs --weights"
check "check a set, unknown gait" 2 "$bin" check "$tmp/set.json" --weights tired=1
check "check weights on a clip" 2 "$bin" check "$good" --weights normal=1
one_line_error "weights on a clip message" "dataset-2_walk_normal_001.bvh: --weights applies to a gait set"
check "check weights on /dev/null" 2 "$bin" check /dev/null --weights normal=1
one_line_error "weights on /dev/null message" "^gaitspace: /dev/null: not a file"
check "check weights on a directory" 2 "$bin" check "$tmp" --weights normal=1
one_line_error "weights on a directory message" ": not a file"
check "check weights far outside" 2 "$bin" check "$tmp/set.json" --weights elderly=1e6
one_line_error "weights far outside message" "stride frequency .* Hz: not a walk"
check "check a missing file" 2 "$bin" check "$tmp/missing.bvh"
one_line_error "missing file message" "missing.bvh"
check "check nothing" 2 "$bin" check
check "check a blend" 1 "$bin" check "$tmp/set.json" --weights normal=-1.5,elderly=2.5 --cycles 3
check "check a 50/50 blend" 0 "$bin" check "$tmp/set.json" --weights normal=0.5,elderly=0.5 --cycles 3
grep -q "^feet clean-up: stance phases" "$tmp/out" && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL clean-up line"; cat "$tmp/out"; }
check "check a blend's raw feet" 0 "$bin" check "$tmp/set.json" --weights normal=0.5,elderly=0.5 --cycles 3 --feet raw --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert "cleanup_foot_shift_m" not in d["metrics"], d' "$tmp/out" \
  && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL --feet raw still cleaned"; }
check "check bad --feet" 2 "$bin" check "$tmp/set.json" --weights normal=1 --feet maybe
check "check with a controller" 0 "$bin" check "$good" --cycles 2 --controller whole_body --json --trace "$tmp/ftrace.csv"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert "forward simulation" in d["tiers"] and d["metrics"]["fell"]==0 and d["metrics"]["assist_force_mean_bw"]>0 and d["metrics"]["saturation_frac"]<1e-3, d' "$tmp/out" \
  && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL forward tier json"; cat "$tmp/out"; }
[[ $(head -1 "$tmp/ftrace.csv") == time_s,root_x,root_y,root_z,com_x,*,lowest_sole_left_m,lowest_sole_right_m && $(wc -l <"$tmp/ftrace.csv") -gt 1000 ]] && passed=$((passed + 1)) \
  || { failed=$((failed + 1)); echo "FAIL forward trace"; head -2 "$tmp/ftrace.csv"; }
check "check with the first contact law" 0 "$bin" check "$good" --cycles 2 --controller whole_body --contact-law hold --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert "forward simulation" in d["tiers"] and d["metrics"]["assist_force_mean_bw"]>0, d' "$tmp/out" \
  && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL hold contact law json"; cat "$tmp/out"; }
check "check unknown contact law" 2 "$bin" check "$good" --controller whole_body --contact-law rigid
one_line_error "unknown contact law message" "contact-law"
check "check unassisted" 0 "$bin" check "$good" --cycles 2 --controller balance_feedback --assist off --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["metrics"]["assist_force_mean_bw"]==0 and d["metrics"]["fall_time_s"]>0, d' "$tmp/out" \
  && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL unassisted json"; cat "$tmp/out"; }
printf '[presets]\nhalf = "normal=0.5,elderly=0.5"\nfar = "normal=-1.5,elderly=2.5"\n' >"$tmp/presets.toml"
check "check presets as JUnit" 1 "$bin" check "$tmp/set.json" --presets "$tmp/presets.toml" --junit "$tmp/junit.xml" --cycles 2
python3 -c 'import sys, xml.dom.minidom as m; d=m.parse(sys.argv[1]); c=d.getElementsByTagName("testcase"); f=d.getElementsByTagName("failure"); assert len(c)==2 and len(f)==1 and f[0].parentNode.getAttribute("name")=="far", d.toxml()' "$tmp/junit.xml" \
  && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL check presets junit"; cat "$tmp/junit.xml"; }
check "check --junit without presets" 2 "$bin" check "$tmp/set.json" --junit "$tmp/j2.xml"
check "check unknown controller" 2 "$bin" check "$good" --controller mpc
one_line_error "unknown controller message" "controller"

echo "$passed passed, $failed failed"
[[ $failed == 0 ]]
