#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# size-report.sh: flash and RAM of every chatrl MCU program, and of each component by difference between
# programs (arm-none-eabi-size, Berkeley format: flash = text + data, static RAM = data + bss; the stack,
# __stack_size in port/mcu/sections.ld, comes on top). The baseline program (chatrl-empty: start-up code and
# semihosting only) is subtracted to give what each program adds; COMPONENTS below names program pairs whose
# difference is one component. --stack-dir <dir>: also the stack high-water mark of each program's QEMU run, read
# from <dir>/<cpu>/<program>/mcu.err (the host build's identity tests leave it there: the start-up paints the
# reserved stack and reports the deepest word written). Run by the host build's mcu:size-report test; prints a
# table, optionally JSON. Cores: any <cpu> name (m4 m3 m0plus m33 m7 rv32); arm-none-eabi-size reads RV32 ELF too.
# Usage: size-report.sh [--size <size>] [--baseline <program>] [--stack-dir <dir>] [--json <file>] <cpu>=<build-dir>...
set -euo pipefail

size_tool=arm-none-eabi-size
baseline=chatrl-empty
json=""
stack_dir=""
builds=()
while [ $# -gt 0 ]; do
  case "$1" in
    --size) size_tool="$2"; shift 2 ;;
    --baseline) baseline="$2"; shift 2 ;;
    --json) json="$2"; shift 2 ;;
    --stack-dir) stack_dir="$2"; shift 2 ;;
    --help|-h) sed -n '3,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *=*) builds+=("$1"); shift ;;
    *) echo "size-report.sh: error: unexpected argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [ "${#builds[@]}" -eq 0 ]; then
  echo "size-report.sh: error: no <cpu>=<build-dir> given (see --help)" >&2; exit 2
fi

# component|program|reference program: component size = size(program) - size(reference)
COMPONENTS=(
  "start-up + semihosting I/O|chatrl-empty|"
  "console write + formatting (Line, decimal)|chatrl-hello|chatrl-empty"
  "mountain car simulator|mountain-car-sim|chatrl-hello"
  "agent: CMAC + Q + SARSA + eps-greedy, weights|mountain-car-demo|mountain-car-sim"
  "models: GPHAT + J48 + int8 MLP + PPR, checks|model-bench|chatrl-hello"
)

declare -A text data bss stack
rows=()
for build in "${builds[@]}"; do
  cpu="${build%%=*}"
  dir="${build#*=}/programs"
  if ! compgen -G "$dir/*.elf" >/dev/null; then
    echo "size-report.sh: error: $dir: no .elf files (build the MCU programs first)" >&2; exit 1
  fi
  for elf in "$dir"/*.elf; do
    program="$(basename "$elf" .elf)"
    read -r t d b _ < <("$size_tool" "$elf" | awk 'NR == 2 { print $1, $2, $3 }')
    text["$cpu/$program"]=$t; data["$cpu/$program"]=$d; bss["$cpu/$program"]=$b
    stack["$cpu/$program"]="-"
    err="$stack_dir/$cpu/$program/mcu.err"
    if [ -n "$stack_dir" ] && [ -f "$err" ]; then
      s=$(sed -n 's/^chatrl: stack high-water \([0-9]*\) of [0-9]* bytes$/\1/p' "$err" | tail -1)
      [ -n "$s" ] && stack["$cpu/$program"]=$s
    fi
    rows+=("$cpu/$program")
  done
done

printf '%-6s %-24s %8s %6s %8s %8s %8s %10s %8s %6s\n' cpu program text data bss flash RAM "+flash" "+RAM" stack
for key in "${rows[@]}"; do
  cpu="${key%%/*}"; program="${key#*/}"
  t=${text[$key]}; d=${data[$key]}; b=${bss[$key]}
  flash=$((t + d)); ram=$((d + b))
  base="$cpu/$baseline"
  if [ -n "${text[$base]:-}" ]; then
    dflash=$((flash - text[$base] - data[$base])); dram=$((ram - data[$base] - bss[$base]))
  else
    dflash="-"; dram="-"
  fi
  printf '%-6s %-24s %8d %6d %8d %8d %8d %10s %8s %6s\n' "$cpu" "$program" "$t" "$d" "$b" "$flash" "$ram" "$dflash" "$dram" \
    "${stack[$key]}"
done
echo "(bytes; flash = text + data, RAM = data + bss without the stack; +flash/+RAM: minus $baseline; stack: high-water"
echo " mark of the QEMU run, '-' when none was recorded)"

echo
printf '%-6s %-44s %8s %8s\n' cpu component flash RAM
components_json=()
for build in "${builds[@]}"; do
  cpu="${build%%=*}"
  for entry in "${COMPONENTS[@]}"; do
    IFS='|' read -r name program reference <<<"$entry"
    key="$cpu/$program"
    [ -n "${text[$key]:-}" ] || continue
    flash=$((text[$key] + data[$key])); ram=$((data[$key] + bss[$key]))
    if [ -n "$reference" ]; then
      ref="$cpu/$reference"
      [ -n "${text[$ref]:-}" ] || continue
      flash=$((flash - text[$ref] - data[$ref])); ram=$((ram - data[$ref] - bss[$ref]))
    fi
    printf '%-6s %-44s %8d %8d\n' "$cpu" "$name" "$flash" "$ram"
    components_json+=("{\"cpu\":\"$cpu\",\"component\":\"$name\",\"flash\":$flash,\"ram\":$ram}")
  done
done

if [ -n "$json" ]; then
  {
    echo '{"programs":['
    sep=""
    for key in "${rows[@]}"; do
      st="${stack[$key]}"; [ "$st" = "-" ] && st=null
      printf '%s{"cpu":"%s","program":"%s","text":%d,"data":%d,"bss":%d,"stack":%s}' "$sep" "${key%%/*}" "${key#*/}" \
        "${text[$key]}" "${data[$key]}" "${bss[$key]}" "$st"
      sep=$',\n'
    done
    printf '\n],"components":[\n'
    (IFS=$'\n'; sed 's/}$/},/;$ s/},$/}/' <<<"${components_json[*]}")
    echo ']}'
  } >"$json.tmp"
  mv "$json.tmp" "$json"
fi
