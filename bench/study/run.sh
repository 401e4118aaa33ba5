#!/usr/bin/env bash
# The speed-versus-accuracy study in one command (docs/study.md): installs what it needs, builds
# bench_study in build-study/, runs it (docs/images/study/study.csv, its log and references/), then
# draws the charts and a summary with bench/study/charts.py (matplotlib).
#
#   bash bench/study/run.sh            the whole study; about 15 minutes on an idle 2-core machine
#   bash bench/study/run.sh --smoke    one shader at 32x32, no charts, a few seconds (a ctest test)
#
# --study PATH uses an already built bench_study (no install, no build); --out DIR writes there
# instead of docs/images/study (the smoke mode writes to a temporary folder by default). Whatever
# follows `--` goes to bench_study as it is (a part of the study: --shaders brick,brick_aa --runs 3
# --phases configs; bench_study's usage lists them).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

smoke=0 study="" out=""
passed=()
while (($#)); do
    case "$1" in
    --) shift; passed=("$@"); break ;;
    --smoke) smoke=1 ;;
    --study) study="${2:?--study needs a path}"; shift ;;
    --out) out="${2:?--out needs a folder}"; shift ;;
    *) echo "usage: bench/study/run.sh [--smoke] [--study PATH] [--out DIR] [-- bench_study options]" >&2; exit 2 ;;
    esac
    shift
done

# Debian's python3, which is the one python3-matplotlib installs into (another python3 may come
# first on PATH).
python=/usr/bin/python3
[ -x "$python" ] || python="$(command -v python3 || true)"

if [ -z "$study" ]; then
    # shellcheck source=../../tools/packages.sh
    source "$root/tools/packages.sh"
    extra=()
    ((smoke)) || extra=(python3 python3-matplotlib)
    install_missing "${mortar_packages[@]}" "${extra[@]}"
    python=/usr/bin/python3
    build="$root/build-study"
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
    cmake --build "$build" -j2 --target bench_study > "$build/study-build.log" 2>&1 ||
        { tail -n 40 "$build/study-build.log"; exit 1; }
    study="$build/bin/bench_study"
fi

if ((smoke)); then
    if [ -z "$out" ]; then
        out="$(mktemp -d)"
        trap 'rm -rf "$out"' EXIT
    fi
    "$study" --smoke --out "$out" "${passed[@]}"
    # Every configuration, reference and timing made it into the CSV.
    for kind in reference config resolution threads; do
        grep -q "^$kind," "$out/study.csv" || { echo "run.sh: no '$kind' rows in $out/study.csv" >&2; exit 1; }
    done
    # The --bandlimit configurations: a VM time and an error, and no native time (no native twin).
    grep -Eq '^config,[^,]*,[^,]*,bandlimit,([^,]*,){8}[0-9.e-]+,,' "$out/study.csv" ||
        { echo "run.sh: no bandlimit row with a VM time and no native one in $out/study.csv" >&2; exit 1; }
    # The summary reads the CSV with the standard library only, so it runs without matplotlib.
    if [ -n "$python" ]; then "$python" "$here/charts.py" --summary-only "$out/study.csv" > /dev/null; fi
    echo "run.sh: the smoke study passed"
    exit 0
fi

out="${out:-$root/docs/images/study}"
start=$SECONDS
mkdir -p "$out"
"$study" --out "$out" "${passed[@]}" 2>&1 | tee "$out/study.log"
"$python" "$here/charts.py" "$out/study.csv" "$out"
echo "run.sh: the study took $((SECONDS - start)) s; charts, study.csv and summary.txt are in $out"
