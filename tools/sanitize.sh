#!/usr/bin/env bash
# tools/sanitize.sh [ctest options...]
#
# Builds the whole project (library, apps, tests) with AddressSanitizer and
# UndefinedBehaviorSanitizer in build-asan/ and runs the whole ctest suite there; the apps the
# tests spawn are sanitized too. Any sanitizer report fails the test that triggered it
# (halt_on_error / -fno-sanitize-recover). Exit status: ctest's.
#
# Environment: CXX (default: the system c++, gcc on Debian), OCSLAM_ASAN_BUILD (default
# build-asan), JOBS (build and ctest parallelism, default 2), ASAN_OPTIONS / UBSAN_OPTIONS
# (defaults below).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=${OCSLAM_ASAN_BUILD:-$root/build-asan}
jobs=${JOBS:-2}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build "$build" -j"$jobs"

# detect_leaks: LeakSanitizer at exit; abort_on_error: a report ends the process with a crash
# that ctest sees; check_initialization_order / strict_init_order: static-init order bugs.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$build" -j"$jobs" --output-on-failure "$@"
