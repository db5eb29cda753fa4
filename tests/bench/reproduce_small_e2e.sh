#!/usr/bin/env bash
# End to end: the small configuration (nicobench reproduce --preset small), then the
# accuracy regression gate against results/baseline-small.json. Run by ctest from the
# repository root: reproduce_small_e2e.sh NICOBENCH_BINARY OUT_DIR
set -euo pipefail
nicobench=$1
out=$2
rm -rf "$out"
"$nicobench" reproduce --preset small --no-reuse --threads 2 --out "$out"
test -s "$out/results.json"
test -s "$out/report.md"
"$nicobench" compare results/baseline-small.json "$out/results.json"
