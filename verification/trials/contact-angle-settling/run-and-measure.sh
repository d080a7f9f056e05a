#!/bin/bash
# Runs each scene given (the contact-angle case's protocol at one radius, wettability and settling length),
# keeps a copy of every checkpoint it writes (checkpoint_every = 250 steps), and prints the whole-drop sphere-fit
# and cap angles of `pfsph contact-angles` per copy, then their mean over the second half of the released run
# and the drift (last quarter minus third quarter), as the case measures them.
# Usage: verification/trials/contact-angle-settling/run-and-measure.sh OUT_DIR SCENE.toml...
# (from the source folder, with build/release/pfsph built; THREADS threads, default 2; about 1-5 min per scene on 2 cores)
set -euo pipefail
pfsph=${PFSPH:-build/release/pfsph}
out=$1
shift
mkdir -p "$out"
for scene in "$@"; do
  tag=$(basename "$scene" .toml)
  mkdir -p "$out/$tag/copies"
  "$pfsph" run "$scene" --threads "${THREADS:-2}" --output "$out/$tag/run" --force >"$out/$tag/run.log" 2>&1 &
  pid=$!
  last=""
  while kill -0 $pid 2>/dev/null; do
    f="$out/$tag/run/checkpoint.pfc"
    if [ -f "$f" ]; then
      m=$(stat -c %y "$f")
      if [ "$m" != "$last" ]; then sleep 0.3; cp "$f" "$out/$tag/copies/$(date +%s%N).pfc"; last=$m; fi
    fi
    sleep 0.5
  done
  wait $pid
  cp "$out/$tag/run/checkpoint.pfc" "$out/$tag/copies/final.pfc"
  settle=$(awk -F' = ' '/^\[settle\]/{s=1} s&&/^steps/{print $2; exit}' "$scene")
  run=$(awk -F' = ' '/^\[run\]/{s=1} s&&/^steps/{print $2; exit}' "$scene")
  for c in "$out/$tag"/copies/*.pfc; do
    { "$pfsph" contact-angles "$c" --band 0.5 1.0 2>/dev/null || true; } |
      awk '/^checkpoint/{for(i=1;i<=NF;i++) if($i=="step"){s=$(i+1); sub(",","",s)}} /whole drop/{print s, $6, $13}'
  done | sort -n -u >"$out/$tag/angles.txt"
  awk -v tag="$tag" -v settle="$settle" -v run="$run" '
    $2 != "nan" && $1 > settle + run / 2 { n++; f += $2; c += $3; if ($1 <= settle + 3 * run / 4) { n3++; s3 += $2 } else { n4++; s4 += $2 } }
    END { printf "%s: %d samples in the second half; sphere fit %.2f, cap %.2f deg; drift (last - third quarter) %+.2f deg\n",
          tag, n, f / n, c / n, s4 / n4 - s3 / n3 }' "$out/$tag/angles.txt"
done
