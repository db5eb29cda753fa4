#!/usr/bin/env bash
# End to end: `nicobench study --seeds 2 --preset small`, then two simulated interruptions
# that must give the same study.json byte for byte:
#   (1) one finished seed's file deleted, the study run again into the same directory;
#   (2) a new directory, the study stopped after its first unit, then run again.
# Run by ctest from the repository root:  study_small_e2e.sh NICOBENCH_BINARY OUT_DIR
set -euo pipefail
nicobench=$1
out=$2
rm -rf "$out" "$out-stopped"
"$nicobench" study --seeds 2 --preset small --threads 2 --out "$out"
test -s "$out/study.json"
test -s "$out/study.md"
test -s "$out/study_timings.json"
test -s "$out/figures/forest.png"
test "$(ls "$out"/seeds/*.json | wc -l)" -eq 3
grep -q "not resolved at 2 seeds\|holds" "$out/study.md"
cp "$out/study.json" "$out-first.json"

rm "$out/seeds/d1-m0.json"
"$nicobench" study --seeds 2 --preset small --threads 2 --out "$out" 2>"$out-log.txt"
grep -q "1 units run, 2 reused" "$out-log.txt"
cmp "$out-first.json" "$out/study.json"

"$nicobench" study --seeds 2 --preset small --threads 2 --out "$out-stopped" --stop-after 1
test ! -e "$out-stopped/study.json"
test "$(ls "$out-stopped"/seeds/*.json | wc -l)" -eq 1
"$nicobench" study --seeds 2 --preset small --threads 2 --out "$out-stopped"
cmp "$out-first.json" "$out-stopped/study.json"
echo "study: resumed twice, study.json identical"
rm -rf "$out-stopped" "$out-first.json" "$out-log.txt"
