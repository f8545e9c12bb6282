#!/usr/bin/env bash
# gaitspace sweep on the real binary (issue 5, "nothing lost"): a run killed with -9 after some
# rows (its last row torn as if killed mid-write) and resumed, and a run stopped with SIGINT and
# resumed, both end with the same bytes as an uninterrupted run; with other --jobs too. Plus
# the sweep's one-line errors and exit codes (DESIGN §5).
# Usage: sweep_resume_test.sh PATH/TO/gaitspace REPO_DATA_DIR
# shellcheck source=sweep_test_lib.sh
source "$(dirname "$0")/sweep_test_lib.sh"
rows() { [[ -f $1 ]] && echo $(($(grep -vc '^#' "$1") - 1)) || echo 0; }  # not the metadata line or header
wait_rows() {  # wait_rows FILE N PID: until FILE has N complete rows or PID is gone
  for _ in $(seq 1 1200); do
    (($(rows "$1") >= $2)) && return 0
    kill -0 "$3" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}

run "fit walker set" 0 "$bin" fit "$data/walk_normal.bvh" "$data/walk_tired.bvh" --name normal --name tired -o "$tmp/set.json"
run "fit other set" 0 "$bin" fit "$data/walk_normal.bvh" "$data/walk_proud.bvh" --name normal --name proud -o "$tmp/other.json"
# Resume, kill and refusal mechanics: the kinematic and inverse-dynamics tiers suffice (the forward
# tier's rows are the same bytes at any job count: SweepTest and sweep_mpi_test.sh).
sweep=("$bin" sweep "$tmp/set.json" --line normal:tired --range -0.5:2 --step 0.125 --cycles 2 --controller none --quiet)  # 21 points

run "sweep --help" 0 "$bin" sweep --help
run "uninterrupted" "0|1" "${sweep[@]}" --jobs 2 -o "$tmp/full.csv" --summary "$tmp/full.json"
[[ $(rows "$tmp/full.csv") == 21 ]] && ok || bad "uninterrupted run has $(rows "$tmp/full.csv") rows, expected 21"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["points"]==21 and d["rollouts"]==21 and d["mode"]=="line" and 0<=d["plausible_fraction"]<=1, d' "$tmp/full.json" && ok || bad "summary fields"

# kill -9 once two rows are on disk, tear the last line as a mid-write kill would, resume.
"${sweep[@]}" --jobs 2 -o "$tmp/killed.csv" >/dev/null 2>&1 &
pid=$!
if wait_rows "$tmp/killed.csv" 2 $pid; then
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  n=$(rows "$tmp/killed.csv")
  ((n < 21)) && ok || bad "the run finished before it was killed ($n rows)"
  printf '%s' "$(sed -n '$p' "$tmp/full.csv" | cut -c1-20)" >>"$tmp/killed.csv"
  run "resume after kill -9" "0|1" "${sweep[@]}" --jobs 1 -o "$tmp/killed.csv" --resume
  cmp -s "$tmp/full.csv" "$tmp/killed.csv" && ok || { bad "kill -9 + --resume differs from the uninterrupted run"; diff "$tmp/full.csv" "$tmp/killed.csv" | head; }
else
  wait $pid 2>/dev/null
  bad "the run to kill never wrote 2 rows"
fi

# SIGINT: stops taking points, leaves a valid CSV, exits 130 with one line.
"${sweep[@]}" --jobs 2 -o "$tmp/int.csv" >"$tmp/out" 2>"$tmp/err" &
pid=$!
if wait_rows "$tmp/int.csv" 1 $pid; then
  kill -INT $pid
  wait $pid
  got=$?
  if ((got == 130)); then
    ok
    one_line_error "SIGINT message" "stopped by signal.*--resume"
  else
    (($(rows "$tmp/int.csv") == 21)) && echo "note: the run finished before SIGINT arrived" && ok || bad "SIGINT: exit $got, expected 130"
  fi
  run "resume after SIGINT" "0|1" "${sweep[@]}" --jobs 2 -o "$tmp/int.csv" --resume
  cmp -s "$tmp/full.csv" "$tmp/int.csv" && ok || bad "SIGINT + --resume differs from the uninterrupted run"
else
  wait $pid 2>/dev/null
  bad "the run to interrupt never wrote a row"
fi

# A full disk (here a 4 KiB file-size limit: the write fails with EFBIG): the sweep stops at the
# first row it cannot save with one line naming the file, and --resume completes it.
run "file-size limit" 2 bash -c 'ulimit -f 4; exec "$@"' _ "${sweep[@]}" --jobs 2 -o "$tmp/full_disk.csv"
one_line_error "file-size limit" "full_disk.csv: cannot write: File too large"
n=$(rows "$tmp/full_disk.csv")
((n > 0 && n < 21)) && ok || bad "file-size limit: $n rows saved, expected some but not all"
run "resume after the disk filled" "0|1" "${sweep[@]}" --jobs 2 -o "$tmp/full_disk.csv" --resume
cmp -s "$tmp/full.csv" "$tmp/full_disk.csv" && ok || bad "disk full + --resume differs from the uninterrupted run"

# A finished file resumed again evaluates nothing and is unchanged.
cp "$tmp/full.csv" "$tmp/again.csv"
run "resume a finished sweep" "0|1" "${sweep[@]}" -o "$tmp/again.csv" --resume --summary "$tmp/again.json"
cmp -s "$tmp/full.csv" "$tmp/again.csv" && ok || bad "resuming a finished sweep changed it"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["rollouts"]==0 and d["resumed"]==21, d' "$tmp/again.json" && ok || bad "finished resume did rollouts"

