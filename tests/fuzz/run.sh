#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each: tests/fuzz/run.sh BUILD_DIR SECONDS [TARGET...]
# BUILD_DIR was configured with -DKOOPCTL_BUILD_FUZZERS=ON (scripts/test.sh's sanitizer folder).
# Each target starts from its seed corpus (tests/fuzz/seeds, problems/, and the malformed inputs
# of tests/malformed) and keeps what it finds in BUILD_DIR/fuzz/<target>; a crash, a sanitizer
# report, an exception other than koopctl::InputError, a hang (-timeout) or a blow-up of memory
# (-rss_limit_mb) fails the script and leaves the input in BUILD_DIR/fuzz/<target>-crash-*.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=$1
seconds=$2
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(csv problem identify_config model)

seeds_for() {
  case $1 in
    csv) echo tests/fuzz/seeds/csv tests/malformed/csv ;;
    problem) echo problems tests/malformed/problem ;;
    identify_config) echo tests/fuzz/seeds/identify_config tests/malformed/identify ;;
    model) echo tests/fuzz/seeds/model tests/malformed/model ;;
  esac
}

for target in "${targets[@]}"; do
  corpus=$build/fuzz/$target
  mkdir -p "$corpus"
  seeds=()
  for d in $(seeds_for "$target"); do [ -d "$d" ] && seeds+=("$d"); done
  echo "fuzz: $target for $seconds s (seeds: ${seeds[*]})"
  # -timeout 10: no loader may take 10 s on one input; -rss_limit_mb 2048: nor 2 GiB.
  # The whole log stays in BUILD_DIR/fuzz/<target>.log; the summary and any report are printed.
  status=0
  "$build/tests/fuzz/${target}_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$build/fuzz/$target-" "$corpus" "${seeds[@]}" \
    >"$build/fuzz/$target.log" 2>&1 || status=$?
  grep -E "^(#[0-9]+[[:space:]]+DONE|stat::|==[0-9]+==|SUMMARY|.*ERROR|.*Test unit written|.*uncaught)" \
    "$build/fuzz/$target.log" || true
  [ "$status" -eq 0 ] || { echo "fuzz: $target found a failing input (see $build/fuzz/$target.log)"; exit 1; }
done
