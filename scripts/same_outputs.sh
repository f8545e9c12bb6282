#!/usr/bin/env bash
# Shows that a change left gaitspace's behaviour alone (issue 15, "behaviour unchanged, and
# shown"): runs two builds of the `gaitspace` binary on the same inputs and compares what they
# write, byte for byte: `check --json` of real clips and blends (every tier, and with
# --controller none / --feet raw), sweep CSVs (line, grid, presets, limits; forward tier on and off),
# `fit` of real takes, `blend --bvh`, `export`, the demo's output and files, every weight shape
# through sweep, plot, report and experiment, and every --help text. A --help of the
# new build may add lines (new flags) but not lose or change one.
#
# Usage: scripts/same_outputs.sh OLD/gaitspace NEW/gaitspace [SHARED_DATA]   (about 2 minutes)
# Exit 0 when every output agrees; 1 with the differences listed.
set -euo pipefail
old=$(realpath "$1") new=$(realpath "$2")
data=$(realpath "${3:-$(dirname "$0")/../../shared/data}")
[[ -x $old && -x $new ]] || { echo "usage: $0 OLD/gaitspace NEW/gaitspace [SHARED_DATA]" >&2; exit 2; }
for d in bandai-namco-walk bandai-namco-walk-dataset-1 cmu-142; do
  [[ -d $data/$d ]] || { echo "$0: $data/$d is missing" >&2; exit 2; }
