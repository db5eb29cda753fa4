#!/usr/bin/env bash
# reproduce --preset small under mpirun on 2 ranks: the accuracy figures of results.json
# (dataset, features, windows, SOMs, ESN runs, single trial, prediction) equal those of the
# one-process run of e2e.reproduce_small, and the SOM and ESN files are the same bits;
# results.json records every rank's peak RSS. Timings, the throughput stage and the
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
  meta stage_seconds memory throughput throughput_config scaling machine_peaks peak_fractions \
  '**/*seconds*' '**/frames_per_second' '**/file'
/usr/bin/python3 "$here/same_h5.py" "$one/som/som.h5" "$dir/som/som.h5"
/usr/bin/python3 "$here/same_h5.py" "$one/esn/models/R5_ctx-all.h5" "$dir/esn/models/R5_ctx-all.h5"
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
test -s "$dir/report.md"
echo "mpi reproduce: 2 ranks give the accuracy figures of one process"
