#!/usr/bin/env bash
# Installs the dependencies, builds koopctl with its tests, and runs the whole test suite; then
# builds it again with clang under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan),
# runs the suite there too, and runs each libFuzzer target for 30 s. Each stage prints its wall
# time; tests/fuzz/README.md has the measured CPU and wall times of every stage.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

stage() {  # stage NAME COMMAND...: runs COMMAND, then prints how long it took
  local name=$1 start=$SECONDS
  shift
  "$@"
  echo "test.sh: $name took $((SECONDS - start)) s"
}

stage "install_deps" scripts/install_deps.sh
# A unity build (batches of files compiled together): 371 s instead of about 500 s on 2 cores.
stage "release configure" cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DKOOPCTL_BUILD_TESTS=ON -DCMAKE_UNITY_BUILD=ON
stage "release build" cmake --build build -j "$jobs"
stage "release ctest" ctest --test-dir build --output-on-failure -j "$jobs"

# Sanitizer stage (clang: libFuzzer; libclang-rt-14-dev: the sanitizer runtimes; llvm: the
# symbolizer that turns a report's addresses into file:line). -O1 with line tables only: cheaper
# to compile than -O2 -g, and a report still names file and line. A unity build: the heavy
# headers are compiled once per batch of files. No benchmarks, no Python module, no package test
# (a downstream project cannot link sanitized objects without the same flags). Every test runs
# there but the two whole reproductions (below); libFuzzer's coverage is only where input is read
# (cmake/fuzz_coverage_allowlist.txt).
# CMAKE_CXX_COMPILER_LAUNCHER (e.g. ccache) passes through for local runs; CI has none.
# MPI off (the one-process fallback of core/dist.hpp): OpenMPI's own allocations are not
# leak-clean under LeakSanitizer; the MPI tests run in the Release stage above.
stage "sanitizer configure" env CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_UNITY_BUILD=ON "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" \
  -DKOOPCTL_MPI=OFF -DKOOPCTL_SANITIZE=ON -DKOOPCTL_BUILD_FUZZERS=ON -DKOOPCTL_BUILD_PYTHON=OFF \
  -DKOOPCTL_TEST_PACKAGE=OFF -DKOOPCTL_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-}"
stage "sanitizer build" cmake --build build-asan -j "$jobs"
# The three tests that run the whole paper reproduction (twice; once more with other gains; once
# against the committed results/paper) take 430 s, 130 s and about 300 s under the sanitizers,
# most of this stage, and exercise no code that the smaller simulate, identify and tune tests do
# not: they run in the Release stage above, not here.
stage "sanitizer ctest" ctest --test-dir build-asan --output-on-failure -j "$jobs" \
  -E '^app\.ReproduceTest\.(PaperStudyIsComputedConsistentAndRepeatable|PidGainsThatGiveHalfARadianMakeTheClaimHold|RegeneratedTreeMatchesTheCommittedOne)$'

stage "fuzz" tests/fuzz/run.sh build-asan 30
