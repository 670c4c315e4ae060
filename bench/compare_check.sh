#!/bin/sh
# SPDX-License-Identifier: MIT
# compare_check.sh CHAT_BENCH MINI_DIR: the bench:compare ctest. `chat-bench compare` on the miniature of the real
# server's data (tests/bench/data/keepaway-real-mini: hand and hold, two runs each, one game log each) writes its
# Markdown, JSON and SVGs, with the real side's numbers taken from the files; then bad input must give exit 2, one
# error line naming the file, and no output: a missing folder, a missing file, a malformed CSV line, a truncated log.
set -eu
B=$1
MINI=$2
fail() { echo "compare_check: FAIL: $*" >&2; exit 1; }

"$B" compare --domain keepaway --real "$MINI" --episodes 30 --seed 3 --md out.md --json out.json --svg cdf > stdout.md 2> stderr.txt ||
  fail "compare on the miniature exited $?: $(cat stderr.txt)"
for f in out.md out.json cdf_hand.svg cdf_hold.svg; do test -s "$f" || fail "$f missing or empty"; done
cmp out.md stdout.md || fail "--md and stdout differ"
# The real side, from the files: hand pools episodes 2-3 of the log and 2-6 of rep1 (7 episodes), hold 2-7 and 2-9 (14).
grep -q '"policy": "hand", "real": {"episodes": 7,' out.json || fail "hand: not 7 pooled real episodes"
grep -q '"policy": "hold", "real": {"episodes": 14,' out.json || fail "hold: not 14 pooled real episodes"
grep -q '"game_log": "v19-hold-log", "stats_real": {"episodes": 6,' out.json || fail "hold: not 6 episodes of game-log statistics"
grep -q '"chatrl": {"episodes": 30,' out.json || fail "chatrl: not 30 episodes"
grep -q '^| hold: mean inside the real per-run range |' out.md || fail "no hold gate row"

# The seed spread: seeds 5-6 re-run each policy; seed 5's D must equal a plain run's at --seed 5.
"$B" compare --domain keepaway --real "$MINI" --episodes 30 --seed 3 --spread-seeds 5-6 --json spread.json > /dev/null 2> stderr.txt ||
  fail "compare --spread-seeds exited $?: $(cat stderr.txt)"
"$B" compare --domain keepaway --real "$MINI" --episodes 30 --seed 5 --json seed5.json > /dev/null 2> stderr.txt ||
  fail "compare --seed 5 exited $?: $(cat stderr.txt)"
grep -q '"seed_spread": {"seeds": \[5, 6\], "policies": \[' spread.json || fail "no seed_spread for seeds 5-6"
d5=$(sed -n 's/.*"policy": "hold", "real".*"ks_d": \([^,]*\),.*/\1/p' seed5.json)
grep -q "{\"policy\": \"hold\", \"ks_d\": \[$d5, " spread.json || fail "hold: the spread's D at seed 5 is not --seed 5's ($d5)"
set +e
"$B" compare --domain keepaway --real "$MINI" --episodes 30 --spread-seeds 9-1 > bad.out 2> bad.err
rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "^chat-bench: error: --spread-seeds: FIRST-LAST must hold 1 to 64 seeds, got '9-1'" bad.err ||
  fail "--spread-seeds 9-1: exit $rc, $(cat bad.err)"

# refuse EXPECTED-MESSAGE-PREFIX DIR: exit 2, one stderr line starting with the expected text, no output written
refuse() {
  expect=$1
  dir=$2
  rm -f bad.md bad.json bad_hand.svg bad_hold.svg
  set +e
  "$B" compare --domain keepaway --real "$dir" --episodes 10 --md bad.md --json bad.json --svg bad > bad.out 2> bad.err
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "$dir: exit $rc, expected 2"
  # stderr: progress lines ("compare: reading ..."), then the one error line
  [ "$(grep -c 'error' bad.err)" -eq 1 ] || fail "$dir: expected one error line on stderr, got: $(cat bad.err)"
  case "$(tail -n 1 bad.err)" in "chat-bench: error: $expect"*) ;; *) fail "$dir: expected '$expect', got '$(cat bad.err)'" ;; esac
  for f in bad.md bad.json bad_hand.svg bad_hold.svg bad.md.tmp bad.json.tmp bad_hand.svg.tmp bad_hold.svg.tmp; do test ! -e "$f" || fail "$dir: $f written"; done
  [ ! -s bad.out ] || fail "$dir: wrote to stdout"
}
copy() { rm -rf "$1" && mkdir "$1" && cp "$MINI"/* "$1"/; }

refuse "nowhere: error: not a directory" nowhere
copy nofile && rm nofile/runs.csv
refuse "nofile/runs.csv: error: cannot open" nofile
copy badcsv && sed -i '3s/,37,o$/,x,o/' badcsv/episodes.csv
refuse "badcsv/episodes.csv:3: error: column 'duration_cycles': expected a number, got 'x'" badcsv
copy cut && zcat "$MINI/v19-hold-log.rcg.gz" | head -c 200000 | gzip -n > cut/v19-hold-log.rcg.gz
refuse "cut/v19-hold-log.rcg.gz:" cut
grep -q "error: truncated log (last line has no newline)" bad.err || fail "cut: not the truncated-log message: $(cat bad.err)"
copy badgz && head -c 20000 "$MINI/v19-hold-log.rcg.gz" > badgz/v19-hold-log.rcg.gz
refuse "badgz/v19-hold-log.rcg.gz: error: truncated gzip data" badgz
copy norows && head -n 1 "$MINI/runs.csv" > norows/runs.csv
refuse "norows/runs.csv: error: no runs (a header and no rows)" norows
copy nokwy && grep '^#' "$MINI/v19-hand-log.kwy" > nokwy/v19-hand-log.kwy
refuse "nokwy/v19-hand-log.kwy:" nokwy
grep -q "error: no episodes (the header and no episode lines)" bad.err || fail "nokwy: not the no-episodes message: $(cat bad.err)"
echo "compare_check: ok"
