#!/usr/bin/env bash
# What --profile costs (issue 20): the marble at 512x512 on one thread, plain against --profile,
# whole process (hyperfine, medians) and VM time (--stats' CPU time in the surface shader, median
# of the runs), the two measured in alternation so that load on the machine falls on both.
#   bench/profile_cost.sh [--runs N] [SLRENDER]       default: build/bin/slrender, 15 runs
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=15
slrender="$root/build/bin/slrender"
while (($#)); do
    case "$1" in
    --runs) runs=$2; shift 2 ;;
    -h | --help) sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) slrender=$(realpath "$1"); shift ;;
    esac
done
work=$(mktemp -d "${TMPDIR:-/tmp}/mortar-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"

plain="$slrender marble --res 512 512 -o $work/plain.png"
profiled="$slrender marble --res 512 512 --profile -o $work/profiled.png"
hyperfine --style none --warmup 2 --runs "$runs" --export-json "$work/h.json" "$plain" "$profiled" >/dev/null
python3 - "$work/h.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))["results"]
a, b = 1000 * r[0]["median"], 1000 * r[1]["median"]
print(f"whole process, median of {len(r[0]['times'])}: plain {a:.1f} ms, --profile {b:.1f} ms, ratio {b / a:.3f}")
EOF

# The VM's own time: --stats' surface-shader CPU time, with and without --profile, alternating.
vm_time() { "$@" --stats | sed -n 's/.*surface shader: \([0-9.]*\) s of CPU time.*/\1/p'; }
: >"$work/plain.txt"
: >"$work/profiled.txt"
for ((i = 0; i < runs; i++)); do
    vm_time $plain >>"$work/plain.txt"
    vm_time $profiled >>"$work/profiled.txt"
done
python3 - "$work/plain.txt" "$work/profiled.txt" <<'EOF'
import statistics, sys
a = statistics.median(float(x) for x in open(sys.argv[1]))
b = statistics.median(float(x) for x in open(sys.argv[2]))
print(f"surface shader in the VM (--stats), median: plain {1000 * a:.1f} ms, --profile {1000 * b:.1f} ms, ratio {b / a:.3f}")
EOF
