#!/usr/bin/env bash
# Runs every libFuzzer target of the asan-fuzz build (tools/run-asan-tests.sh
# builds it) for a bounded time, starting from its committed seed corpus,
# two targets at a time. A crash, sanitizer report, leak, timeout or
# out-of-memory fails the run and prints the reproducer (hex) and the command
# that replays it; the input is kept under $BSN_FUZZ_OUT.
# Usage: tools/run-fuzz.sh [seconds per target, default 15]
#        BSN_BUILD_DIR=build/rely tools/run-fuzz.sh 5
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-15}
build=${BSN_BUILD_DIR:-build/asan-fuzz}
jobs=${BSN_FUZZ_JOBS:-2}
out=${BSN_FUZZ_OUT:-$build/fuzz-run}

# target -> seed corpus (relative to fuzz/). Every built target must be here,
# so a new target cannot silently go unfuzzed.
declare -A corpus=(
  [mac_frame_fuzz]=mac/corpus
  [mac_rx_fuzz]=mac/corpus
  [mac_slot_batch_fuzz]=mac/slot_batch_corpus
  [mac_security_incoming_fuzz]=crypto/corpus
  [nwk_frame_fuzz]=nwk/corpus/nwk_frame
  [nwk_receive_fuzz]=nwk/corpus/nwk_frame
  [aps_frame_fuzz]=nwk/corpus/aps_frame
  [host_link_deframer_fuzz]=app_profile/corpus/host_link_deframer_fuzz
  [coordinator_host_input_fuzz]=coordinator/corpus/coordinator_host_input_fuzz
  [trust_centre_frames_fuzz]=coordinator/corpus/trust_centre_frames_fuzz
  [host_decoder_fuzz]=host_sdk/corpus/host_decoder_fuzz
  [recording_reader_fuzz]=host_sdk/corpus/recording_reader_fuzz
  [scenario_fuzz]=sim/corpus/scenario_fuzz
)
for dir in fuzz/app_profile/corpus/app_*_fuzz; do
  corpus[$(basename "$dir")]=app_profile/corpus/$(basename "$dir")
done

mapfile -t targets < <(find "$build/fuzz" -type f -name '*_fuzz' -perm -u+x | sort)
if [ "${#targets[@]}" -eq 0 ]; then
  echo "error: no fuzz targets under $build/fuzz (build the asan-fuzz preset first)" >&2
  exit 2
fi
for target in "${targets[@]}"; do
  name=$(basename "$target")
  if [ -z "${corpus[$name]:-}" ] || [ ! -d "fuzz/${corpus[$name]}" ]; then
    echo "error: fuzz target $name has no seed corpus in tools/run-fuzz.sh" >&2
    exit 2
  fi
done

rm -rf "$out" && mkdir -p "$out"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

# One target: new inputs go to a scratch corpus (the committed seeds are only
# read); findings go to $out/<target>/.
run_one() {
  local target=$1 seeds=$2 seconds=$3 out=$4
  local name; name=$(basename "$target")
  mkdir -p "$out/$name/corpus"
  if "$target" "$out/$name/corpus" "$seeds" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=4096 -print_final_stats=1 -artifact_prefix="$out/$name/" >"$out/$name/log" 2>&1; then
    echo "ok   $name $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$out/$name/log" | awk '{print $2}') runs"
  else
    echo "FAIL $name"
  fi
}
export -f run_one

start=$(date +%s)
for target in "${targets[@]}"; do
  printf '%s\0%s\0' "$target" "fuzz/${corpus[$(basename "$target")]}"
done | xargs -0 -n2 -P"$jobs" bash -c 'run_one "$0" "$1" '"$seconds"' '"$out" | tee "$out/summary"

status=0
while read -r verdict name _; do
  [ "$verdict" = FAIL ] || continue
  status=1
  echo "== $name failed; its log ends:"
  tail -40 "$out/$name/log"
  for artifact in "$out/$name"/crash-* "$out/$name"/leak-* "$out/$name"/timeout-* "$out/$name"/oom-*; do
    [ -f "$artifact" ] || continue
    echo "== reproducer $artifact ($(stat -c %s "$artifact") bytes):"
    od -An -tx1 -v "$artifact" | head -40
    echo "== replay: $(find "$build/fuzz" -name "$name" -type f) $artifact"
  done
done <"$out/summary"
echo "fuzzing: ${#targets[@]} targets x ${seconds} s, $jobs at a time, took $(( $(date +%s) - start )) s"
exit $status
