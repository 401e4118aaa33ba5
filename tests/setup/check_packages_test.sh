#!/usr/bin/env bash
# CI's package check and its proof: tools/check_packages.sh passes with tools/packages.sh as it is
# (over the build tree too, when one is given), and fails, naming the package, when the lists leave
# out one the build needs (openimageio-tools, whose absence broke a fresh machine once).
#   tests/setup/check_packages_test.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
args=()
[ -n "${1:-}" ] && args=(--build "$1")
bash tools/check_packages.sh "${args[@]}"
if out=$(bash tools/check_packages.sh --without openimageio-tools 2>&1); then
    echo "check_packages_test: FAILED: the check passed with openimageio-tools left out of the lists" >&2
    exit 1
fi
grep -q '^openimageio-tools: /usr/bin/' <<< "$out" ||
    { echo "check_packages_test: FAILED: the check failed without naming openimageio-tools:" >&2; echo "$out" >&2; exit 1; }
echo "check_packages_test: passed; without openimageio-tools the check fails and names it ($(grep -c '^openimageio-tools:' <<< "$out") files)"
