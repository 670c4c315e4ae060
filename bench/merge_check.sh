#!/bin/sh
# SPDX-License-Identifier: MIT
# merge_check.sh CHAT_BENCH: the bench:merge ctest. A tiny experiment per domain runs once over trials 0:2 and
# once as the slices 0:1 and 1:2; `chat-bench merge` of the slices must give the same JSON (wall_s aside), CSV
# and SVG. Then merge must refuse, with exit 2, one line naming the file and no output: overlapping, missing,
# mismatched (other settings, other domain) and malformed slices.
set -eu
B=$1
fail() { echo "merge_check: FAIL: $*" >&2; exit 1; }
nowall() { sed 's/"wall_s": [^,]*,//' "$1"; }

check_domain() {
  name=$1; shift
  "$B" experiment "$@" --trials 2 --threads 1 --json "$name-full.json" --csv "$name-full.csv" --svg "$name-full.svg" >/dev/null 2>&1
  "$B" experiment "$@" --trials 2 --threads 1 --trial-range 0:1 --json "$name-0.json" >/dev/null 2>&1
  "$B" experiment "$@" --trials 2 --threads 1 --trial-range 1:2 --json "$name-1.json" >/dev/null 2>&1
  "$B" merge --json "$name-m.json" --csv "$name-m.csv" --svg "$name-m.svg" --md "$name-m.md" "$name-1.json" "$name-0.json" >/dev/null
  nowall "$name-full.json" > "$name-full.nowall"
  nowall "$name-m.json" > "$name-m.nowall"
  cmp "$name-full.nowall" "$name-m.nowall" || fail "$name: merged JSON differs from the unsliced run's"
  cmp "$name-full.csv" "$name-m.csv" || fail "$name: merged CSV differs"
  cmp "$name-full.svg" "$name-m.svg" || fail "$name: merged SVG differs"
  test -s "$name-m.md" || fail "$name: no merged table"
}

# refuse EXPECTED-FILE SLICES...: exit 2, one stderr line naming EXPECTED-FILE, no output written
refuse() {
  expect=$1; shift
  rm -f refused.json
  set +e
  "$B" merge --json refused.json "$@" >/dev/null 2>refused.err
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "merge $* exited $rc, expected 2"
  [ "$(wc -l < refused.err)" -eq 1 ] || fail "merge $*: expected one error line, got: $(cat refused.err)"
  grep -q "$expect" refused.err || fail "merge $*: error does not name $expect: $(cat refused.err)"
  [ ! -e refused.json ] || fail "merge $*: wrote output despite the error"
}

check_domain ka --domain keepaway --methods no-prior,hat2 --hours 0.05
check_domain mario --domain mario --methods no-prior,hat1 --episodes 30 --block 10

"$B" experiment --domain keepaway --methods no-prior,hat2 --hours 0.06 --trials 2 --threads 1 --trial-range 1:2 \
    --json ka-other.json >/dev/null 2>&1
head -c 200 ka-0.json > ka-bad.json
refuse ka-0.json ka-0.json ka-0.json ka-1.json    # overlap
refuse ka-1.json ka-1.json                         # trial 0 missing
refuse ka-0.json ka-0.json                         # trial 1 missing
refuse ka-other.json ka-0.json ka-other.json       # --hours differs
refuse mario-1.json ka-0.json mario-1.json         # other domain
refuse ka-bad.json ka-0.json ka-bad.json           # malformed
refuse nosuch.json ka-0.json nosuch.json           # unreadable
echo "merge_check: ok"
