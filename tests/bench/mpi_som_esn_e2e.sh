#!/usr/bin/env bash
# som and esn under mpirun on the small preset's run: 2 and 3 ranks write the som.json,
# som.h5, esn.json and ESN model files of one process, bit for bit (each rank of the batch
# SOM holding only its part of the windows, the sums folded through the ranks in window
# order; the ESN's runs whole per rank, or split over a team of ranks by lockstep groups
# merged in group order), for the batch and the online SOM trainer. A
# damaged chunk that only the last rank reads ends the job with that rank's error, and
# rank 0 writes nothing.
# Usage: mpi_som_esn_e2e.sh NICOBENCH RUN_DIR WORK_DIR   (NICOBENCH_MPIRUN from the ctest)
set -euo pipefail
nicobench=$1
run=$2
dir=$3
mpirun=${NICOBENCH_MPIRUN:?the ctest sets NICOBENCH_MPIRUN}
here=$(dirname "$0")
same_json="/usr/bin/python3 $here/same_json.py"
same_h5="/usr/bin/python3 $here/same_h5.py"
rm -rf "$dir"
mkdir -p "$dir"
dataset=$run/dataset.h5
# Small maps keep the test short; the grid search trains two more maps over the ranks.
maps=(--features "$run/features" --arm 12x12 --hand 8x8 --epochs 4 --grid-search 8x8,10x10)
som=(--dataset "$dataset" "${maps[@]}")
esn=(--dataset "$dataset" --grid bench/configs/esn_grid_small.json)
timings=('**/*seconds*' '**/threads' '**/units_side_by_side' '**/provenance')

"$nicobench" som "${som[@]}" --out "$dir/one" --threads 2 >/dev/null 2>&1
"$nicobench" esn "${esn[@]}" --som "$dir/one" --out "$dir/one-esn" --threads 2 >/dev/null 2>&1
"$nicobench" som "${som[@]}" --online --out "$dir/one-online" --threads 2 >/dev/null 2>&1
for ranks in 2 3; do
  $mpirun -n "$ranks" "$nicobench" som "${som[@]}" --out "$dir/n$ranks" --threads 1 \
    >"$dir/n$ranks.log" 2>&1
  grep -q "x $ranks ranks" "$dir/n$ranks.log"
  # Every rank holds a part of the windows, none all of them, and the parts add up.
  /usr/bin/python3 -c "import re, sys; m = re.search(r'^mpi: windows held per rank: ([0-9 ]+) of ([0-9]+)$', \
open(sys.argv[1]).read(), re.M); held = [int(n) for n in m.group(1).split()]; total = int(m.group(2)); \
assert len(held) == $ranks and sum(held) == total and 0 < max(held) < total, (held, total)" "$dir/n$ranks.log"
  $same_json "$dir/one/som.json" "$dir/n$ranks/som.json" "${timings[@]}"
  $same_h5 "$dir/one/som.h5" "$dir/n$ranks/som.h5"
  test -s "$dir/n$ranks/figures/a_som_phase.png"

  $mpirun -n "$ranks" "$nicobench" esn "${esn[@]}" --som "$dir/n$ranks" --out "$dir/n$ranks-esn" \
    --threads 1 >"$dir/n$ranks-esn.log" 2>&1
  grep -q "x $ranks ranks" "$dir/n$ranks-esn.log"
  # The default: teams planned from the runs' costs, recorded in esn.json.
  grep -q "^mpi: [0-9]* teams\? of ranks (sizes .*), planned" "$dir/n$ranks-esn.log"
  /usr/bin/python3 -c "import json, sys; p = json.load(open(sys.argv[1]))['mpi_plan']; \
assert p['planned'] and sum(p['team_sizes']) == $ranks, p" "$dir/n$ranks-esn/esn.json"
  # The som path differs by design; the machine line holds the load average; the plan is
  # recorded under mpirun only.
  $same_json "$dir/one-esn/esn.json" "$dir/n$ranks-esn/esn.json" "${timings[@]}" som machine \
    mpi_plan
  for model in "$dir"/one-esn/models/*.h5; do
    $same_h5 "$model" "$dir/n$ranks-esn/models/$(basename "$model")"
  done
done
# The ESN grid's teams on 3 ranks: every run over all ranks (1 team), and a team of one rank
# beside a team of two that splits each of its runs (2 teams).
for teams in 1 2; do
  $mpirun -n 3 "$nicobench" esn "${esn[@]}" --som "$dir/n3" --out "$dir/n3-teams$teams-esn" \
    --threads 1 --teams "$teams" >"$dir/n3-teams$teams-esn.log" 2>&1
  grep -q "mpi: $teams teams\? of ranks" "$dir/n3-teams$teams-esn.log"
  $same_json "$dir/one-esn/esn.json" "$dir/n3-teams$teams-esn/esn.json" "${timings[@]}" som machine \
    mpi_plan
  for model in "$dir"/one-esn/models/*.h5; do
    cmp "$model" "$dir/n3-teams$teams-esn/models/$(basename "$model")"
  done
done
set +e
$mpirun -n 2 "$nicobench" esn "${esn[@]}" --som "$dir/n2" --out "$dir/bad-teams" --threads 1 \
  --teams 3 >/dev/null 2>"$dir/bad-teams.err"
code=$?
set -e
test "$code" -eq 2
grep -q "^error: rank [01]: --teams: expected 0..2" "$dir/bad-teams.err"
test ! -e "$dir/bad-teams"
$mpirun -n 2 "$nicobench" som "${som[@]}" --online --out "$dir/n2-online" --threads 1 >/dev/null 2>&1
$same_json "$dir/one-online/som.json" "$dir/n2-online/som.json" "${timings[@]}"
$same_h5 "$dir/one-online/som.h5" "$dir/n2-online/som.h5"
echo "mpi som, esn: 2 and 3 ranks write the som and esn files of one process"

# Flip a byte in the /frames chunk of the dataset's last row: on 3 ranks, only rank 2 reads it.
cp "$dataset" "$dir/damaged.h5"
/usr/bin/python3 "$(dirname "$0")/damage_last_chunk.py" "$dir/damaged.h5"
for stage in som esn; do
  if [ "$stage" = som ]; then
    args=("${maps[@]}")
  else
    args=(--grid bench/configs/esn_grid_small.json --som "$dir/one")
  fi
  set +e
  $mpirun -n 3 "$nicobench" "$stage" "${args[@]}" --dataset "$dir/damaged.h5" \
    --out "$dir/bad-$stage" --threads 1 >/dev/null 2>"$dir/bad-$stage.err"
  code=$?
  set -e
  cat "$dir/bad-$stage.err" >&2
  test "$code" -eq 2
  grep -q "^error: rank 2: $dir/damaged.h5: /frames: read failed" "$dir/bad-$stage.err"
  test -z "$(find "$dir/bad-$stage" -type f 2>/dev/null)"
done
test -z "$(find "$dir" -name '.*.tmp-*')"
echo "mpi som, esn: a damaged chunk ends the job with the error of the rank that read it"
