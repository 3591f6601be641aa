#!/usr/bin/env bash
# Builds lipcart and runs the whole test suite (ctest). Tests that need ../shared skip
# cleanly when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure --parallel "$(nproc)" --timeout 600
