#!/bin/sh
# SPDX-License-Identifier: MIT
# distribution_check_test.sh CHAT_BENCH CHECK_SCRIPT: the bench:distribution-check ctest (see bench/CMakeLists.txt).
set -eu
B=$1
CHECK=$2
fail() { echo "distribution_check_test: FAIL: $*" >&2; exit 1; }
# One build against itself: every policy's pools are the same episodes, D = 0, exit 0.
bash "$CHECK" "$B" "$B" --seeds 1-2 --episodes 100 > same.md 2> same.err || fail "same build: exit $?, $(cat same.err)"
[ "$(grep -c '^KS D 0.0000, p 1; ' same.md)" -eq 3 ] || fail "same build: D is not 0 for all three policies: $(cat same.md)"
grep -q '^| old | 2 | ' same.md || fail "no 'old' row with 2 logs: $(cat same.md)"
# Two seed sets of one build, through ks directly: the same distribution, no difference at 5 %.
for s in 1 2 3 4; do "$B" eval --domain keepaway --policy hand --episodes 300 --seed $s --kwy h$s.kwy > /dev/null 2>&1; done
"$B" ks --domain keepaway --a h1.kwy,h2.kwy --b h3.kwy,h4.kwy --json ks.json > ks.md 2> ks.err || fail "ks: exit $?, $(cat ks.err)"
grep -q '"differ_05": false' ks.json || fail "two seed sets differ at 5 %: $(cat ks.md)"
grep -q '"episodes": 600' ks.json || fail "not 600 episodes a set: $(cat ks.json)"
# Bad input: a missing log, a header-only log, an empty list entry: one line, exit 2, nothing on stdout.
printf '# Keepers: 3\n' > head.kwy
for args in "--a h1.kwy --b nothere.kwy" "--a h1.kwy --b head.kwy" "--a h1.kwy,,h3.kwy --b h2.kwy"; do
  set +e
  # shellcheck disable=SC2086
  "$B" ks --domain keepaway $args > bad.out 2> bad.err
  rc=$?
  set -e
  [ "$rc" -eq 2 ] && [ "$(wc -l < bad.err)" -eq 1 ] && [ ! -s bad.out ] || fail "ks $args: exit $rc, $(cat bad.err)"
done
echo "distribution_check_test: ok"
