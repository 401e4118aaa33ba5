#!/usr/bin/env bash
# The live preview's browser test: installs Debian's chromium and playwright-core (npm ci) when
# missing, then drives slrender --serve in headless Chromium (preview_test.mjs).
#   tests/browser/run.sh [SLRENDER] [--screenshots DIR]
# SLRENDER defaults to build/bin/slrender. Without Chromium (not installable here) it says so and
# exits 0; every other failure is a failure.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
slrender="$root/build/bin/slrender"
shots=""
while (($#)); do
    case "$1" in
    --screenshots) shots="$2"; shift 2 ;;
    *) slrender="$1"; shift ;;
    esac
done
[ -x "$slrender" ] || { echo "browser test: no slrender at $slrender (build it first)" >&2; exit 1; }
slrender="$(realpath "$slrender")"
[ -z "$shots" ] || { mkdir -p "$shots" && shots="$(realpath "$shots")"; }

chromium="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$chromium" ]; then
    source "$root/tools/packages.sh"
    if ! install_missing chromium >/dev/null 2>&1 || [ ! -x "$chromium" ]; then
        echo "browser test: SKIPPED, Chromium is not installed and could not be installed (apt-get install chromium)"
        exit 0
    fi
fi
command -v node >/dev/null && command -v npm >/dev/null || {
    source "$root/tools/packages.sh"
    install_missing "${mortar_node_packages[@]}"
}
cd "$here"
# npm ci only when the installed playwright-core is not the one the lock file names.
if ! node -e 'const want = require("./package-lock.json").packages["node_modules/playwright-core"].version;
              process.exit(require("./node_modules/playwright-core/package.json").version === want ? 0 : 1)' 2>/dev/null; then
    npm ci --no-audit --no-fund --loglevel=error
fi
args=("$slrender")
[ -n "$shots" ] && args+=("$shots")
CHROMIUM="$chromium" exec node preview_test.mjs "${args[@]}"
