#!/bin/sh
# SPDX-License-Identifier: MIT
# outputs_check.sh CHAT_BENCH SIMPLE_RESPONSE_CSV: the bench:outputs ctest. An output chat-bench cannot write is refused when the
# arguments are read, before anything runs: exit 2, one stderr line naming the path, nothing on stdout, the user's
# files byte for byte as they were and no PATH.tmp left. Each case would otherwise run for seconds first.
set -eu
B=$1
fail() { echo "outputs_check: FAIL: $*" >&2; exit 1; }
printf 'precious\n' > keep.json
printf 'precious\n' > keep.csv
mkdir -p adir
: > afile
# refuse EXPECTED-LINE ARGS...: the command must stop at once with exactly that one stderr line
refuse() {
  expect=$1
  shift
  set +e
  "$B" "$@" > out.txt 2> err.txt
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "$*: exit $rc, expected 2 ($(cat err.txt))"
  [ "$(wc -l < err.txt)" -eq 1 ] || fail "$*: expected one stderr line, got: $(cat err.txt)"
  [ "$(cat err.txt)" = "$expect" ] || fail "$*: expected '$expect', got '$(cat err.txt)'"
  [ ! -s out.txt ] || fail "$*: wrote to stdout"
  for f in keep.json keep.csv; do [ "$(cat $f)" = precious ] || fail "$*: $f changed"; done
  [ -z "$(find . -name '*.tmp' -type f)" ] || fail "$*: left $(find . -name '*.tmp' -type f)"
}
X="experiment --domain cartpole --methods no-prior,hat1 --trials 2 --episodes 20 --block 10 --demo-episodes 1 --threads 1"
# shellcheck disable=SC2086
refuse "chat-bench: error: adir: error: is a directory, not a file (--svg)" $X --json keep.json --csv keep.csv --svg adir
# shellcheck disable=SC2086
refuse "chat-bench: error: keep.json: error: named by both --json and --md" $X --md keep.json --json keep.json
# shellcheck disable=SC2086
refuse "chat-bench: error: nodir/x.csv: error: no such directory: nodir (--csv)" $X --json keep.json --csv nodir/x.csv
# shellcheck disable=SC2086
refuse "chat-bench: error: afile/x.md: error: not a directory: afile (--md)" $X --md afile/x.md
# shellcheck disable=SC2086
refuse "chat-bench: error: option --json needs a value, got ''" $X --json ''
K="experiment --domain keepaway --methods drop-hard-ask --trials 1 --hours 0.2 --seed 7 --threads 1"
# shellcheck disable=SC2086
refuse "chat-bench: error: keep.json: error: named by both --json and --ask-log" $K --json keep.json --ask-log keep.json
# shellcheck disable=SC2086
refuse "chat-bench: error: nodir/a.csv: error: no such directory: nodir (--ask-log)" $K --json keep.json --ask-log nodir/a.csv
refuse "chat-bench: error: adir: error: is a directory, not a file (--csv)" learn --domain cartpole --episodes 20 --trials 1 --block 10 --threads 1 --csv adir
refuse "chat-bench: error: adir: error: is a directory, not a file (--json)" soak --domain keepaway --steps 1000 --json adir
refuse "chat-bench: error: nodir/x.svg: error: no such directory: nodir (--svg)" demo --trials 1 --hours 0.01 --svg nodir/x.svg
refuse "chat-bench: error: keep.json: error: not a directory (paper writes into an existing --out DIR)" paper --out keep.json --quick --threads 1
refuse "chat-bench: error: nodir/x.kwy: error: no such directory: nodir (--kwy)" eval --domain keepaway --policy hand --episodes 10 --kwy nodir/x.kwy
L="learn --domain cartpole --episodes 20 --trials 1 --block 10 --threads 1"
# shellcheck disable=SC2086
refuse "chat-bench: error: out: error: named by both --csv and --svg (one is the other's .tmp)" $L --csv out.tmp --svg out
mkfifo fifo
# shellcheck disable=SC2086
refuse "chat-bench: error: fifo: error: not a regular file (a device, FIFO or socket) (--csv)" $L --csv fifo
[ -p fifo ] || fail "fifo was replaced"
mkdir ask.csv.tmp
# shellcheck disable=SC2086
refuse "chat-bench: error: ask.csv: error: ask.csv.tmp is a directory, in the way (--ask-log)" $K --json keep.json --ask-log ask.csv
rmdir ask.csv.tmp
# paper checks every run's outputs before its first run (the last one's would otherwise fail after minutes).
mkdir -p pdir/cartpole.json
refuse "chat-bench: error: pdir/cartpole.json: error: is a directory, not a file" paper --out pdir --quick --threads 1
# A demonstration no model can be fitted to (one action only, or no rows) is refused before any run, naming it.
SR=$2
grep -v ',[12]$' "$SR" > one.csv
refuse "one.csv:1:1: error: every row is action 0: a confidence model needs at least two actions" \
  experiment --domain keepaway --methods no-prior,gphat --trials 1 --hours 0.05 --threads 1 --demo one.csv --json keep.json
grep '^#\|^[a-z]' "$SR" > rows0.csv
refuse "rows0.csv:1:1: error: no demonstration rows to fit" \
  experiment --domain keepaway --methods dthat --trials 1 --hours 0.05 --threads 1 --demo rows0.csv --json keep.json
# A run that fits no model takes such a demonstration (no-prior reads only its episodes).
"$B" experiment --domain keepaway --methods no-prior --trials 1 --hours 0.05 --threads 1 --demo one.csv > /dev/null 2> err.txt ||
  fail "no-prior with a one-action demonstration: exit $?, $(cat err.txt)"
echo "outputs_check: ok"
