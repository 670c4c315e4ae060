#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# keepaway_distribution_check.sh: does a change move Keepaway's episode-duration distributions? Runs the benchmark
# policies with two chat-bench builds at the same seeds, pools each build's durations per policy and compares the two
# pools by a two-sample KS test (`chat-bench ks`). This is the direct test of issue 21's "must not move the
# distributions": the real-server gate at one seed cannot tell a moved distribution from another draw of the same one.
# Usage: bench/keepaway_distribution_check.sh OLD_CHAT_BENCH NEW_CHAT_BENCH [--seeds FIRST-LAST=101-116]
#          [--episodes N=2000] [--policies LIST=hand,random,hold] [--ks CHAT_BENCH=NEW, the build whose `ks` compares]
# Prints one table per policy; exits 1 when any policy's D exceeds its 5 % critical value, 2 on bad arguments.
set -euo pipefail
usage() { sed -n '7,8p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 2 ] || usage
old=$1 new=$2
shift 2
seeds=101-116 episodes=2000 policies=hand,random,hold ks=$new
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=${2:?}; shift 2 ;;
    --episodes) episodes=${2:?}; shift 2 ;;
    --policies) policies=${2:?}; shift 2 ;;
    --ks) ks=${2:?}; shift 2 ;;
    *) echo "keepaway_distribution_check: unknown argument '$1'" >&2; usage ;;
  esac
done
for b in "$old" "$new" "$ks"; do [ -x "$b" ] || { echo "keepaway_distribution_check: $b: not an executable" >&2; exit 2; }; done
[[ $seeds =~ ^([0-9]+)-([0-9]+)$ ]] && [ "${BASH_REMATCH[1]}" -le "${BASH_REMATCH[2]}" ] ||
  { echo "keepaway_distribution_check: --seeds expects FIRST-LAST, got '$seeds'" >&2; exit 2; }
lo=${BASH_REMATCH[1]} hi=${BASH_REMATCH[2]}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
differ=0
for policy in ${policies//,/ }; do
  a="" b=""
  for s in $(seq "$lo" "$hi"); do
    for side in old new; do
      bin=$old
      [ $side = new ] && bin=$new
      f="$work/$side-$policy-$s.kwy"
      "$bin" eval --domain keepaway --policy "$policy" --episodes "$episodes" --seed "$s" --kwy "$f" > /dev/null 2> "$work/err" ||
        { echo "keepaway_distribution_check: $bin eval --policy $policy --seed $s failed: $(cat "$work/err")" >&2; exit 2; }
      if [ $side = old ]; then a="$a${a:+,}$f"; else b="$b${b:+,}$f"; fi
    done
  done
  echo "## $policy: seeds $lo-$hi, $episodes episodes each"
  echo
  "$ks" ks --domain keepaway --a "$a" --b "$b" --label-a old --label-b new --json "$work/ks.json"
  echo
  grep -q '"differ_05": true' "$work/ks.json" && differ=1
done
exit $differ