done
work=$(mktemp -d)
trap '[[ -n ${KEEP_WORK:-} ]] || rm -rf "$work"' EXIT
b2=$data/bandai-namco-walk b1=$data/bandai-namco-walk-dataset-1
cmu=$(ls "$data"/cmu-142/*.bvh | head -1)

# Runs one command line with each binary in its own folder (relative output paths land there);
# stdout, stderr and the exit code are kept.
run() {
  local name=$1; shift
  for side in old new; do
    local bin=$old; [[ $side == new ]] && bin=$new
    mkdir -p "$work/$side"
    (cd "$work/$side" && { "$bin" "$@" >"$name.out" 2>"$name.err"; echo $? >"$name.rc"; } || true)
  done
}

# Gait sets both binaries judge: a fit of shared takes (made by the old binary, so both read the
# same bytes) and the demo's walker set.
"$old" fit "$b2"/dataset-2_walk_normal_001.bvh "$b2"/dataset-2_walk_exhausted_001.bvh \
  "$b2"/dataset-2_walk_youthful_001.bvh -o "$work/real.json" >/dev/null
"$old" demo -o "$work/demo_set" >/dev/null
set=$work/real.json walker=$work/demo_set/walks.json
names=$(python3 -c 'import json,sys; print(",".join(g["name"] for g in json.load(open(sys.argv[1]))["gaits"]))' "$set")
g0=${names%%,*} rest=${names#*,} g1=${rest%%,*}

run fit_b2 fit "$b2"/dataset-2_walk_elderly_001.bvh "$b2"/dataset-2_walk_active_003.bvh -o fit_b2.json --json
run fit_b1 fit "$b1"/dataset-1_walk_happy_002.bvh -o fit_b1.json --json
run fit_cmu fit "$cmu" -o fit_cmu.json --json
run check_clip_b2 check --json "$b2"/dataset-2_walk_elderly_004.bvh
run check_clip_b1 check --json "$b1"/dataset-1_walk_old_002.bvh --cycles 4
run check_clip_cmu check --json "$cmu" --cycles 4 --controller none
run check_clip_text check "$b2"/dataset-2_walk_active_002.bvh --cycles 4
run check_blend check --json "$set" --weights "$g0=0.5,$g1=0.5" --cycles 4
run check_extrap check --json "$set" --weights "$g1=2" --cycles 4
run check_raw check --json "$set" --weights "$g0=1.5" --feet raw --controller none
run check_mass check --json "$walker" --weights tired=2 --mass 90 --cycles 4
run check_trace check "$walker" --weights proud=1.5 --cycles 3 --trace trace.csv
run check_bad_weights check "$set" --weights nobody=1
run sweep_line sweep "$set" --line "$g0:$g1" --range -0.5:1.5 --step 0.5 --cycles 3 -o line.csv --jobs 2 --quiet
run sweep_grid sweep "$walker" --grid tired,proud --range -1:2 --step 1 --cycles 3 --controller none -o grid.csv --jobs 2 --quiet
printf '[presets]\nhalf = "%s=0.5,%s=0.5"\nfar = "%s=2.5"\n' "$g0" "$g1" "$g1" >"$work/presets.toml"
run sweep_presets sweep "$set" --presets "$work/presets.toml" --cycles 3 -o presets.csv --junit presets.xml --jobs 2 --quiet
run sweep_limits sweep "$walker" --limits --max-weight 1.5 --tolerance 0.25 --cycles 2 --controller none -o limits.csv --jobs 2 --quiet
run blend_bvh blend "$set" --weights "$g1=1.5" --bvh blend.bvh
run export export "$work/old/grid.csv" --plausible --set "$walker" -o exported --cycles 2
run demo demo -o demo
# Every weight shape (experiments/weight_shape.h) through sweep, plot, report and experiment.
run sweep_direction sweep "$walker" --direction proud --range -1:2 --step 1 --cycles 2 --controller none -o dir.csv --jobs 2 --quiet
run sweep_samples sweep "$walker" --samples 4 --range -1:2 --cycles 2 --controller none -o samples.csv --jobs 2 --quiet
run sweep_bad_shape sweep "$walker" --line tired:sleepy --range 0:1 --step 1 -o bad.csv --quiet
run plot_detect plot line.csv --metric id_residual_mean_bw -o plot_detect.svg
run plot_line plot line.csv --metric id_residual_mean_bw --line "$g1:$g0" -o plot_line.svg
run plot_grid plot grid.csv --metric id_loaded_slide_m_per_m --grid proud,tired -o plot_grid.png
run plot_direction plot limits.csv --metric id_residual_mean_bw --direction tired -o plot_direction.svg
run plot_samples plot samples.csv --metric id_residual_mean_bw -o plot_samples.svg
run plot_unknown plot line.csv --metric id_residual_mean_bw --line "$g0:nobody" -o plot_unknown.svg
run report_grid report grid.csv "$walker" -o report_grid.html --thumbnails 0 --quiet
run report_limits report limits.csv -o report_limits.html --quiet
printf 'name = "shapes"\n[set]\nfile = "%s"\n[sweep]\nmode = "grid"\ngaits = ["proud", "tired"]\nrange = [-1.0, 1.0]\nstep = 1.0\ncycles = 2\njobs = 2\ncontroller = "none"\n[plots]\nmetrics = ["id_residual_mean_bw"]\nformats = ["svg", "png"]\n' "$walker" >"$work/shapes.toml"
run experiment_grid experiment "$work/shapes.toml" -o experiment_grid
printf 'name = "bad"\n[set]\nfile = "%s"\n[sweep]\nmode = "circle"\n' "$walker" >"$work/bad.toml"
run experiment_bad_mode experiment "$work/bad.toml" -o experiment_bad

# --help of the tool and of every subcommand.
subcommands=$("$old" --help | awk '/^SUBCOMMANDS:/{on=1; next} on && NF {print $1}')
run help --help
for s in $subcommands; do run "help_$s" "$s" --help; done

wall_time_blanked() {
  case $1 in
    *.png) cat "$1" ;;
    *) sed -E -e '/"wall_time_s"/d' -e 's/[0-9.]+ s on [0-9]+ jobs/T s on N jobs/' "$1" ;;
  esac
}

status=0
cd "$work/old"
for f in $(find . -type f | sort); do
  n=$work/new/$f
  case $f in
    ./help*.out)
      # Every line of the old help is in the new one, in order (added flags only).
      if ! python3 - "$f" "$n" <<'EOF'
import sys
old = open(sys.argv[1]).read().splitlines()
new = open(sys.argv[2]).read().splitlines()
it = iter(new)
missing = [line for line in old if not any(line == n for n in it)]
sys.exit(1 if missing else 0)
EOF
      then echo "DIFFERS (--help lost or changed a line): $f"; { diff "$f" "$n" | head -20 || true; }; status=1; fi ;;
    ./experiment*)
      # An experiment reports its sweep's wall time (summary.json, report.md, its output): the one
      # thing that differs from run to run, so it is blanked out on both sides.
      if ! cmp -s <(wall_time_blanked "$f") <(wall_time_blanked "$n"); then
        echo "DIFFERS: $f"; { diff <(wall_time_blanked "$f") <(wall_time_blanked "$n") | head -20 || true; }; status=1; fi ;;
    *)
      if ! cmp -s "$f" "$n"; then echo "DIFFERS: $f"; { diff <(head -c 4000 "$f") <(head -c 4000 "$n") | head -20 || true; }; status=1; fi ;;
  esac
done
for f in $(cd "$work/new" && find . -type f | sort); do
  [[ -e $work/old/$f ]] || { echo "NEW FILE (not in the old build's output): $f"; status=1; }
done
count=$(find "$work/old" -type f | wc -l)
[[ $status == 0 ]] && echo "same outputs: $count files byte-identical (help: old lines kept)"
exit $status