# Limits: a small search, resumable too.
run "limits" "0|1" "$bin" sweep "$tmp/set.json" --limits --max-weight 1 --step 0.5 --tolerance 0.25 --cycles 1 --quiet -o "$tmp/lim.csv" --summary "$tmp/lim.json"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); l=d["limits"]; assert [x["ray"] for x in l]==["+normal","-normal","+tired","-tired"] and all(x["status"] and x["samples"] for x in l), d' "$tmp/lim.json" && ok || bad "limits summary"

# Errors: one line naming the file or option, exit 2.
run "existing OUT.csv" 2 "${sweep[@]}" -o "$tmp/full.csv"
one_line_error "existing OUT.csv" "full.csv: exists.*--resume"
run "header mismatch on --resume" 2 "$bin" sweep "$tmp/other.json" --line normal:proud --range 0:1 --step 0.5 --cycles 1 -o "$tmp/full.csv" --resume --quiet
one_line_error "header mismatch" "full.csv:2: the header"
# --resume with options that change results: refused, naming the option.
line_args=("$bin" sweep "$tmp/set.json" --line normal:tired --range -0.5:2 --step 0.125 --controller none --quiet)
run "--cycles differs on --resume" 2 "${line_args[@]}" --cycles 3 -o "$tmp/full.csv" --resume
one_line_error "--cycles differs" "full.csv: --cycles differs from the run that wrote it \\(file 2, this run 3\\)"
printf '[skate_m_per_m]\nmax = 0.5\n' >"$tmp/thr.toml"
run "--thresholds differs on --resume" 2 "${sweep[@]}" -o "$tmp/full.csv" --resume --thresholds "$tmp/thr.toml"
one_line_error "--thresholds differs" "full.csv: --thresholds \\(the threshold table\\) differs"
run "--controller differs on --resume" 2 "$bin" sweep "$tmp/set.json" --line normal:tired --range -0.5:2 --step 0.125 --cycles 2 --quiet -o "$tmp/full.csv" --resume
one_line_error "--controller differs" "full.csv: --controller differs from the run that wrote it \\(file none, this run whole_body\\)"
head -1 "$tmp/full.csv" | grep -q '^# gaitspace-sweep cycles=2 set=fnv1a64:[0-9a-f]\{16\} thresholds=penetration_m:~:0.05|.* controller=none$' && ok || bad "metadata line: $(head -1 "$tmp/full.csv")"
# --mass and --feet are judging flags as in `check`: recorded when not the default, refused on --resume when they differ.
run "--mass differs on --resume" 2 "${sweep[@]}" --mass 80 -o "$tmp/full.csv" --resume
one_line_error "--mass differs" "full.csv: --mass differs from the run that wrote it \\(file none, this run 80\\)"
run "--feet differs on --resume" 2 "${sweep[@]}" --feet raw -o "$tmp/full.csv" --resume
one_line_error "--feet differs" "full.csv: --feet differs from the run that wrote it \\(file none, this run raw\\)"
run "a sweep at 80 kg, raw feet" "0|1" "$bin" sweep "$tmp/set.json" --line normal:tired --range 0:1 --step 1 --cycles 2 --controller none --mass 80 --feet raw --quiet -o "$tmp/heavy.csv"
head -1 "$tmp/heavy.csv" | grep -q ' controller=none mass=80 feet=raw$' && ok || bad "metadata of --mass/--feet: $(head -1 "$tmp/heavy.csv")"
run "other points on --resume" 2 "$bin" sweep "$tmp/set.json" --line tired:normal --range 0:1 --step 0.5 --cycles 2 --controller none -o "$tmp/full.csv" --resume --quiet
one_line_error "other points" "another sweep"
run "unknown gait in --line" 2 "$bin" sweep "$tmp/set.json" --line normal:sleepy --range 0:1 --step 0.5 -o "$tmp/x.csv"
one_line_error "unknown gait" "set.json: --line: unknown gait 'sleepy'"
run "bad range" 2 "$bin" sweep "$tmp/set.json" --line normal:tired --range 2:1 --step 0.5 -o "$tmp/x.csv"
one_line_error "bad range" "--range: .*empty"
run "range not LO:HI" 2 "$bin" sweep "$tmp/set.json" --direction tired --range 2 --step 0.5 -o "$tmp/x.csv"
one_line_error "range not LO:HI" "--range: '2' is not LO:HI"
run "no mode" 2 "$bin" sweep "$tmp/set.json" -o "$tmp/x.csv"
one_line_error "no mode" "exactly one of"
run "two modes" 2 "$bin" sweep "$tmp/set.json" --limits --direction tired --range 0:1 --step 1 -o "$tmp/x.csv"
run "--range with --limits" 2 "$bin" sweep "$tmp/set.json" --limits --range 0:1 -o "$tmp/x.csv"
one_line_error "--range with --limits" "--range does not apply to --limits"
run "unknown origin" 2 "$bin" sweep "$tmp/set.json" --limits --origin sleepy -o "$tmp/x.csv"
one_line_error "unknown origin" "--origin: unknown gait 'sleepy'"
run "missing set" 2 "$bin" sweep "$tmp/none.json" --direction tired --range 0:1 --step 1 -o "$tmp/x.csv"
run "--jobs 0" 2 "${sweep[@]}" --jobs 0 -o "$tmp/x.csv"
[[ ! -e $tmp/x.csv ]] && ok || bad "a refused sweep left $tmp/x.csv"

echo "sweep cli: $passed passed, $failed failed"
((failed == 0))
