#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# insn-count.sh: deterministic instruction counts per agent call on every chatrl MCU core under QEMU (m4:
# mps2-an386, m3 and m0plus: mps2-an385, m33: mps2-an505, m7: mps2-an500, rv32: virt), with the self-written TCG
# plugin port/tools/insncount.c (the same plugin on qemu-system-arm and qemu-system-riscv32). The bench program prints a
# line "bench <label>" before each chatrl_bench_begin()/chatrl_bench_end() window; the plugin logs each window's
# instruction count in the same order. Output: per label and CPU, calls, min/mean/max instructions, with the
# marker overhead (the "empty" window: the two marker calls themselves) subtracted. Instructions, not cycles:
# QEMU models no pipeline or wait states. Exactly repeatable; a benchmark, not a pass/fail test.
# Usage: insn-count.sh [--program <name>] [--plugin <libinsncount.so>] [--cc <host cc>] [--work-dir <dir>]
#                      [--json <file>] [--qemu <qemu-system-arm>] [--nm <arm nm>] [--qemu-riscv32 <qemu>]
#                      [--nm-riscv <nm>] <cpu>=<mcu-build-dir>...     (cpu: m4 m3 m0plus m33 m7 rv32)
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
. "$here/qemu-machine.sh"
program=mountain-car-bench
plugin=""
cc_tool="${CC:-cc}"
work_dir=""
json=""
qemu=qemu-system-arm
nm_tool=arm-none-eabi-nm
qemu_riscv32=qemu-system-riscv32
nm_riscv=riscv64-unknown-elf-nm
builds=()
while [ $# -gt 0 ]; do
  case "$1" in
    --program) program="$2"; shift 2 ;;
    --plugin) plugin="$2"; shift 2 ;;
    --cc) cc_tool="$2"; shift 2 ;;
    --work-dir) work_dir="$2"; shift 2 ;;
    --json) json="$2"; shift 2 ;;
    --qemu) qemu="$2"; shift 2 ;;
    --nm) nm_tool="$2"; shift 2 ;;
    --qemu-riscv32) qemu_riscv32="$2"; shift 2 ;;
    --nm-riscv) nm_riscv="$2"; shift 2 ;;
    --help|-h) sed -n '3,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *=*) builds+=("$1"); shift ;;
    *) echo "insn-count.sh: error: unexpected argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [ "${#builds[@]}" -eq 0 ]; then
  echo "insn-count.sh: error: no <cpu>=<mcu-build-dir> given (see --help)" >&2; exit 2
fi
if [ -z "$work_dir" ]; then
  work_dir="$(mktemp -d)"
  trap 'rm -rf "$work_dir"' EXIT
fi
mkdir -p "$work_dir"
if [ -z "$plugin" ]; then
  plugin="$work_dir/libinsncount.so"
  "$cc_tool" -O2 -shared -fPIC -fvisibility=hidden -o "$plugin" "$here/../../port/tools/insncount.c"
fi

results=()   # label|cpu|calls|min|mean|max
for build in "${builds[@]}"; do
  cpu="${build%%=*}"
  elf="${build#*=}/programs/$program.elf"
  if ! qemu_machine "$cpu" "$qemu" "$qemu_riscv32"; then
    echo "insn-count.sh: error: unknown cpu '$cpu' (m4 m3 m0plus m33 m7 rv32)" >&2; exit 2
  fi
  nm_cpu="$nm_tool"
  [ "$cpu" = rv32 ] && nm_cpu="$nm_riscv"
  if [ ! -f "$elf" ]; then
    echo "insn-count.sh: error: $elf: no such file (build the MCU programs first)" >&2; exit 1
  fi
  begin=$("$nm_cpu" "$elf" | awk '$3 == "chatrl_bench_begin" { print "0x" $1 }')
  end=$("$nm_cpu" "$elf" | awk '$3 == "chatrl_bench_end" { print "0x" $1 }')
  if [ -z "$begin" ] || [ -z "$end" ]; then
    echo "insn-count.sh: error: $elf: no chatrl_bench_begin/chatrl_bench_end symbols" >&2; exit 1
  fi
  out="$work_dir/$cpu-$program.out"
  log="$work_dir/$cpu-$program.insns"
  rm -f "$log"
  if ! timeout 120 "$emulator" "${machine[@]}" -nographic -monitor none -semihosting-config enable=on,target=native \
      -plugin "$plugin,begin=$begin,end=$end" -d plugin -D "$log" -kernel "$elf" </dev/null >"$out" 2>"$out.err"; then
    echo "insn-count.sh: error: $elf: QEMU run failed (output in $out, $out.err)" >&2; exit 1
  fi
  # Pair the i-th "bench <label>" line with the i-th window; subtract the smallest "empty" window.
  while IFS= read -r row; do results+=("$row"); done < <(awk -v cpu="$cpu" '
    FNR == NR { if ($1 == "bench") label[nl++] = $2; next }
    $1 == "chatrl-insncount" && $2 == "window" { count[nw++] = $4 }
    END {
      if (nl != nw) { printf "error: %d bench labels but %d windows\n", nl, nw > "/dev/stderr"; exit 1 }
      overhead = -1
      for (i = 0; i < nw; ++i) if (label[i] == "empty" && (overhead < 0 || count[i] < overhead)) overhead = count[i]
      if (overhead < 0) overhead = 0
      for (i = 0; i < nw; ++i) {
        l = label[i]; c = count[i] - overhead
        if (l == "empty") continue
        if (!(l in n)) { order[no++] = l; mn[l] = c; mx[l] = c }
        n[l]++; sum[l] += c; if (c < mn[l]) mn[l] = c; if (c > mx[l]) mx[l] = c
      }
      for (k = 0; k < no; ++k) { l = order[k]; printf "%s|%s|%d|%d|%d|%d|%d\n", l, cpu, n[l], mn[l], int(sum[l] / n[l] + 0.5), mx[l], overhead }
    }' "$out" "$log")
done

printf '%s: instructions per call under QEMU (TCG plugin port/tools/insncount.c; marker overhead subtracted)\n' "$program"
printf '%-28s %-6s %7s %9s %9s %9s\n' call cpu calls min mean max
for row in "${results[@]}"; do
  IFS='|' read -r label cpu calls min mean max overhead <<<"$row"
  printf '%-28s %-6s %7d %9d %9d %9d\n' "$label" "$cpu" "$calls" "$min" "$mean" "$max"
done

if [ -n "$json" ]; then
  {
    printf '{"program":"%s","unit":"instructions","results":[' "$program"
    sep=""
    for row in "${results[@]}"; do
      IFS='|' read -r label cpu calls min mean max overhead <<<"$row"
      printf '%s\n{"call":"%s","cpu":"%s","calls":%d,"min":%d,"mean":%d,"max":%d,"marker_overhead":%d}' \
        "$sep" "$label" "$cpu" "$calls" "$min" "$mean" "$max" "$overhead"
      sep=","
    done
    printf '\n]}\n'
  } >"$json.tmp"
  mv "$json.tmp" "$json"
fi
