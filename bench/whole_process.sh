#!/usr/bin/env bash
# Whole-process timings of slrender (issue 17): start-up (--version, with its peak memory), the brick
# at 512x512 to PNG, the marble at 1024x1024 on 2 threads, and the write of a 4096x4096 OpenEXR
# (slrender --stats' write time, on 2 threads, and that render's whole process) and of a 1024x1024
# PNG; then the start-up of slc, slrun and slinfo from the same folder. Prints medians.
#   bench/whole_process.sh [--runs N] [SLRENDER ...]
# With several slrender programs (an old build and a new one) each is measured in turn within the
# same run, so their ratios hold even on a loaded machine. Default: build/bin/slrender.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=15
programs=()
while (($#)); do
    case "$1" in
    --runs) runs=$2; shift 2 ;;
    -h | --help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) programs+=("$(realpath "$1")"); shift ;;
    esac
done
((${#programs[@]})) || programs=("$root/build/bin/slrender")
work=$(mktemp -d "${TMPDIR:-/tmp}/mortar-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT

# The median of a hyperfine JSON export, in milliseconds.
median_ms() { python3 -c 'import json, sys; print("%.1f" % (1000 * json.load(open(sys.argv[1]))["results"][0]["median"]))' "$1"; }

# Peak resident memory (MB) of one run, as GNU time reports it. (Python's resource module would
# count its own size: a child it starts with vfork takes the parent's peak with it through exec.)
peak_mb() {
    /usr/bin/time -f '%M' -o "$work/rss" "$@" > /dev/null
    awk '{ printf "%.1f\n", $1 / 1024 }' "$work/rss"
}

# The median of `slrender --stats`' write time (seconds) over `runs` renders, in milliseconds.
write_ms() {
    local program=$1 n=$2
    shift 2
    for ((i = 0; i < n; i++)); do
        "$program" --stats "$@" | sed -nE 's/.*write ([0-9.]+) s.*/\1/p'
    done | sort -n | awk '{ v[NR] = $1 } END { m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "%.1f\n", 1000 * m }'
}

# The medians of `slrender --stats`' write time and of the whole process's wall time over `runs`
# renders, in milliseconds ("write whole").
write_and_whole_ms() {
    local program=$1 n=$2
    shift 2
    for ((i = 0; i < n; i++)); do
        local start end write
        start=$(date +%s.%N)
        write=$("$program" --stats "$@" | sed -nE 's/.*write ([0-9.]+) s.*/\1/p')
        end=$(date +%s.%N)
        echo "$write $start $end"
    done | python3 -c '
import statistics, sys
rows = [line.split() for line in sys.stdin if line.strip()]
written = statistics.median(float(r[0]) for r in rows)
whole = statistics.median(float(r[2]) - float(r[1]) for r in rows)
print("%.1f %.1f" % (1000 * written, 1000 * whole))'
}

bench() {  # name command...
    local json=$work/$1.json
    shift
    hyperfine -N --style none --warmup 2 --runs "$runs" --export-json "$json" "$*" > /dev/null
    median_ms "$json"
}

echo "slrender, whole process: medians of $runs runs (hyperfine), $(nproc) cores"
printf '%-34s %10s %10s %10s %10s %12s %12s %12s\n' program "--version" "MB" "brick 512" "marble 1k" "EXR 4k write" "EXR 4k whole" "PNG 1k write"
for p in "${programs[@]}"; do
    out=$work/out
    version=$(bench version "$p" --version)
    mb=$(peak_mb "$p" --version)
    brick=$(bench brick "$p" --res 512 512 -o "$out.png")
    marble=$(bench marble "$p" marble --res 1024 1024 --threads 2 -o "$out.png")
    # The marble at 4096x4096 as floats on 2 threads, three runs: the write, and the whole process
    # (which renders it first).
    read -r exr exr_whole < <(write_and_whole_ms "$p" 3 marble --res 4096 4096 --threads 2 -o "$out.exr")
    png=$(write_ms "$p" "$runs" --res 1024 1024 --threads 2 -o "$out.png")
    printf '%-34s %10s %10s %10s %10s %12s %12s %12s\n' "$p" "$version ms" "$mb" "$brick ms" "$marble ms" "$exr ms" "$exr_whole ms" \
        "$png ms"
done

echo
echo "the other tools, --version: medians of $runs runs (hyperfine), and peak memory"
printf '%-34s %16s %16s %16s\n' folder slc slrun slinfo
for p in "${programs[@]}"; do
    row=()
    for tool in slc slrun slinfo; do
        t=$(dirname "$p")/$tool
        if [ -x "$t" ]; then row+=("$(bench "$tool" "$t" --version) ms $(peak_mb "$t" --version) MB"); else row+=("-"); fi
    done
    printf '%-34s %16s %16s %16s\n' "$(dirname "$p")" "${row[@]}"
done
