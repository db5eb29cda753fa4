#!/usr/bin/env bash
# generate under mpirun: 2 ranks (byte-copy merge) and 3 ranks (virtual dataset) give the
# frames, labels and trial table of one process; h5py reads the virtual file; a bad run
# ends every rank with the error of the rank that failed and leaves no output.
# Usage: mpi_generate_e2e.sh NICOBENCH WORK_DIR   (NICOBENCH_MPIRUN: "mpirun --oversubscribe")
set -euo pipefail
nicobench=$1
dir=$2
mpirun=${NICOBENCH_MPIRUN:?the ctest sets NICOBENCH_MPIRUN}
rm -rf "$dir"
mkdir -p "$dir"
common=(--trials 21 --seed 5 --threads 1 --quiet)

"$nicobench" generate "${common[@]}" --out "$dir/one.h5" >/dev/null
$mpirun -n 2 "$nicobench" generate "${common[@]}" --out "$dir/two.h5" >"$dir/two.log"
$mpirun -n 3 "$nicobench" generate "${common[@]}" --virtual --out "$dir/three.h5" >/dev/null
grep -q "merged 2 rank shards into $dir/two.h5: 21 trials" "$dir/two.log"
# The byte-copy merge removes the rank shards; the virtual file maps them.
test ! -e "$dir/two.shard-0-of-2.h5"
for r in 0 1 2; do test -e "$dir/three.shard-$r-of-3.h5"; done

/usr/bin/python3 - "$dir" <<'PY'
import sys, h5py, numpy as np
d = sys.argv[1]
one, two, three = (h5py.File(f"{d}/{n}.h5", "r") for n in ("one", "two", "three"))
assert three["frames"].is_virtual and not two["frames"].is_virtual
for key in ["frames", "labels/phase"] + ["trials/" + k for k in one["trials"]]:
    for other in (two, three):
        a, b = one[key][:], other[key][:]
        assert a.dtype == b.dtype and np.array_equal(a, b), (key, other.filename)
for name, value in one.attrs.items():
    if name in ("created_utc", "generation_stats"):
        continue
    assert np.array_equal(np.asarray(value), np.asarray(three.attrs[name])), name
print("mpi generate: 2 and 3 ranks equal one process;", one["frames"].shape[0], "frames")
PY

# A stage reads the virtual file like the merged one.
"$nicobench" features --dataset "$dir/two.h5" --out "$dir/f2" >/dev/null
"$nicobench" features --dataset "$dir/three.h5" --out "$dir/f3" >/dev/null
/usr/bin/python3 "$(dirname "$0")/same_json.py" "$dir/f2/features.json" "$dir/f3/features.json" \
  dataset seconds

# A bad option on every rank: exit 2, the rank's error, no output.
set +e
$mpirun -n 2 "$nicobench" generate "${common[@]}" --shard 0/2 --out "$dir/bad.h5" 2>"$dir/bad.err"
code=$?
set -e
test "$code" -eq 2
grep -q "error: rank [01]: --shard: expected no --shard under mpirun" "$dir/bad.err"
test -z "$(find "$dir" -name 'bad*.h5' -o -name '.bad*')"

# A virtual file whose shard is gone is refused, naming the shard.
mv "$dir/three.shard-1-of-3.h5" "$dir/moved.h5"
set +e
"$nicobench" features --dataset "$dir/three.h5" --out "$dir/f4" 2>"$dir/missing.err"
code=$?
set -e
test "$code" -eq 2
grep -q "virtual dataset source 'three.shard-1-of-3.h5'" "$dir/missing.err"
test ! -e "$dir/f4/features.json"
# A subcommand that does not divide its work is refused on every rank, before it starts.
set +e
$mpirun -n 2 "$nicobench" predict --dataset "$dir/two.h5" --som "$dir/f2" --out "$dir/predict" \
  2>"$dir/predict.err"
code=$?
set -e
test "$code" -eq 2
grep -q "error: rank [01]: predict: expected a single process: under mpirun only" \
  "$dir/predict.err"
test ! -e "$dir/predict"
echo "mpi generate: ok"
