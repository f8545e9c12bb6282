#!/usr/bin/env bash
# mpirun -n 2 gaitspace sweep (built with -DGAITSPACE_MPI=ON): two ranks on localhost, one
# shard each, rank 0 merges; the CSV equals a one-process run byte for byte, and the
# modes that cannot be split are refused. A rank killed mid-run (mpirun then stops the other)
# leaves its shard CSVs, which --resume under mpirun completes to the same bytes.
# Usage: sweep_mpi_test.sh PATH/TO/gaitspace REPO_DATA_DIR PATH/TO/mpirun
# shellcheck source=sweep_test_lib.sh
source "$(dirname "$0")/sweep_test_lib.sh"
mpirun=$3
# Root in containers and CI: OpenMPI refuses root unless told; two ranks on a machine of any size.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi=("$mpirun" -n 2 --oversubscribe)

run "fit" 0 "$bin" fit "$data/walk_normal.bvh" "$data/walk_tired.bvh" --name normal --name tired -o "$tmp/set.json"
line=(sweep "$tmp/set.json" --line normal:tired --range -0.5:2.5 --step 0.375 --cycles 1 --quiet --jobs 1)
run "one process" "0|1" "$bin" "${line[@]}" -o "$tmp/one.csv" --summary "$tmp/one.json"
run "two ranks" "0|1" "${mpi[@]}" "$bin" "${line[@]}" -o "$tmp/mpi.csv" --summary "$tmp/mpi.json"
cmp -s "$tmp/one.csv" "$tmp/mpi.csv" && ok || { bad "2 ranks differ from one process"; diff "$tmp/one.csv" "$tmp/mpi.csv" | head; }
[[ -z $(ls "$tmp"/mpi.csv.rank* 2>/dev/null) ]] && ok || bad "rank CSVs left behind"
python3 -c 'import json,sys; a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2])); assert (a["points"],a["plausible"],a["rollouts"])==(b["points"],b["plausible"],b["rollouts"]), (a,b)' "$tmp/one.json" "$tmp/mpi.json" && ok || bad "summary counts differ"
rows() { [[ -f $1 ]] && echo $(($(grep -vc '^#' "$1") - 1)) || echo 0; }
long=(sweep "$tmp/set.json" --line normal:tired --range -0.5:2.5 --step 0.125 --cycles 2 --controller none --quiet --jobs 1)  # 25 points: kill and resume
run "one process, long" "0|1" "$bin" "${long[@]}" -o "$tmp/long.csv"
"${mpi[@]}" "$bin" "${long[@]}" -o "$tmp/killed.csv" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 1200); do
  (($(rows "$tmp/killed.csv.rank1") >= 2)) && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.05
done
rank=$(pgrep -f -- "-o $tmp/killed.csv" | while read -r p; do [[ $p != "$pid" && $(ps -o comm= -p "$p") == gaitspace* ]] && echo "$p"; done | tail -n 1)
if [[ -n $rank ]]; then
  kill -9 "$rank"
  wait $pid 2>/dev/null
  n0=$(rows "$tmp/killed.csv.rank0") n1=$(rows "$tmp/killed.csv.rank1")
  ((n0 + n1 < 25)) && [[ ! -e $tmp/killed.csv ]] && ok || bad "killed rank: $n0 + $n1 rows, merged file $(ls "$tmp"/killed.csv 2>/dev/null)"
  run "resume under mpirun" "0|1" "${mpi[@]}" "$bin" "${long[@]}" -o "$tmp/killed.csv" --resume
  cmp -s "$tmp/long.csv" "$tmp/killed.csv" && ok || { bad "killed rank + --resume differs from one process"; diff "$tmp/long.csv" "$tmp/killed.csv" | head; }
else
  wait $pid 2>/dev/null
  bad "no rank to kill (the run ended before rank 1 wrote 2 rows)"
fi
run "limits under mpirun" 2 "${mpi[@]}" "$bin" sweep "$tmp/set.json" --limits -o "$tmp/lim.csv"
run "existing OUT.csv under mpirun" 2 "${mpi[@]}" "$bin" "${line[@]}" -o "$tmp/mpi.csv"

echo "sweep mpi cli: $passed passed, $failed failed"
((failed == 0))
