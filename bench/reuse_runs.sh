#!/bin/sh
# SPDX-License-Identifier: MIT
# reuse_runs.sh CHAT_BENCH OUT_DIR [DOMAIN...]: issue 19's reported runs (--seed 1, 10 trials; the DRoP settings were
# chosen on --seed 101, bench/README.md "Reuse that pays": Mario's bootstrap on the best source, the others' on
# the acting source, the defaults). Per domain, every CHAT model and the four DRoP methods
# against no-prior: OUT_DIR/<domain>.{md,json,csv,svg} (Keepaway: one per demonstration); then several teachers:
# drop-hard with the good teacher alone, the bad one alone, and both (OUT_DIR/teachers_<domain>_<set>.*); float: the
# double reference of Keepaway Simple-Response (OUT_DIR/keepaway_simple-response_float.*); ask: DRoP-hard asking its
# demonstrator during learning against the same number of pairs recorded up front (OUT_DIR/ask_<domain>.*; --ask-fraction
# chosen on --seed 101, the budget of 500 pairs not tuned).
# DOMAIN: keepaway, mario, cartpole, teachers, float, ask (default: all six).
set -eu
B=$1
OUT=$2
shift 2
DOMAINS=${*:-keepaway mario cartpole teachers float ask}
ASK=no-prior,drop-hard,drop-hard-ask,drop-hard-more
mkdir -p "$OUT"
DROP=drop-hard,drop-soft,drop-hard-dcu,drop-soft-dcu

run() {  # run NAME ARGS...
  name=$1; shift
  echo "reuse_runs: $name" >&2
  "$B" experiment "$@" --trials 10 --seed 1 --json "$OUT/$name.json" --csv "$OUT/$name.csv" --svg "$OUT/$name.svg" \
    --md "$OUT/$name.md" > /dev/null
}

for d in $DOMAINS; do
  case $d in
    keepaway)
      for s in simple-response complex-strategy novice learned-policy; do
        run "keepaway_$s" --domain keepaway --source "$s" --methods "no-prior,hat1,hat2,gphat,dthat,$DROP"
      done ;;
    mario) run mario --domain mario --methods "no-prior,hat1,gphat,nnhat,dthat,$DROP" --drop-bootstrap best ;;
    cartpole) run cartpole --domain cartpole --methods "no-prior,hat1,gphat,nnhat,dthat,$DROP" ;;
    teachers)
      for t in simple-response novice simple-response,novice; do
        run "teachers_keepaway_$(echo "$t" | tr , +)" --domain keepaway --methods no-prior,drop-hard --teachers "$t"
      done
      for t in pd mediocre pd,mediocre; do
        run "teachers_cartpole_$(echo "$t" | tr , +)" --domain cartpole --methods no-prior,drop-hard --teachers "$t"
      done
      for t in player forward-jumper player,forward-jumper; do
        run "teachers_mario_$(echo "$t" | tr , +)" --domain mario --methods no-prior,drop-hard --teachers "$t" \
          --drop-bootstrap best
      done ;;
    float)
      echo "reuse_runs: keepaway_simple-response_float" >&2
      "$B" experiment --domain keepaway --source simple-response --methods no-prior,drop-hard,drop-soft --scalar float \
        --trials 10 --seed 1 --json "$OUT/keepaway_simple-response_float.json" \
        --md "$OUT/keepaway_simple-response_float.md" > /dev/null ;;
    ask)
      run ask_keepaway --domain keepaway --source simple-response --methods "$ASK"
      run ask_cartpole --domain cartpole --methods "$ASK"
      run ask_cartpole_mediocre --domain cartpole --source mediocre --methods "$ASK"
      # the number of pairs Keepaway's drop-hard-ask asked (43.4 a trial at --seed 1), up front
      run ask_keepaway_43 --domain keepaway --source simple-response --methods no-prior,drop-hard-more --ask-budget 43
      run ask_mario --domain mario --methods "$ASK" --drop-bootstrap best ;;
    *) echo "reuse_runs: unknown domain '$d' (keepaway, mario, cartpole, teachers, float, ask)" >&2; exit 2 ;;
  esac
done
echo "reuse_runs: done; tables in $OUT/*.md" >&2
