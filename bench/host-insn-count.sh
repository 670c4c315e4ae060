#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# host-insn-count.sh: deterministic host (x86-64) instructions per simulated Keepaway cycle with learning on,
# counted by valgrind's callgrind: the speed measure that this shared VM's 2x swings in wall-clock time do not
# move. Runs `chat-bench learn --domain keepaway --method no-prior --trials 1 --threads 1 --seed 1` for two
# lengths and divides the difference of the instruction totals by the difference of the simulated cycles (the
# sum of the .kwy durations), so start-up and every per-run cost cancel. Repeatable for one binary to a few hundred
# instructions in 10^8 (chat-bench prints its own wall-clock figures), i.e. to under one per cycle.
# Usage: host-insn-count.sh [--bench <chat-bench>] [--hours-a H=0.1] [--hours-b H=0.3] [--params P=framework]
#                           [--top N] [--json <file>]      (--top: the N functions of most inclusive cost)
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
bench="$here/../build/default/bench/chat-bench"
hours_a=0.1
hours_b=0.3
params=framework
top=0
json=""
die() { echo "host-insn-count.sh: error: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --help|-h) sed -n '3,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --bench|--hours-a|--hours-b|--params|--top|--json)
      [ $# -ge 2 ] || die "$1 needs a value (see --help)"
      case "$1" in
        --bench) bench="$2" ;;
        --hours-a) hours_a="$2" ;;
        --hours-b) hours_b="$2" ;;
        --params) params="$2" ;;
        --top) top="$2" ;;
        --json) json="$2" ;;
      esac
      shift 2 ;;
    *) die "unexpected argument '$1' (see --help)" ;;
  esac
done
[[ "$top" =~ ^[0-9]+$ ]] || die "--top '$top': not a whole number"
for h in "$hours_a" "$hours_b"; do
  [[ "$h" =~ ^[0-9]*\.?[0-9]+$ ]] || die "--hours-a/--hours-b '$h': not a positive number of hours"
done
[ -x "$bench" ] || die "$bench: no chat-bench there (build it, or pass --bench)"
command -v valgrind >/dev/null 2>&1 || die "valgrind not found (Debian package valgrind)"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# run H: sets insns and cycles; a failed run exits 2 with chat-bench's own message
run() {
  local h="$1"
  if ! valgrind --tool=callgrind --callgrind-out-file="$work/cg.$h" "$bench" learn --domain keepaway \
    --method no-prior --hours "$h" --trials 1 --threads 1 --seed 1 --params "$params" --kwy "$work/$h.kwy" \
    --json >/dev/null 2>"$work/err.$h"; then
    die "the run of $h h failed: $(grep -v '^==' "$work/err.$h" | grep . | tail -1 || echo 'chat-bench learn under valgrind')"
  fi
  insns="$(sed -n 's/.*I *refs: *\([0-9,]*\).*/\1/p' "$work/err.$h" | tr -d ,)"
  cycles="$(awk '!/^#/ && NF >= 4 { s += $4 } END { print s + 0 }' "$work/$h.kwy")"
  [ -n "$insns" ] && [ "$cycles" -gt 0 ] || die "the run of $h h gave no instruction or cycle count"
}

echo "host-insn-count.sh: callgrind over $hours_a h and $hours_b h ($params parameters)..." >&2
run "$hours_a"; ia=$insns; ca=$cycles
run "$hours_b"; ib=$insns; cb=$cycles
[ "$cb" -gt "$ca" ] || die "--hours-b must simulate more cycles than --hours-a"
per_cycle=$(( (ib - ia) / (cb - ca) ))
printf 'instructions: %s over %s cycles, %s over %s cycles\n' "$ia" "$ca" "$ib" "$cb"
printf 'instructions per simulated cycle (learning on): %s\n' "$per_cycle"
printf 'a 20-hour trial (720,000 cycles): %s instructions\n' "$(( per_cycle * 720000 ))"
if [ "$top" -gt 0 ]; then
  echo "most inclusive cost, $hours_b h run (instructions per cycle, share):"
  callgrind_annotate --inclusive=yes "$work/cg.$hours_b" 2>/dev/null | python3 -c '
import re, sys
cycles, n, k = int(sys.argv[1]), int(sys.argv[2]), 0
for line in sys.stdin:  # read to the end: stopping early would kill callgrind_annotate (SIGPIPE) and the script
    if k >= n:
        continue
    m = re.match(r"\s*([0-9,]+) \(\s*([0-9.]+)%\)\s+(\S.*)$", line)
    if not m or re.search(r"start_thread|_Invoker|\?\?\?:0x|PROGRAM TOTALS", m.group(3)):
        continue
    name = re.sub(r"\s*\[[^]]*\]$", "", m.group(3)).replace("???:", "")
    while re.search(r"<[^<>]*>", name):
        name = re.sub(r"<[^<>]*>", "", name)
    name = re.sub(r"\(.*", "", name)
    print("  %9d  %5s %%  %s" % (int(m.group(1).replace(",", "")) // cycles, m.group(2), name))
    k += 1
' "$cb" "$top"
fi
if [ -n "$json" ]; then
  printf '{"params": "%s", "hours": [%s, %s], "instructions": [%s, %s], "cycles": [%s, %s], "instructions_per_cycle": %s}\n' \
    "$params" "$hours_a" "$hours_b" "$ia" "$ib" "$ca" "$cb" "$per_cycle" >"$json.tmp"
  mv "$json.tmp" "$json"
fi
