#!/usr/bin/env bash
# Sets up everything and runs graspd's test suite: installs the Debian packages, builds the
# release preset and runs every test, then builds the multi-process integration tests and the
# executables they start with the ASan/LSan preset and runs them under it (no sample memory may
# leak), and last builds the fuzz harnesses (clang, ASan + UBSan) and runs each for
# GRASPD_FUZZ_SECONDS (default 15) from its corpus and regression inputs (scripts/fuzz.sh).
# Between the first and the second part, scripts/test-package.sh builds the graspd .deb, installs it
# on this machine, serves a request from another user with it and removes it again.
# GRASPD_SKIP_ASAN=1 skips the second part, GRASPD_SKIP_FUZZ=1 the third, GRASPD_SKIP_PACKAGE=1 the
# package test.
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh

cmake --preset release
cmake --build --preset release
ctest --preset release

if [ "${GRASPD_SKIP_PACKAGE:-0}" != "1" ]; then
  ./scripts/test-package.sh
fi

if [ "${GRASPD_SKIP_ASAN:-0}" != "1" ]; then
  cmake --preset asan
  cmake --build --preset asan --target test_integration  # and, through its dependencies, every executable it starts
  ctest --preset asan -L integration
fi

if [ "${GRASPD_SKIP_FUZZ:-0}" != "1" ]; then
  GRASPD_SKIP_DEPS=1 ./scripts/fuzz.sh "${GRASPD_FUZZ_SECONDS:-15}"
fi
