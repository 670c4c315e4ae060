#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# keepaway-insn-per-cycle.sh: instructions per simulated Keepaway cycle on the MCU cores under QEMU, the MCU twin of
# bench/host-insn-count.sh. Runs keepaway-demo (learning keepers, the framework's parameters) and chatrl-empty
# under the TCG plugin port/tools/insncount.c and divides keepaway-demo's total, less chatrl-empty's (start-up and
# exit), by the simulated cycles of its last line ("final episodes E cycles N ..."). The demo's per-episode weight
# checksums stay in the count (about 0.5 % of it). Instructions, not cycles; exactly repeatable.
# Usage: keepaway-insn-per-cycle.sh [--program <name>=keepaway-demo] [--plugin <libinsncount.so>] [--cc <host cc>]
#                                   [--json <file>] <cpu>=<mcu-build-dir>...     (cpu: m4 m3 m0plus m33 m7 rv32)
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
. "$here/qemu-machine.sh"
program=keepaway-demo
plugin=""
cc_tool="${CC:-cc}"
json=""
builds=()
die() { echo "keepaway-insn-per-cycle.sh: error: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --help|-h) sed -n '3,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --program|--plugin|--cc|--json)
      [ $# -ge 2 ] || die "$1 needs a value (see --help)"
      case "$1" in
        --program) program="$2" ;;
        --plugin) plugin="$2" ;;
        --cc) cc_tool="$2" ;;
        --json) json="$2" ;;
      esac
      shift 2 ;;
    *=*) builds+=("$1"); shift ;;
    *) die "unexpected argument '$1' (see --help)" ;;
  esac
done
[ "${#builds[@]}" -gt 0 ] || die "no <cpu>=<mcu-build-dir> given (see --help)"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if [ -z "$plugin" ]; then
  plugin="$work/libinsncount.so"
  "$cc_tool" -O2 -shared -fPIC -fvisibility=hidden -o "$plugin" "$here/../../port/tools/insncount.c"
fi

# total <cpu> <elf> <out>: the program's whole instruction count (the plugin's markers at addresses never run)
total() {
  local cpu="$1" elf="$2" out="$3" emulator machine
  qemu_machine "$cpu" qemu-system-arm qemu-system-riscv32 || die "unknown cpu '$cpu' (m4 m3 m0plus m33 m7 rv32)"
  [ -f "$elf" ] || die "$elf: no such file (build the MCU programs first)"
  if ! timeout 900 "$emulator" "${machine[@]}" -nographic -monitor none -semihosting-config enable=on,target=native \
      -plugin "$plugin,begin=0x2,end=0x4" -d plugin -D "$out.log" -kernel "$elf" </dev/null >"$out" 2>"$out.err"; then
    die "$elf: QEMU run failed ($(tail -1 "$out.err" 2>/dev/null))"
  fi
  sed -n 's/^chatrl-insncount total \([0-9]*\) .*/\1/p' "$out.log"
}

rows=()
printf '%s: instructions per simulated cycle under QEMU (whole program less chatrl-empty)\n' "$program"
printf '%-6s %12s %8s %12s\n' cpu instructions cycles per-cycle
for build in "${builds[@]}"; do
  cpu="${build%%=*}"
  dir="${build#*=}/programs"
  all="$(total "$cpu" "$dir/$program.elf" "$work/$cpu.out")"
  empty="$(total "$cpu" "$dir/chatrl-empty.elf" "$work/$cpu-empty.out")"
  cycles="$(awk '$1 == "final" && $4 == "cycles" { print $5 }' "$work/$cpu.out")"
  [ -n "$all" ] && [ -n "$empty" ] || die "$cpu: no instruction count from the plugin"
  [ -n "$cycles" ] && [ "$cycles" -gt 0 ] || die "$cpu: $program printed no 'final ... cycles N' line"
  per=$(( (all - empty + cycles / 2) / cycles ))
  printf '%-6s %12d %8d %12d\n' "$cpu" "$((all - empty))" "$cycles" "$per"
  rows+=("{\"cpu\":\"$cpu\",\"instructions\":$((all - empty)),\"cycles\":$cycles,\"per_cycle\":$per}")
done

if [ -n "$json" ]; then
  {
    printf '{"program":"%s","unit":"instructions per simulated cycle","results":[' "$program"
    (IFS=,; printf '%s' "${rows[*]}")
    printf ']}\n'
  } >"$json.tmp"
  mv "$json.tmp" "$json"
fi
