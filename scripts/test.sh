#!/usr/bin/env bash
# Sets up everything and runs graspd's test suite: installs the Debian packages, builds the
# release preset and runs every test, then builds the multi-process integration tests and the
# executables they start with the ASan/LSan preset and runs them under it (no sample memory may
# leak). GRASPD_SKIP_ASAN=1 skips the second part.
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh

cmake --preset release
cmake --build --preset release
ctest --preset release

if [ "${GRASPD_SKIP_ASAN:-0}" != "1" ]; then
  cmake --preset asan
  cmake --build --preset asan --target test_integration  # and, through its dependencies, every executable it starts
  ctest --preset asan -L integration
fi
