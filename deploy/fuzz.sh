#!/usr/bin/env bash
# Fuzzes every libFuzzer target of tests/fuzz, one after the other, for SECONDS each (default
# 60): builds build-fuzz/ with clang (-fsanitize=fuzzer,address,undefined), runs each target in
# one process on a copy of its seed corpus under a work directory (the repo's corpus is only
# written with UVD_FUZZ_MERGE=1), keeps every crash, timeout, out-of-memory and leak input in
# WORK/<target>/crashes/ and goes on fuzzing after each, then prints a table per target:
# executions, exec/s, corpus size, crash inputs.
#
# Usage: deploy/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (targets: tests/fuzz/CMakeLists.txt)
# Environment: UVD_FUZZ_WORK   work directory (default build-fuzz/work, emptied first)
#              UVD_FUZZ_NICE   niceness of the fuzzers (default 15)
#              UVD_FUZZ_MERGE  1: merge what each run found into tests/fuzz/corpus/<target>
# A crash input is replayed with build-fuzz/bin/fuzz_<target> FILE; once fixed, copy it to
# tests/fuzz/regressions/<target>/ so that the normal suite (fuzz_replay_<target>) replays it.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
all_targets=(frame_message frame_embedding_message control_message bot_core_image_message
             image_decode npy_reader config_parser task_file client_outputs)
targets=("${@:-${all_targets[@]}}")
work=${UVD_FUZZ_WORK:-build-fuzz/work}
niceness=${UVD_FUZZ_NICE:-15}

if ! command -v clang++ >/dev/null ||
   ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz: needs clang and libFuzzer: apt-get install clang libclang-rt-14-dev" >&2
  exit 2
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DUVD_FUZZ=ON >/dev/null
nice -n "$niceness" cmake --build build-fuzz -j"$(nproc)" \
  --target "${targets[@]/#/fuzz_}" >/dev/null

rm -rf "$work"
mkdir -p "$work/tmp"
# The targets' scratch files (and what a crashed run leaves of them) stay in the work directory.
export TMPDIR=$(realpath "$work")/tmp
# Leaks are reported per input; a report of either sanitizer is a crash.
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1

rows=()
for target in "${targets[@]}"; do
  dir="$work/$target"
  mkdir -p "$dir/corpus" "$dir/crashes"
  cp tests/fuzz/corpus/"$target"/* "$dir/corpus/"
  seeds=$(ls "$dir/corpus" | wc -l)
  echo "fuzz: $target for ${seconds} s ($seeds seeds), log $dir/fuzz.log"
  dict=()
  [[ -f tests/fuzz/dicts/$target.dict ]] && dict=(-dict="tests/fuzz/dicts/$target.dict")
  # -fork=1: one child process at a time, restarted after a crash, so the run goes on.
  nice -n "$niceness" build-fuzz/bin/fuzz_"$target" "${dict[@]}" -fork=1 -ignore_crashes=1 \
    -ignore_timeouts=1 -ignore_ooms=1 -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$dir/crashes/" -print_final_stats=1 \
    "$dir/corpus" >"$dir/fuzz.log" 2>&1 || true
  # Fork mode's status lines: "#EXECS: cov: C ft: F corp: N exec/s R oom/timeout/crash: A/B/C
  # time: Ts ..." (exec/s there is the last job's; the table gives the whole run's).
  status=$(grep -E '^#[0-9]+: cov:' "$dir/fuzz.log" | tail -1 || true)
  execs=$(sed -E 's/^#([0-9]+):.*/\1/' <<<"$status")
  elapsed=$(sed -E 's/.* time: ([0-9]+)s.*/\1/' <<<"$status")
  rate=$([[ -n $execs && ${elapsed:-0} -gt 0 ]] && echo $((execs / elapsed)) || echo "?")
  corpus=$(ls "$dir/corpus" | wc -l)
  crashes=$(find "$dir/crashes" -type f | wc -l)
  rows+=("$(printf '%-24s %12s %8s %8s %8s' "$target" "${execs:-?}" "${rate:-?}" "$corpus" "$crashes")")
  if [[ ${UVD_FUZZ_MERGE:-0} == 1 ]]; then
    nice -n "$niceness" build-fuzz/bin/fuzz_"$target" -merge=1 tests/fuzz/corpus/"$target" \
      "$dir/corpus" >>"$dir/merge.log" 2>&1
  fi
done

echo
printf '%-24s %12s %8s %8s %8s\n' target executions exec/s corpus crashes
printf '%s\n' "${rows[@]}"
echo "crash inputs: $work/<target>/crashes/"
