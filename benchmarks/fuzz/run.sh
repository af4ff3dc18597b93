#!/bin/sh
# The recorded fuzzing run of issue 15 item 9 (benchmarks/RESULTS.md, "Fuzzing"), in chunks of about
# five minutes each at low priority so that other work keeps the machine:
#
#   sh benchmarks/fuzz/run.sh rust   CHUNKS PER_READER [FIRST]  # core readers: 4 x PER_READER inputs a chunk
#   sh benchmarks/fuzz/run.sh python CHUNKS EXAMPLES [FIRST]    # Python loaders: 4 x EXAMPLES a chunk
#
# Each chunk uses other seeds (RACINGLINE_FUZZ_SEED = chunk number, from FIRST, default 1), so the chunks add
# up to distinct inputs.
# A failure stops the run and prints the input (Rust) or the shrunk example (Hypothesis).
set -e
cd "$(dirname "$0")/../.."
what=${1:-rust}; chunks=${2:-1}; n=${3:-50000}; first=${4:-1}
i=$first
while [ "$i" -lt $((first + chunks)) ]; do
  start=$(date +%s)
  if [ "$what" = rust ]; then
    RACINGLINE_FUZZ_INPUTS=$n RACINGLINE_FUZZ_SEED=$i nice -n 19 \
      cargo test --release -q --test formats_fuzz -- --nocapture --test-threads 1 | grep inputs
  else
    RACINGLINE_FUZZ_EXAMPLES=$n nice -n 19 python -m pytest -q -p no:cacheprovider --hypothesis-seed=$i \
      --hypothesis-show-statistics tests/test_fuzz_loaders.py | grep -E "passing examples|passed|failed"
  fi
  echo "chunk $i: $(( $(date +%s) - start )) s"
  i=$((i + 1))
done
