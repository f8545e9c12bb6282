#!/usr/bin/env bash
# The sweep's outputs on the real binary (issue 5 items 4-8): --shard + merge equal an
# unsharded run byte for byte, plot writes well-formed SVG and a PNG, export writes the
# plausible blends with the weights and metrics they were chosen on, --presets writes
# well-formed JUnit XML, experiment runs a config; every bad input is one line and exit 2.
# Usage: sweep_outputs_test.sh PATH/TO/gaitspace REPO_DATA_DIR
# shellcheck source=sweep_test_lib.sh
source "$(dirname "$0")/sweep_test_lib.sh"
check() {  # check NAME PYTHON-EXPRESSION-SCRIPT ARGS...
  local name=$1 script=$2
  shift 2
  python3 -c "$script" "$@" && ok || bad "$name"
}

run "fit" 0 "$bin" fit "$data/walk_normal.bvh" "$data/walk_tired.bvh" --name normal --name tired -o "$tmp/set.json"
line=("$bin" sweep "$tmp/set.json" --line normal:tired --range -0.5:2.5 --step 0.375 --cycles 1 --quiet)  # 9 points

# Shards merged == unsharded, byte for byte.
run "unsharded" "0|1" "${line[@]}" -o "$tmp/full.csv"
run "shard 1/2" "0|1" "${line[@]}" --shard 1/2 -o "$tmp/s1.csv"
run "shard 0/2" "0|1" "${line[@]}" --shard 0/2 --jobs 1 -o "$tmp/s0.csv"
[[ $(grep -vc '^#' "$tmp/s1.csv") == 5 ]] && ok || bad "shard 1/2 should hold 4 rows + header"
run "merge" 0 "$bin" merge "$tmp/s1.csv" "$tmp/s0.csv" -o "$tmp/merged.csv"
cmp -s "$tmp/full.csv" "$tmp/merged.csv" && ok || { bad "merged shards differ from the unsharded run"; diff "$tmp/full.csv" "$tmp/merged.csv" | head; }
run "merge duplicate" 2 "$bin" merge "$tmp/s0.csv" "$tmp/s0.csv" -o "$tmp/dup.csv"
one_line_error "merge duplicate" "s0.csv: id 0 is also in .*s0.csv"
run "merge missing shard" 2 "$bin" merge "$tmp/s1.csv" -o "$tmp/miss.csv"
one_line_error "merge missing shard" "id 0 is in none of the inputs"
run "shard other cycles" "0|1" "$bin" sweep "$tmp/set.json" --line normal:tired --range -0.5:2.5 --step 0.375 --cycles 2 --quiet --shard 1/2 -o "$tmp/c2.csv"
run "merge other cycles" 2 "$bin" merge "$tmp/s0.csv" "$tmp/c2.csv" -o "$tmp/mix.csv"
one_line_error "merge other cycles" "c2.csv: --cycles differs"
run "merge onto existing" 2 "$bin" merge "$tmp/s1.csv" "$tmp/s0.csv" -o "$tmp/merged.csv"
run "bad shard" 2 "${line[@]}" --shard 2/2 -o "$tmp/x.csv"
one_line_error "bad shard" "--shard: '2/2' needs 0 <= i < N"
run "shard with limits" 2 "$bin" sweep "$tmp/set.json" --limits --shard 0/2 -o "$tmp/x.csv"
one_line_error "shard with limits" "--shard does not apply to --limits"

