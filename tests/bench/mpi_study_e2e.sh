#!/usr/bin/env bash
# `nicobench study` under mpirun on the small preset (2 seeds: 3 units, one ablation): 2 ranks
# write the study.json and study.md of one process byte for byte and the same unit files
# apart from timings; the study resumes under mpirun (a deleted unit file; a study stopped
# after one unit); a rank that fails (its unit's file cannot be written) ends the job with
# that rank's error and no study.json.
# Usage: mpi_study_e2e.sh NICOBENCH WORK_DIR   (NICOBENCH_MPIRUN from the ctest)
set -euo pipefail
nicobench=$1
dir=$2
mpirun=${NICOBENCH_MPIRUN:?the ctest sets NICOBENCH_MPIRUN}
here=$(dirname "$0")
same_json="/usr/bin/python3 $here/same_json.py"
rm -rf "$dir"
mkdir -p "$dir"
study=(study --seeds 2 --preset small --ablations arm_only)

"$nicobench" "${study[@]}" --threads 2 --out "$dir/one" >/dev/null 2>"$dir/one.log"
$mpirun -n 2 "$nicobench" "${study[@]}" --threads 1 --out "$dir/n2" >"$dir/n2.out" 2>"$dir/n2.log"
grep -q "x 2 ranks" "$dir/n2.log"
grep -q "3 units run, 0 reused" "$dir/n2.log"
cmp "$dir/one/study.json" "$dir/n2/study.json"
cmp "$dir/one/study.md" "$dir/n2/study.md"
test -s "$dir/n2/figures/forest.png"
for unit in "$dir"/one/seeds/*.json; do
  $same_json "$unit" "$dir/n2/seeds/$(basename "$unit")" seconds
done
/usr/bin/python3 -c "import json, sys; t = json.load(open(sys.argv[1])); \
assert t['ranks'] == 2 and sorted(u['rank'] for u in t['units']) == [0, 0, 1], t" \
  "$dir/n2/study_timings.json"

# Resume: one unit's file deleted, then a study stopped after one unit.
rm "$dir/n2/seeds/d1-m0.json"
$mpirun -n 2 "$nicobench" "${study[@]}" --threads 1 --out "$dir/n2" >/dev/null 2>"$dir/resume.log"
grep -q "1 units run, 2 reused" "$dir/resume.log"
cmp "$dir/one/study.json" "$dir/n2/study.json"
$mpirun -n 2 "$nicobench" "${study[@]}" --threads 1 --out "$dir/stopped" --stop-after 1 \
  >/dev/null 2>&1
test ! -e "$dir/stopped/study.json"
test "$(ls "$dir"/stopped/seeds/*.json | wc -l)" -eq 1
$mpirun -n 2 "$nicobench" "${study[@]}" --threads 1 --out "$dir/stopped" >/dev/null 2>&1
cmp "$dir/one/study.json" "$dir/stopped/study.json"

# Rank 1 runs the second unit (d0-m1): a directory in the place of its file fails there.
mkdir -p "$dir/bad/seeds/d0-m1.json"
set +e
$mpirun -n 2 "$nicobench" "${study[@]}" --threads 1 --out "$dir/bad" >/dev/null 2>"$dir/bad.err"
code=$?
set -e
test "$code" -eq 2
grep -q "^error: rank 1: .*d0-m1.json" "$dir/bad.err"
test ! -e "$dir/bad/study.json"
test ! -e "$dir/bad/study.md"
test -z "$(find "$dir/bad" -name '*.tmp*' -print -quit)"
echo "mpi study: 2 ranks write the study of one process, resume, and fail cleanly"
