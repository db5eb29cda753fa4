#!/usr/bin/env bash
# reproduce --preset small under mpirun on 2 ranks: the accuracy figures of results.json
# (dataset, features, windows, SOMs, ESN runs, single trial, prediction) equal those of the
# one-process run of e2e.reproduce_small, and the SOM, ESN and prediction files are the same
# bits, the prediction stage reusing the ESN stage's passes as in one process;
# results.json records every rank's peak RSS and each stage's collectives. Timings, the throughput stage and the
# snapshots (skipped under mpirun) are not compared.
# Usage: mpi_reproduce_e2e.sh NICOBENCH ONE_PROCESS_RUN_DIR WORK_DIR   (NICOBENCH_MPIRUN)
set -euo pipefail
nicobench=$1
one=$2
dir=$3
mpirun=${NICOBENCH_MPIRUN:?the ctest sets NICOBENCH_MPIRUN}
here=$(dirname "$0")
rm -rf "$dir"
$mpirun -n 2 "$nicobench" reproduce --preset small --no-reuse --threads 1 --out "$dir" \
  >"$dir.log" 2>&1 || { cat "$dir.log" >&2; exit 1; }
grep -q "x 2 ranks" "$dir.log"
/usr/bin/python3 "$here/same_json.py" "$one/results.json" "$dir/results.json" \
  meta stage_seconds memory communication throughput throughput_config scaling machine_peaks peak_fractions \
  '**/*seconds*' '**/frames_per_second' '**/file'
/usr/bin/python3 "$here/same_h5.py" "$one/som/som.h5" "$dir/som/som.h5"
/usr/bin/python3 "$here/same_h5.py" "$one/esn/models/R5_ctx-all.h5" "$dir/esn/models/R5_ctx-all.h5"
# The prediction stage: the same prediction.json and model files, and every run's readouts
# and test outputs from the ESN stage's passes (its units run whole on a rank here), as in
# one process: nothing trained again.
/usr/bin/python3 "$here/same_json.py" "$one/esn/prediction.json" "$dir/esn/prediction.json" \
  dataset git_commit mpi_imagination '**/*seconds*'
for model in "$one"/esn/prediction_models/*.h5; do
  /usr/bin/python3 "$here/same_h5.py" "$model" "$dir/esn/prediction_models/$(basename "$model")"
done
/usr/bin/python3 - "$dir/esn/prediction.json" <<'PY'
import json, sys
runs = json.load(open(sys.argv[1]))["runs"]
assert runs and all(run["from_esn_stage"] for run in runs), [run["from_esn_stage"] for run in runs]
PY
/usr/bin/python3 - "$dir/results.json" <<'PY'
import json, sys
memory = json.load(open(sys.argv[1]))["memory"]
assert memory["ranks"] == 2, memory
peaks = memory["rank_peak_rss_bytes"]
assert len(peaks) == 2 and all(p > 0 for p in peaks), peaks
assert memory["peak_rss_bytes"] == max(peaks), memory
for stage, per_rank in memory["rank_stage_peak_rss_bytes"].items():
    assert len(per_rank) == 2 and memory["stage_peak_rss_bytes"][stage] == max(per_rank), stage
print("mpi reproduce: peak RSS per rank", peaks)
PY
/usr/bin/python3 - "$dir/results.json" "$one/results.json" <<'PY'
import json, sys
mpi, one = (json.load(open(path)) for path in sys.argv[1:])
assert "communication" not in one, "one process has no collectives"
c = mpi["communication"]
assert c["ranks"] == 2, c
for stage in ("features", "som", "esn", "prediction"):
    assert c["stage_bytes"][stage] > 0 and c["stage_seconds"][stage] >= 0, (stage, c)
print("mpi reproduce: collectives per stage (bytes)", c["stage_bytes"])
PY
test -s "$dir/report.md"
echo "mpi reproduce: 2 ranks give the accuracy figures of one process"
