#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# keepaway_identity.sh: one sha256 per output of a fixed list of Keepaway chat-bench runs (eval of every scripted
# keeper policy in fixed point and in the double reference, a short framework learning run, a one-trial CHAT
# experiment over the priors and a DRoP method), each JSON with its wall-clock fields removed (wall_s,
# simulated_hours_per_s*, ..._wall_s) and each .kwy log as written. A refactor that keeps Keepaway 3v2
# bit-identical prints the same lines before and after; diff two runs' output to check it.
# Usage: keepaway_identity.sh [--bench <chat-bench>]      (about 10 s on one core)
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
bench="$here/../build/default/bench/chat-bench"
die() { echo "keepaway_identity.sh: error: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --help|-h) sed -n '3,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --bench) [ $# -ge 2 ] || die "--bench needs a value"; bench="$2"; shift 2 ;;
    *) die "unexpected argument '$1' (see --help)" ;;
  esac
done
[ -x "$bench" ] || die "$bench: no chat-bench there (build it, or pass --bench)"
command -v python3 >/dev/null 2>&1 || die "python3 not found"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# strip F: the JSON file F without any key that measures wall-clock time or how the run was built (memory,
# keepers_bytes), re-serialised with sorted keys
strip() {
  python3 - "$1" <<'PY'
import json, re, sys
wall = re.compile(r'(^|_)wall(_|$)|per_s|speed|seconds_wall|elapsed')
# fields that say how the run was built, not what it simulated (sizeof differs by host; the table size is an echo)
built = {'memory', 'keepers_bytes'}
def clean(v):
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items() if not wall.search(k) and k not in built}
    if isinstance(v, list):
        return [clean(x) for x in v]
    return v
with open(sys.argv[1]) as f:
    text = f.read()
docs, dec, i = [], json.JSONDecoder(), 0
while i < len(text):
    if text[i].isspace():
        i += 1
        continue
    d, i = dec.raw_decode(text, i)
    docs.append(clean(d))
sys.stdout.write(json.dumps(docs, sort_keys=True))
PY
}
sum() { sha256sum | cut -c1-64; }
line() { printf '%-44s %s\n' "$1" "$2"; }

for scalar in fixed double; do
  for p in hand random hold simple-response complex-strategy novice; do
    "$bench" eval --domain keepaway --policy "$p" --episodes 300 --seed 1 --scalar "$scalar" --json \
      --kwy "$work/e.kwy" >"$work/e.json" 2>/dev/null || die "eval $p $scalar failed"
    line "eval $p $scalar json" "$(strip "$work/e.json" | sum)"
    line "eval $p $scalar kwy" "$(sum <"$work/e.kwy")"
  done
done
# the perception and rule switches, on the hand-coded keepers
for opts in "--vision exact" "--vision all" "--see cycle" "--era 2003"; do
  "$bench" eval --domain keepaway --policy hand --episodes 300 --seed 3 $opts --json --kwy "$work/e.kwy" \
    >"$work/e.json" 2>/dev/null || die "eval hand $opts failed"
  line "eval hand $opts json" "$(strip "$work/e.json" | sum)"
  line "eval hand $opts kwy" "$(sum <"$work/e.kwy")"
done
for scalar in fixed double; do
  "$bench" learn --domain keepaway --method no-prior --hours 0.5 --trials 2 --threads 1 --seed 1 --params framework \
    --scalar "$scalar" --json --kwy "$work/l.kwy" >"$work/l.json" 2>/dev/null || die "learn $scalar failed"
  line "learn framework $scalar json" "$(strip "$work/l.json" | sum)"
  line "learn framework $scalar kwy" "$(sum <"$work/l.kwy")"
done
"$bench" learn --domain keepaway --method no-prior --hours 0.3 --trials 1 --threads 1 --seed 2 --params paper \
  --tables shared --json --kwy "$work/s.kwy" >"$work/s.json" 2>/dev/null || die "learn shared failed"
line "learn paper shared json" "$(strip "$work/s.json" | sum)"
line "learn paper shared kwy" "$(sum <"$work/s.kwy")"
"$bench" experiment --domain keepaway --methods no-prior,hat1,hat2,gphat,dthat,nnhat,ensemble,drop-hard \
  --trials 1 --hours 0.2 --demo-episodes 5 --jumpstart-episodes 3 --threads 1 --seed 1 \
  --json "$work/x.json" --csv "$work/x.csv" >"$work/x.out" 2>/dev/null || die "experiment failed"
line "experiment json" "$(strip "$work/x.json" | sum)"
line "experiment csv" "$(sum <"$work/x.csv")"
