#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# faults.sh: fault tests for chat-train's outputs (tools/train/include/chatrl/train/atomic_file.hpp). For every way a write can
# fail or be cut short, the user's existing output file must survive byte for byte and the tool must say what
# happened:
#   1. the output's directory is a file (ENOTDIR)             -> located error, exit 2, old file intact
#   2. a file-size limit (ulimit -f, SIGXFSZ ignored: EFBIG)  -> "write failed: File too large", exit 2
#   3. a full disk: a 64 KiB tmpfs in a private mount namespace (needs unshare -m, skipped without it)
#                                                            -> "write failed: No space left on device", exit 2
#   4. killed inside the write (ulimit -f, SIGXFSZ default)   -> killed by the signal, old file intact
#   5. SIGTERM while the output is being written (OUT.tmp is a FIFO, so the open blocks inside the write)
#                                                            -> "interrupted ... untouched", exit 143, no OUT.tmp
#   6. SIGTERM during a long recording, before any output     -> exit 143, old file intact, no OUT.tmp
# Usage: faults.sh <chat-train> <scratch-dir>
set -u
tool="$1"
dir="$2"
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }

"$tool" record --domain keepaway --source simple-response --episodes 3 --seed 1 --out demo.csv > /dev/null 2>&1 ||
  { echo "setup: record failed"; exit 1; }
precious="precious model the user had; must survive"
reset() { printf '%s\n' "$precious" > "$1"; rm -f "$1.tmp"; }
intact() { [ "$(cat "$1")" = "$precious" ]; }
fit() { "$tool" fit --model tree --in demo.csv --name t --out "$@"; }

# 1. ENOTDIR
touch afile
fit afile/out.hpp > out1.txt 2> err1.txt
rc=$?
if [ $rc -eq 2 ] && grep -q "^afile/out.hpp:1:1: error: not a directory: afile$" err1.txt &&
   [ ! -s out1.txt ] && [ ! -e afile.tmp ]; then pass "1 directory is a file: $(cat err1.txt)"; else fail "1 rc=$rc $(cat err1.txt)"; fi

# 2. EFBIG: the header (about 35 KB) exceeds a 4 KiB limit
reset model.hpp
(trap '' XFSZ; ulimit -f 4; exec "$tool" fit --model tree --in demo.csv --name t --out model.hpp) > out2.txt 2> err2.txt
rc=$?
if [ $rc -eq 2 ] && intact model.hpp && [ ! -e model.hpp.tmp ] &&
   grep -q "^model.hpp:1:1: error: write failed: File too large (model.hpp untouched)$" err2.txt; then
  pass "2 file-size limit: $(cat err2.txt)"
else
  fail "2 rc=$rc $(cat err2.txt)"
fi

# 3. ENOSPC on a real full file system
if unshare -m true 2> /dev/null || unshare -rm true 2> /dev/null; then
  flag=-m
  unshare -m true 2> /dev/null || flag=-rm
  mkdir -p small
  # shellcheck disable=SC2016
  unshare $flag bash -c '
    mount -t tmpfs -o size=64k chatrl-faults small || exit 99
    printf "%s\n" "$3" > small/model.hpp
    dd if=/dev/zero of=small/filler bs=1k count=56 2> /dev/null
    "$1" fit --model tree --in demo.csv --name t --out small/model.hpp > out3.txt 2> err3.txt
    echo $? > rc3.txt
    cp small/model.hpp after3.txt
    ls small > ls3.txt' _ "$tool" "$dir" "$precious"
  rc=$(cat rc3.txt 2> /dev/null || echo none)
  if [ "$rc" = none ]; then
    echo "skip: 3 full disk (cannot mount a tmpfs here)"
  elif [ "$rc" -eq 2 ] && [ "$(cat after3.txt)" = "$precious" ] && ! grep -q tmp ls3.txt &&
       grep -q "^small/model.hpp:1:1: error: write failed: No space left on device (small/model.hpp untouched)$" err3.txt; then
    pass "3 full disk: $(cat err3.txt)"
  else
    fail "3 rc=$rc $(cat err3.txt 2> /dev/null) files: $(cat ls3.txt 2> /dev/null)"
  fi
else
  echo "skip: 3 full disk (no unshare -m)"
fi

# 4. killed inside the write: SIGXFSZ's default action terminates the process in write(2)
reset model.hpp
(ulimit -f 4; exec "$tool" fit --model tree --in demo.csv --name t --out model.hpp) > out4.txt 2> err4.txt
rc=$?
if [ $rc -eq $((128 + 25)) ] && intact model.hpp; then
  pass "4 killed inside the write (status $rc): model.hpp intact; stale model.hpp.tmp: $([ -e model.hpp.tmp ] && echo yes || echo no)"
  fit model.hpp > /dev/null 2>&1 && [ ! -e model.hpp.tmp ] && grep -q "FORMAT_VERSION" model.hpp &&
    pass "4 the next run replaces the stale tmp" || fail "4 rerun after a kill"
else
  fail "4 rc=$rc $(cat err4.txt)"
fi

# 5. SIGTERM while the output is open for writing
reset model.hpp
mkfifo model.hpp.tmp
"$tool" fit --model tree --in demo.csv --name t --out model.hpp > out5.txt 2> err5.txt &
pid=$!
for _ in $(seq 1 400); do  # the fit takes ~30 ms (more under ASan), then blocks opening the FIFO (no reader)
  grep -qiE "wait_for_partner|fifo|pipe" /proc/$pid/wchan 2> /dev/null && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
rc=$?
if [ $rc -eq 143 ] && intact model.hpp && [ ! -e model.hpp.tmp ] &&
   grep -q "^chat-train: interrupted while writing model.hpp; removed model.hpp.tmp, model.hpp is untouched$" err5.txt; then
  pass "5 SIGTERM during the write: $(cat err5.txt)"
else
  fail "5 rc=$rc $(cat err5.txt) tmp: $(ls -l model.hpp.tmp 2>&1)"
fi
rm -f model.hpp.tmp

# 6. SIGTERM during a long recording (before any output exists)
reset demo_out.csv
"$tool" record --domain keepaway --source simple-response --episodes 1000000 --seed 1 --out demo_out.csv \
  > out6.txt 2> err6.txt &
pid=$!
sleep 0.5
kill -TERM $pid
wait $pid
rc=$?
if [ $rc -eq 143 ] && intact demo_out.csv && [ ! -e demo_out.csv.tmp ]; then
  pass "6 SIGTERM during recording: demo_out.csv intact"
else
  fail "6 rc=$rc $(cat err6.txt)"
fi

if [ $failures -ne 0 ]; then
  echo "$failures fault test(s) failed"
  exit 1
fi
echo "all fault tests passed"
