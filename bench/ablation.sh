#!/bin/sh
# SPDX-License-Identifier: MIT
# ablation.sh CHAT_BENCH OUT_DIR [TRIALS=10]: why CHAT's prior fades (issue 19, item 1). For each domain, CHAT's
# GPHAT with phi decayed per decision (the paper's text, the default) or per episode (HAT's and policy reuse's
# reading), PhiD in {0.99, 0.999, 0.9999}, and below the threshold a0 or the agent's own epsilon-greedy action,
# each against no-prior on the same seeds (--seed 1, the reported seeds). Writes OUT_DIR/<domain>_<setting>.json and
# .md (chat-bench experiment's), one run per setting; bench/README.md "Why the prior fades" tabulates them.
# Domains: Keepaway simple-response and complex-strategy (20 h), Mario level 0 (3,000 episodes), Cartpole (1,000).
set -eu
B=$1
OUT=$2
TRIALS=${3:-10}
mkdir -p "$OUT"

run() {  # run FILE ARGS...: one experiment into OUT/FILE.{json,md} (sh has no local variables: own names)
  file=$1; shift
  echo "ablation: $file" >&2
  "$B" experiment "$@" --trials "$TRIALS" --seed 1 --json "$OUT/$file.json" --md "$OUT/$file.md" > /dev/null
}

# domain NAME DEFAULT_LOW OTHER_LOW ARGS...: the seven settings of one domain.
domain() {
  dom=$1; low=$2; other=$3; shift 3
  for per in step episode; do
    for phid in 0.99 0.999 0.9999; do
      run "${dom}_${per}_${phid}" "$@" --methods no-prior,gphat --phi-decay "$phid" --phi-decay-per "$per" \
        --low-confidence "$low"
    done
  done
  run "${dom}_low_${other}" "$@" --methods no-prior,gphat --low-confidence "$other"
}

domain keepaway_sr a0 own --domain keepaway --source simple-response
domain keepaway_cs a0 own --domain keepaway --source complex-strategy
domain mario a0 own --domain mario
domain cartpole own a0 --domain cartpole
echo "ablation: done; tables in $OUT/*.md" >&2