# Plots: a curve (1-D detected), SVG well-formed, PNG a PNG; a grid as a heat map.
run "plot svg" 0 "$bin" plot "$tmp/full.csv" --metric id_residual_mean_bw -o "$tmp/line.svg"
grep -q "curve along w_tired" "$tmp/out" && ok || bad "plot did not detect the line: $(cat "$tmp/out")"
check "svg well-formed" 'import sys, xml.dom.minidom as m; d = m.parse(sys.argv[1]); assert d.documentElement.tagName == "svg"' "$tmp/line.svg"
grep -q "id_residual_mean_bw (bw)" "$tmp/line.svg" && grep -q "max 0.1" "$tmp/line.svg" && ok || bad "curve lacks the metric's unit or its threshold"
run "plot png" 0 "$bin" plot "$tmp/full.csv" --metric skate_m_per_m -o "$tmp/line.png"
check "png signature" 'import sys; assert open(sys.argv[1], "rb").read(8) == b"\x89PNG\r\n\x1a\n"' "$tmp/line.png"
run "grid sweep" "0|1" "$bin" sweep "$tmp/set.json" --grid normal,tired --range 0:1 --step 0.5 --cycles 1 --quiet -o "$tmp/grid.csv"
run "plot grid" 0 "$bin" plot "$tmp/grid.csv" --metric skate_m_per_m -o "$tmp/grid.svg"
grep -q "heat map over grid normal,tired, 9 points" "$tmp/out" && ok || bad "plot did not detect the grid: $(cat "$tmp/out")"
check "heat map well-formed" 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1])' "$tmp/grid.svg"
run "plot unknown metric" 2 "$bin" plot "$tmp/full.csv" --metric speed -o "$tmp/x.svg"
one_line_error "plot unknown metric" "--metric: unknown metric 'speed'"
run "plot bad extension" 2 "$bin" plot "$tmp/full.csv" --metric skate_m_per_m -o "$tmp/x.gif"
one_line_error "plot bad extension" "x.gif: the plot's file must end in .svg or .png"
run "plot missing csv" 2 "$bin" plot "$tmp/none.csv" --metric skate_m_per_m
one_line_error "plot missing csv" "none.csv: cannot read"

# Export: every plausible row as BVH, recorded with its weights and metrics.
run "export" 0 "$bin" export "$tmp/full.csv" --plausible -o "$tmp/exp" --set "$tmp/set.json" --cycles 1
check "export selection" '
import csv, glob, json, os, sys
sel = json.load(open(sys.argv[1] + "/selection.json"))
rows = [r for r in csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith("#"))]
plausible = [r for r in rows if r["verdict"] == "plausible"]
assert sel["exported"] == len(plausible) == len(sel["blends"]), (sel["exported"], len(plausible))
assert len(glob.glob(sys.argv[1] + "/*.bvh")) == len(plausible)
for b, r in zip(sel["blends"], plausible):
    assert b["key"] == r["key"] and b["weights"]["tired"] == float(r["w_tired"]) and b["margin"] >= 0
    assert b["metrics"]["skate_m_per_m"] == float(r["skate_m_per_m"])
assert (len(plausible) == 0) or os.path.exists(sys.argv[1] + "/set.json")
' "$tmp/exp" "$tmp/full.csv"
# What was exported is what was judged: every exported file, checked as a clip, is plausible
# (under the sanitizers, GAITSPACE_SANITIZED, the first only: the others run the same code).
for f in "$tmp"/exp/blend_*.bvh; do
  [[ -e $f ]] || continue
  run "check exported $(basename "$f")" 0 "$bin" check "$f"
  [[ -n ${GAITSPACE_SANITIZED:-} ]] && break
done
# A sweep judged with raw feet exports raw feet (the motion it judged): each file is `blend --feet raw`'s.
run "raw-feet sweep" "0|1" "$bin" sweep "$tmp/set.json" --line normal:tired --range 0:1 --step 1 --cycles 1 --controller none --feet raw --quiet -o "$tmp/raw.csv"
run "export raw" 0 "$bin" export "$tmp/raw.csv" --plausible -o "$tmp/exp_raw" --set "$tmp/set.json" --cycles 1
check "export raw feet" 'import json, sys; d = json.load(open(sys.argv[1])); assert d["blends"] and all(b["feet"] == "raw" for b in d["blends"]), d["blends"]' "$tmp/exp_raw/selection.json"
first_raw=$(python3 -c 'import json, sys; b = json.load(open(sys.argv[1]))["blends"][0]; print(b["bvh"], b["key"])' "$tmp/exp_raw/selection.json")
run "blend raw" 0 "$bin" blend "$tmp/set.json" --weights "${first_raw#* }" --feet raw --cycles 1 --bvh "$tmp/blend_raw.bvh"
cmp -s "$tmp/exp_raw/${first_raw%% *}" "$tmp/blend_raw.bvh" && ok || bad "export of a raw-feet sweep is not blend --feet raw"
run "export huge margin" 0 "$bin" export "$tmp/full.csv" --plausible --min-margin 2 -o "$tmp/exp2" --set "$tmp/set.json" --cycles 1
check "export none" 'import json, sys; assert json.load(open(sys.argv[1]))["exported"] == 0' "$tmp/exp2/selection.json"
"$bin" fit "$data/walk_normal.bvh" "$data/walk_tired.bvh" --name normal --name tired --pcs 3 -o "$tmp/set3.json" >/dev/null 2>&1
run "export other set" 2 "$bin" export "$tmp/full.csv" --plausible -o "$tmp/exp3" --set "$tmp/set3.json"
one_line_error "export other set" "set3.json: not the gait set .*full.csv was swept with"
run "export without --plausible" 2 "$bin" export "$tmp/full.csv" -o "$tmp/exp3" --set "$tmp/set.json"
one_line_error "export without --plausible" "give --plausible"

