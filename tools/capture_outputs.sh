#!/usr/bin/env bash
# Captures what a change of structure must leave unchanged, for tools/compare_outputs.py:
#   tools/capture_outputs.sh PFSPH SOURCE_DIR OUT [suites]
# PFSPH: the program to capture; SOURCE_DIR: the checkout its scenes come from; OUT: a new folder.
# Writes `pfsph keys`, `pfsph check` of every shipped scene (scenes/, sweeps/base/) and a short run of
# each (6 settling and 12 measured steps, one thread: run.toml, series.csv, frames, checkpoint); with
# "suites", also the quick variant of every suite (verify, manufactured, hard-cases, and the study's
# cheap cases), several minutes on 2 cores. Capture the old and the new program, then compare:
#   tools/compare_outputs.py OLD_OUT NEW_OUT OLD_SOURCE_DIR NEW_SOURCE_DIR
set -uo pipefail
[ $# -ge 3 ] || { sed -n '2,10p' "$0"; exit 2; }
pfsph=$1 src=$2 out=$3 mode=${4:-}
mkdir -p "$out"
export OMP_NUM_THREADS=1
"$pfsph" keys > "$out/keys.md" 2>&1
for f in "$src"/scenes/*.toml "$src"/sweeps/base/*.toml; do
  n=$(basename "$(dirname "$f")")-$(basename "$f" .toml)
  (cd "$src" && "$pfsph" check "$f") > "$out/check-$n.txt" 2>&1
  (cd "$src" && "$pfsph" run "$f" --quiet --threads 1 --set run.steps=12 --set settle.steps=6 --output "$out/run-$n") \
    > "$out/run-$n.log" 2>&1
  echo "rc $?" >> "$out/run-$n.log"
done
if [ "$mode" = suites ]; then
  (cd "$src" && "$pfsph" verify --quick --output "$out/verify") > "$out/verify.log" 2>&1
  (cd "$src" && "$pfsph" manufactured --quick --output "$out/manufactured") > "$out/manufactured.log" 2>&1
  (cd "$src" && "$pfsph" hard-cases --quick --output "$out/hard") > "$out/hard.log" 2>&1
  (cd "$src" && "$pfsph" study --quick --output "$out/study" poiseuille-dt kernel backend) > "$out/study.log" 2>&1
fi
