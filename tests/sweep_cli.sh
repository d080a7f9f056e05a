#!/usr/bin/env bash
# `pfsph sweep` from the command line (CTest test sweep_cli, label cli): the manifest executed by GNU
# Parallel, the collect step that then runs nothing, and a run killed by SIGTERM (a scheduler's time
# limit) that leaves a checkpoint and resumes from it to the result of an uninterrupted run.
# usage: sweep_cli.sh PFSPH SOURCE_DIR WORK_DIR [LONG_STEPS]
#   LONG_STEPS: steps after settling of the run that is killed (default 1200; the instrumented builds,
#   ~40x slower, pass 300: it is killed once settling, 40 steps, is over, and must still be running)
set -euo pipefail
pfsph=$1 src=$2 work=$3 long_steps=${4:-1200}
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v parallel >/dev/null || fail "GNU parallel is not installed (scripts/install-deps installs it)"
rm -rf "$work" && mkdir -p "$work"
cp "$src/tests/data/sweep-tiny.toml" "$work/tiny.toml"
cat > "$work/sweep.toml" <<'TOML'
[sweep]
name = "cli"
description = "three tiny runs"
[[group]]
name = "dry"
base = "tiny.toml"
set = ["run.steps=40"]   # bookkeeping only: short runs
[group.axes]
alpha = [45.0, 60.0, 90.0]
TOML

# 1. the manifest, one command per run, executed by GNU Parallel on 2 job slots
"$pfsph" sweep "$work/sweep.toml" --manifest --output "$work/out" --threads 1 > "$work/manifest.stdout"
[ "$(wc -l < "$work/out/manifest.txt")" -eq 3 ] || fail "manifest should list 3 runs: $(cat "$work/out/manifest.txt")"
grep -q -- "--run 'dry-a60' --output '$work/out' --threads 1" "$work/out/manifest.txt" || fail "manifest line: $(cat "$work/out/manifest.txt")"
parallel --jobs 2 --halt now,fail=1 --joblog "$work/joblog" < "$work/out/manifest.txt" 2> "$work/parallel.err" \
  || fail "parallel: $(cat "$work/parallel.err")"
[ "$(tail -n +2 "$work/joblog" | awk '$7 == 0' | wc -l)" -eq 3 ] || fail "joblog: $(cat "$work/joblog")"
for id in dry-a45 dry-a60 dry-a90; do
  [ "$(head -1 "$work/out/runs/$id/status")" = done ] || fail "$id not done"
  [ -s "$work/out/runs/$id/result.json" ] || fail "$id has no result.json"
done
# 2. afterwards `pfsph sweep FILE` only collects: nothing is run again, the manifest is empty
stamp=$(stat -c %Y.%N "$work/out/runs/dry-a45/result.json")
"$pfsph" sweep "$work/sweep.toml" --output "$work/out" 2> "$work/collect.log" || fail "collect: $(cat "$work/collect.log")"
grep -q "3 of 3 runs done" "$work/collect.log" || fail "collect log: $(cat "$work/collect.log")"
if grep -q "^run " "$work/collect.log"; then fail "a done run was run again: $(cat "$work/collect.log")"; fi
[ "$(stat -c %Y.%N "$work/out/runs/dry-a45/result.json")" = "$stamp" ] || fail "result.json was rewritten"
[ "$(wc -l < "$work/out/results.csv")" -eq 4 ] || fail "results.csv: $(cat "$work/out/results.csv")"
"$pfsph" sweep "$work/sweep.toml" --manifest --output "$work/out" > /dev/null 2>&1
[ ! -s "$work/out/manifest.txt" ] || fail "the manifest still lists runs: $(cat "$work/out/manifest.txt")"

# 3. SIGTERM: a longer run is killed once it has passed settling; it must exit 130 with a checkpoint,
#    resume from that step, and end with the result of an uninterrupted run (restarts are exact)
cat > "$work/long.toml" <<TOML
[sweep]
name = "long"
[[group]]
name = "dry"
base = "tiny.toml"
set = ["run.steps=$long_steps"]
[group.axes]
alpha = [60.0]
TOML
"$pfsph" sweep "$work/long.toml" --run dry-a60 --output "$work/ref" --threads 1 2> "$work/ref.log" || fail "reference run: $(cat "$work/ref.log")"
"$pfsph" sweep "$work/long.toml" --run dry-a60 --output "$work/killed" --threads 1 2> "$work/killed.log" &
pid=$!
for _ in $(seq 1 600); do  # until the run phase has begun (track rows after settling), at most 60 s
  if grep -q ",run," "$work/killed/runs/dry-a60/track.csv" 2>/dev/null; then break; fi
  sleep 0.1
done
kill -TERM "$pid"
set +e
wait "$pid"
rc=$?
set -e
[ "$rc" -eq 130 ] || fail "SIGTERM: exit code $rc, expected 130 (log: $(cat "$work/killed.log"))"
[ -s "$work/killed/runs/dry-a60/checkpoint.pfc" ] || fail "no checkpoint after SIGTERM"
[ "$(head -1 "$work/killed/runs/dry-a60/status")" = interrupted ] || fail "status: $(cat "$work/killed/runs/dry-a60/status")"
"$pfsph" sweep "$work/long.toml" --run dry-a60 --output "$work/killed" --threads 1 2> "$work/resumed.log" \
  || fail "resume: $(cat "$work/resumed.log")"
step=$(sed -n 's/.*resumed from its checkpoint at step \([0-9]*\).*/\1/p' "$work/resumed.log")
[ -n "$step" ] && [ "$step" -gt 40 ] || fail "did not resume after settling: $(cat "$work/resumed.log")"
for key in v_com v_early aspect Ca Re steps left_volume; do
  a=$(grep "\"$key\"" "$work/ref/runs/dry-a60/result.json")
  b=$(grep "\"$key\"" "$work/killed/runs/dry-a60/result.json")
  [ "$a" = "$b" ] || fail "$key differs after the resume: $a against $b"
done
cmp <(cut -d, -f1-6 "$work/ref/runs/dry-a60/track.csv") <(cut -d, -f1-6 "$work/killed/runs/dry-a60/track.csv") \
  || fail "track.csv differs after the resume"
echo "sweep_cli: manifest via GNU Parallel, collect-only, SIGTERM at step $step and resume: all passed"