# Presets for CI: JUnit XML, one test case per preset, exit 1 if any is implausible.
printf '[presets]\nnormal = "normal=1"\nhalf = "normal=0.5,tired=0.5"\n[[preset]]\nname = "tired_far"\nweights = "tired=3"\n' >"$tmp/presets.toml"
"$bin" sweep "$tmp/set.json" --presets "$tmp/presets.toml" --junit "$tmp/ci.xml" --cycles 1 --quiet >"$tmp/out" 2>"$tmp/err"
rc=$?
[[ $rc == 0 || $rc == 1 ]] && ok || { bad "presets: exit $rc"; cat "$tmp/err"; }
check "junit well-formed" '
import csv, sys, xml.dom.minidom as m
d = m.parse(sys.argv[1])
cases = d.getElementsByTagName("testcase")
assert [c.getAttribute("name") for c in cases] == ["half", "normal", "tired_far"], [c.getAttribute("name") for c in cases]
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1] + ".csv") if not l.startswith("#"))]
bad = [r for r in rows if r["verdict"] != "plausible"]
assert len(d.getElementsByTagName("failure")) + len(d.getElementsByTagName("error")) == len(bad)
assert int(sys.argv[2]) == (1 if bad else 0), "exit code"
for c, r in zip(cases, rows):
    f = c.getElementsByTagName("failure")
    if f: assert f[0].firstChild.data.strip().split("\n")[0] == r["reasons"].split("; ")[0]
' "$tmp/ci.xml" "$rc"
run "presets again (CI re-run)" "0|1" "$bin" sweep "$tmp/set.json" --presets "$tmp/presets.toml" --junit "$tmp/ci.xml" --cycles 1 --quiet
printf '[presets]\nx = "sleepy=1"\n' >"$tmp/bad.toml"
run "bad preset" 2 "$bin" sweep "$tmp/set.json" --presets "$tmp/bad.toml" --junit "$tmp/bad.xml"
one_line_error "bad preset" "bad.toml:2: preset 'x': unknown gait 'sleepy'"
run "--junit without --presets" 2 "${line[@]}" --junit "$tmp/x.xml" -o "$tmp/x.csv"
one_line_error "--junit without --presets" "--junit needs --presets"

# An experiment config: set file, line sweep, plot, export, report.
cat >"$tmp/e.toml" <<TOML
name = "tiny"
[set]
file = "set.json"
[sweep]
mode = "line"
gaits = ["normal", "tired"]
range = [0.0, 2.0]
step = 1.0
cycles = 1
[plots]
metrics = ["skate_m_per_m"]
formats = ["svg", "png"]
[export]
cycles = 1
TOML
run "experiment" 0 "$bin" experiment "$tmp/e.toml" -o "$tmp/eout"
[[ -f $tmp/eout/report.md && -f $tmp/eout/skate_m_per_m.svg && -f $tmp/eout/skate_m_per_m.png && -f $tmp/eout/export/selection.json ]] && ok || bad "experiment outputs missing: $(ls "$tmp/eout")"
check "experiment log" 'import json, sys; d = json.load(open(sys.argv[1])); assert [s["step"] for s in d["steps"]] == ["sweep", "plot", "plot", "export"], d' "$tmp/eout/experiment.json"
run "experiment again resumes" 0 "$bin" experiment "$tmp/e.toml" -o "$tmp/eout"
grep -q "0 rollouts in this run, 3 resumed" "$tmp/eout/report.md" && ok || bad "the re-run did not resume: $(grep Points "$tmp/eout/report.md")"
printf 'name = "x"\n[set]\nfile = "set.json"\n[sweep]\nmode = "limits"\ncycle = 2\n' >"$tmp/bad_e.toml"
run "bad experiment" 2 "$bin" experiment "$tmp/bad_e.toml" -o "$tmp/eout2"
one_line_error "bad experiment" "bad_e.toml:6: unknown key 'sweep.cycle'"

echo "sweep outputs cli: $passed passed, $failed failed"
((failed == 0))
