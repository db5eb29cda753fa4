#!/usr/bin/env bash
# features under mpirun on the small preset's dataset: 2 and 3 ranks write the features.json
# of one process, bit for bit (the correlation's chunk moments and the windows are
# combined in chunk and trial order). A damaged chunk that only the last rank reads ends
# the job with that rank's error, and rank 0 writes nothing.
# Usage: mpi_features_e2e.sh NICOBENCH DATASET WORK_DIR   (NICOBENCH_MPIRUN from the ctest)
set -euo pipefail
nicobench=$1
dataset=$2
dir=$3
mpirun=${NICOBENCH_MPIRUN:?the ctest sets NICOBENCH_MPIRUN}
same_json="/usr/bin/python3 $(dirname "$0")/same_json.py"
rm -rf "$dir"
mkdir -p "$dir"

"$nicobench" features --dataset "$dataset" --out "$dir/one" --threads 2 >/dev/null
for ranks in 2 3; do
  $mpirun -n "$ranks" "$nicobench" features --dataset "$dataset" --out "$dir/n$ranks" \
    --threads 1 >"$dir/n$ranks.log"
  grep -q "x $ranks ranks" "$dir/n$ranks.log"
  # Timings and the thread count differ; every figure is the same.
  $same_json "$dir/one/features.json" "$dir/n$ranks/features.json" seconds threads
  test -s "$dir/n$ranks/dendrogram.png"
done
echo "mpi features: 2 and 3 ranks write the features.json of one process"

# Flip a byte in the /frames chunk of the dataset's last row: on 3 ranks, only rank 2 reads it.
cp "$dataset" "$dir/damaged.h5"
/usr/bin/python3 "$(dirname "$0")/damage_last_chunk.py" "$dir/damaged.h5"
set +e
$mpirun -n 3 "$nicobench" features --dataset "$dir/damaged.h5" --out "$dir/bad" --threads 1 \
  >/dev/null 2>"$dir/bad.err"
code=$?
set -e
cat "$dir/bad.err" >&2
test "$code" -eq 2
grep -q "^error: rank 2: $dir/damaged.h5: /frames: read failed" "$dir/bad.err"
test ! -e "$dir/bad/features.json"
test -z "$(find "$dir" -name '.*.tmp-*')"
echo "mpi features: a damaged chunk ends the job with the error of the rank that read it"
