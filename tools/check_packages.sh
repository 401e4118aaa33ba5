#!/usr/bin/env bash
# Checks that tools/packages.sh names every Debian package the project needs, so that a fresh machine
# gets them all: the files the configure step reads (cmake --trace-expand), the headers and libraries a
# build compiled and linked against (its dependency files, with --build DIR), and the programs that the
# project's scripts and the README's examples run. A package is covered when a list in packages.sh
# names it, when a listed package depends on it (recursively, virtual packages resolved), or when it
# is part of Debian's base system (Priority: required). Extra packages installed by hand do no harm.
#   tools/check_packages.sh [--build DIR] [--without PKG]...
# --without PKG checks as if the lists did not name PKG (tests/setup/check_packages_test.sh uses it to
# show that the check fails when a needed package is left out).
# Exit status 0 when everything is covered; otherwise 1, with one "package: file" line per file of a
# package outside the lists.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

build=""
without=()
while (($#)); do
    case "$1" in
    --build) build=$(realpath "$2"); shift 2 ;;
    --without) without+=("$2"); shift 2 ;;
    *) echo "usage: tools/check_packages.sh [--build DIR] [--without PKG]..." >&2; exit 2 ;;
    esac
done

source tools/packages.sh
listed=()
for p in "${mortar_all_packages[@]}"; do
    [[ " ${without[*]-} " == *" $p "* ]] || listed+=("$p")
done

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The closure of the lists: every package a listed one depends on, providers of virtual ones included
# (apt-cache prints a virtual name in <> with its providers on the lines below it).
apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks --no-replaces \
    --no-enhances "${listed[@]}" > "$work/depends" 2> "$work/depends.err" ||
    { echo "check_packages: apt-cache depends failed (run apt-get update first):" >&2; cat "$work/depends.err" >&2; exit 1; }
{
    sed -E 's/^ *(\|?(Pre)?Depends: )?//; s/[<>]//g; s/:(amd64|any|all)$//' "$work/depends"
    printf '%s\n' "${listed[@]}"
    dpkg-query -W -f='${Package} ${Priority} ${Essential}\n' | awk '$2 == "required" || $3 == "yes" {print $1}'
} | sort -u > "$work/covered"

# Absolute paths under /usr (and merged-/usr /bin, /lib) that the project reads.
paths() {
    # The configure step, in a scratch tree so that build/ is left alone.
    cmake -S "$root" -B "$work/configure" --trace-expand -DCMAKE_BUILD_TYPE=Release > "$work/trace" 2>&1 ||
        { echo "check_packages: the configure step failed:" >&2; tail -n 30 "$work/trace" >&2; exit 1; }
    grep -ohE '/usr/(lib|lib64|share|bin|include|libexec)/[A-Za-z0-9_./+-]+' "$work/trace" || true
    # What a build compiled against (the compiler's dependency files) and linked.
    if [ -n "$build" ]; then
        find "$build" \( -name '*.o.d' -o -name 'link.txt' \) -print0 |
            xargs -0 -r grep -ohE '/usr/(lib|lib64|share|bin|include|libexec)/[A-Za-z0-9_./+-]+' || true
    fi
    # The programs the scripts run: the first word of each command, comments and quoted text left out.
    local scripts=(.ci/run)
    while IFS= read -r -d '' f; do scripts+=("$f"); done < <(
        find tools tests bench docs -name node_modules -prune -o -name '*.sh' -print0)
    {
        cat "${scripts[@]}"
        # The README's shell examples.
        awk '/^```(sh|bash)/ {on = 1; next} /^```/ {on = 0} on' README.md
    } | sed -E "s/(^|[[:space:]])#.*\$//; s/'[^']*'//g" | sed -E 's/\$\(|`|\|\||&&|[|;(){}]/\n/g' |
        awk '{
            i = 1
            while (i <= NF && ($i ~ /^(if|then|else|elif|do|while|until|for|!|exec|time|command|-v|sudo|\$sudo|env|nice|timeout|[0-9]+|[A-Za-z_][A-Za-z0-9_]*=.*)$/)) i++
            if (i <= NF) print $i
        }' | grep -E '^[A-Za-z][A-Za-z0-9+._-]*$' | sort -u | while read -r word; do
        type -P "$word" 2>/dev/null || true
    done
}

# Each path to the package that owns it (dpkg knows merged-/usr files under either name).
paths | sort -u | while read -r p; do
    [ -f "$p" ] || continue
    echo "$p"
    real=$(realpath "$p")
    [ "$real" = "$p" ] || echo "$real"
done | sort -u > "$work/paths"
: > "$work/owners"
# dpkg -S in batches; a path it does not know may be registered under its merged-/usr name.
# Its lines are "pkg[:arch][, pkg...]: /path"; the first owner is enough.
owned() {
    xargs -r dpkg -S 2>/dev/null | grep -v '^diversion' |
        awk '{ i = index($0, ": /"); split(substr($0, 1, i - 1), o, ", "); sub(/:.*/, "", o[1]); print o[1] ": " substr($0, i + 2) }' || true
}
owned < "$work/paths" > "$work/owners"
cut -d' ' -f2- "$work/owners" | sort -u > "$work/found"
sort -u "$work/paths" | comm -23 - "$work/found" | grep '^/usr/' | sed 's|^/usr||' | owned |
    sed -E 's|: /|: /usr/|' >> "$work/owners"

missing=$(sort -u "$work/owners" | while IFS=': ' read -r pkg path; do
    grep -qxF "$pkg" "$work/covered" || echo "$pkg: $path"
done)
if [ -n "$missing" ]; then
    echo "check_packages: the project uses files of packages that tools/packages.sh does not name:"
    echo "$missing"
    exit 1
fi
echo "check_packages: $(wc -l < "$work/paths") files and programs checked; all belong to the ${#listed[@]} listed packages, their dependencies or the base system"
