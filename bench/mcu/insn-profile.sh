#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# insn-profile.sh: where an MCU program's instructions go, per function, on one core under QEMU: the TCG plugin
# port/tools/insncount.c in profile mode counts every executed instruction at its address, and each address is
# charged to the function symbol (nm -S) that holds it (exclusive counts: a function inlined into another is
# that one's). Prints the top N functions, per simulated cycle when the program ends with a line
# "final ... cycles N" (the Keepaway demos), else per run. Instructions, not cycles; exactly repeatable.
# Usage: insn-profile.sh [--program <name>=keepaway-demo] [--top N=25] [--plugin <libinsncount.so>] [--cc <host cc>]
#                        <cpu>=<mcu-build-dir>             (cpu: m4 m3 m0plus m33 m7 rv32)
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
. "$here/qemu-machine.sh"
program=keepaway-demo
top=25
plugin=""
cc_tool="${CC:-cc}"
build=""
die() { echo "insn-profile.sh: error: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --help|-h) sed -n '3,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --program|--top|--plugin|--cc)
      [ $# -ge 2 ] || die "$1 needs a value (see --help)"
      case "$1" in
        --program) program="$2" ;;
        --top) top="$2" ;;
        --plugin) plugin="$2" ;;
        --cc) cc_tool="$2" ;;
      esac
      shift 2 ;;
    *=*) [ -z "$build" ] || die "one <cpu>=<mcu-build-dir> only"; build="$1"; shift ;;
    *) die "unexpected argument '$1' (see --help)" ;;
  esac
done
[ -n "$build" ] || die "no <cpu>=<mcu-build-dir> given (see --help)"
[[ "$top" =~ ^[0-9]+$ ]] && [ "$top" -gt 0 ] || die "--top '$top': not a positive whole number"
cpu="${build%%=*}"
elf="${build#*=}/programs/$program.elf"
qemu_machine "$cpu" qemu-system-arm qemu-system-riscv32 || die "unknown cpu '$cpu' (m4 m3 m0plus m33 m7 rv32)"
nm_tool=arm-none-eabi-nm
[ "$cpu" = rv32 ] && nm_tool=riscv64-unknown-elf-nm
[ -f "$elf" ] || die "$elf: no such file (build the MCU programs first)"
command -v "$emulator" >/dev/null 2>&1 || die "$emulator not found"
command -v "$nm_tool" >/dev/null 2>&1 || die "$nm_tool not found"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if [ -z "$plugin" ]; then
  plugin="$work/libinsncount.so"
  "$cc_tool" -O2 -shared -fPIC -fvisibility=hidden -o "$plugin" "$here/../../port/tools/insncount.c"
fi
if ! timeout 900 "$emulator" "${machine[@]}" -nographic -monitor none -semihosting-config enable=on,target=native \
    -plugin "$plugin,profile=on" -d plugin -D "$work/log" -kernel "$elf" </dev/null >"$work/out" 2>"$work/err"; then
  die "$elf: QEMU run failed ($(tail -1 "$work/err" 2>/dev/null))"
fi
cycles="$(awk '$1 == "final" { for (i = 1; i < NF; ++i) if ($i == "cycles") print $(i + 1) }' "$work/out")"
per=1
unit="per run"
if [ -n "$cycles" ] && [ "$cycles" -gt 0 ]; then
  per="$cycles"
  unit="per simulated cycle ($cycles cycles)"
fi
# Function symbols with a size, in address order (nm -n; Thumb addresses have bit 0 set: cleared), then each
# counted address.
"$nm_tool" -S -C -n --defined-only "$elf" | awk '$3 ~ /^[TtWw]$/ && NF >= 4 {
  name = $4; for (i = 5; i <= NF; ++i) name = name " " $i
  print "sym", $1, $2, name }' >"$work/syms"
grep '^chatrl-insncount insn ' "$work/log" | awk '{ print "pc", $3, $4 }' >"$work/pcs"
[ -s "$work/pcs" ] || die "no profile from the plugin (see $emulator's -d plugin output)"
# Each address charged to the symbol that holds it: "<count>\t<function>" per function, then the total.
awk '
  function hex(s,   v, i) { s = tolower(s); sub(/^0x/, "", s); v = 0
    for (i = 1; i <= length(s); ++i) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1
    return v }
  $1 == "sym" { a = hex($2); n++; start[n] = a - a % 2; size[n] = hex($3)
    name[n] = $4; for (i = 5; i <= NF; ++i) name[n] = name[n] " " $i; next }
  $1 == "pc" {
    pc = hex($2); lo = 1; hi = n; k = 0
    while (lo <= hi) { mid = int((lo + hi) / 2); if (start[mid] <= pc) { k = mid; lo = mid + 1 } else hi = mid - 1 }
    f = (k > 0 && pc < start[k] + (size[k] > 2 ? size[k] : 2)) ? name[k] : "(no symbol)"
    cost[f] += $3; total += $3 }
  END { for (f in cost) printf "%d\t%s\n", cost[f], f; printf "%d\t(total)\n", total }
' "$work/syms" "$work/pcs" | sort -t "$(printf '\t')" -k1,1nr >"$work/table"
total="$(awk -F '\t' '$2 == "(total)" { print $1 }' "$work/table")"
printf '%s on %s: instructions %s, exclusive, by function\n' "$program" "$cpu" "$unit"
awk -F '\t' -v per="$per" -v total="$total" -v top="$top" '
  $2 == "(total)" { next }
  shown++ < top {
    name = $2
    while (gsub(/<[^<>]*>/, "", name)) {}   # templates and argument lists shortened to the name
    while (gsub(/\([^()]*\)/, "", name)) {}
    printf "%10.0f %5.1f%%  %s\n", $1 / per, 100 * $1 / total, substr(name, 1, 110) }
  END { printf "%10.0f %5.1f%%  all\n", total / per, 100 }' "$work/table"
