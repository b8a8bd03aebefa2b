#!/usr/bin/env bash
# Rewrites the golden digests in tests/golden/ from the current build (for a
# change that is meant to move numbers), then shows what moved. Builds first.
# Say in the commit message which numbers moved and why.
# Usage: tools/scripts/refresh_golden.sh [BUILD_DIR]   (default build/)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
cmake --build "$build" -j "$(nproc)" --target brvean brvean_e2e_tests >/dev/null
BRVEAN_GOLDEN_REFRESH=1 ctest --test-dir "$build" -j "$(nproc)" -R '^(All/ShippedConfig|Cli/GoldenCase|GoldenLibrary)\.' \
  --output-on-failure >/dev/null
git --no-pager diff --stat -- tests/golden
echo "refreshed tests/golden/*.digest; review with: git diff tests/golden"
