#!/usr/bin/env bash
# Builds the asan-fuzz preset (clang, AddressSanitizer + UndefinedBehavior-
# Sanitizer, libFuzzer coverage on every library) and runs the whole ctest
# suite in it. The same build holds the fuzz targets tools/run-fuzz.sh runs.
# Usage: tools/run-asan-tests.sh [extra ctest arguments]   (after tools/setup.sh)
# Any sanitizer report fails its test: UBSan does not recover
# (-fno-sanitize-recover), LeakSanitizer is on.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
cmake --preset asan-fuzz >/dev/null
cmake --build --preset asan-fuzz
built=$(date +%s)

export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

# The Python binding tests load the sanitized extension module into
# /usr/bin/python3, which has no sanitizer runtime: preload clang's shared
# ASan runtime (it carries UBSan and the coverage hooks too) for them, and
# leave leak checking to the C++ tests (the interpreter keeps its objects
# alive at exit).
asan_rt=$(clang -print-file-name=libclang_rt.asan-x86_64.so)
ctest --preset asan-fuzz -j2 -LE python "$@"
if ctest --preset asan-fuzz -N -L python | grep -q 'Total Tests: [1-9]'; then
  LD_PRELOAD="$asan_rt" ASAN_OPTIONS="detect_leaks=0:verify_asan_link_order=0" \
    ctest --preset asan-fuzz -j2 -L python "$@"
fi
echo "ASan+UBSan: build $(( built - start )) s, tests $(( $(date +%s) - built )) s"
