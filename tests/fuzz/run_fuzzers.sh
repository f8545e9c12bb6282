#!/usr/bin/env bash
# Runs every libFuzzer target for a bounded time each, seeded from tests/fuzz/corpus/<target>/
# plus real files made or found at run time: the shipped walks and (if present) shared clips
# for BVH, sets fitted from the shipped walks, the shipped experiment configs and thresholds,
# a sweep's results CSV. A crash, leak, timeout (10 s per input) or allocation over 1 GiB fails
# the run and leaves the reproducer in the work folder.
#
# Usage: run_fuzzers.sh FUZZ_BIN_DIR GAITSPACE SECONDS_EACH [SHARED_DATA]
set -euo pipefail
bin=$(cd "$1" && pwd) gaitspace=$(realpath "$2") seconds=$3 shared=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=$(mktemp -d)
echo "fuzz work folder: $work"

format() { local f=${1%_fuzz}; echo "${f%_parser}"; }  # bvh_parser_fuzz -> bvh: its corpus/ and dict/ name

seed() {  # seed TARGET FILES...: the committed seeds plus FILES
  local dir="$work/$1"
  mkdir -p "$dir"
  cp "$here/corpus/$(format "$1")"/* "$dir"/ 2>/dev/null || true
  shift
  for f in "$@"; do [[ -f $f ]] && cp "$f" "$dir/"; done
  return 0
}

# Real inputs, made with the release binary from the shipped walks.
gen="$work/gen"
mkdir -p "$gen"
"$gaitspace" fit "$root/data/walk_normal.bvh" --pcs 2 --harmonics 1 -o "$gen/one_small.json" >/dev/null
"$gaitspace" fit "$root/data/walk_normal.bvh" "$root/data/walk_tired.bvh" -o "$gen/pair.json" >/dev/null
"$gaitspace" sweep "$gen/pair.json" --line normal:tired --range 0:1 --step 0.5 --cycles 2 --jobs 1 --quiet \
  -o "$gen/line.csv" >/dev/null || (($? == 1))  # implausible points exit 1; the CSV is what is wanted
"$gaitspace" sweep "$gen/pair.json" --presets "$here/corpus/config_toml/presets.toml" --cycles 2 --jobs 1 --quiet \
  --junit "$gen/presets.xml" >/dev/null || (($? == 1))
head -c 4096 "$gen/line.csv" > "$gen/line_head.csv"

shared_clips=()
if [[ -n $shared && -d $shared ]]; then
  mapfile -t shared_clips < <(find "$shared" -name '*.bvh' | sort | awk 'NR % 12 == 1')
fi
seed bvh_parser_fuzz "$root"/data/*.bvh "${shared_clips[@]}"
seed gait_set_json_fuzz "$gen/one_small.json" "$gen/pair.json"
seed config_toml_fuzz "$root"/experiments/*.toml
seed results_csv_fuzz "$gen/line.csv" "$gen/line_head.csv" "$gen/presets.xml.csv"
seed text_fields_fuzz
head -n 1 "$gen/line.csv" | sed 's/^# gaitspace-sweep//' > "$work/text_fields_fuzz/metadata_real.txt"

status=0
for target in bvh_parser_fuzz gait_set_json_fuzz config_toml_fuzz results_csv_fuzz text_fields_fuzz; do
  dict=(-dict="$here/dict/$(format $target).dict")
  echo "--- $target ($seconds s, $(ls "$work/$target" | wc -l) seeds)"
  if ! (cd "$work" && "$bin/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 "${dict[@]}" "$work/$target" \
        > "$work/$target.log" 2>&1) || ! grep -q 'DONE' "$work/$target.log"; then
    status=1
    tail -n 40 "$work/$target.log"
  else
    grep -E '^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)' "$work/$target.log" || tail -n 3 "$work/$target.log"
  fi
done
exit $status
