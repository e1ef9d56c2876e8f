#!/usr/bin/env bash
# The whole test suite under AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer:
# sets up the Debian packages, builds the asan preset (Debug, build/asan) and runs every ctest
# test under one Xvfb server. Any sanitizer report fails its test. Extra arguments go to ctest,
# e.g. `scripts/sanitize.sh -R libhair`. Not part of scripts/test.sh (several times slower);
# docs/reliability.md says what it covers.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --no-build

supp="$PWD/tests/sanitizers"
# halt_on_error: the first report ends the process (and fails its test); the leak check runs at
# every exit. Suppressions name third-party leaks only, each justified in its file. Not
# strict_string_checks: it reports libxkbcommon's strndup of a length-delimited X reply (no NUL
# within the buffer, which strndup allows) when the xcb platform starts. intercept_tls_get_addr=0:
# GCC 12's runtime takes a dynamic TLS block that starts 16 bytes into a page for one with a
# glibc 2.19 header, scans the bogus range that header gives and crashes LeakSanitizer's tracer at
# exit ("Tracer caught signal 11"), by chance, wherever malloc put the block; on this glibc the
# interceptor learns nothing else (test sanitizers.dynamic_tls_at_page_offset_16).
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:print_stacktrace=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:intercept_tls_get_addr=0"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:report_error_type=1"

# Tests are discovered by running the test binaries at build time: they run sanitized too.
cmake --preset asan >/dev/null
cmake --build --preset asan

start=$(date +%s)
status=0
if [ -n "${DISPLAY:-}" ]; then
  ctest --preset asan -j "$(nproc)" "$@" || status=$?
else
  xvfb-run -a -s "-screen 0 1280x1024x24" ctest --preset asan -j "$(nproc)" "$@" || status=$?
fi
echo "sanitize.sh: ctest took $(( $(date +%s) - start )) s, exit status $status"
exit $status
