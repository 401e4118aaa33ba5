#!/usr/bin/env bash
# What CI runs after `tools/setup.sh --test`: the test suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer (Debug, build-asan/), then each libFuzzer target (clang, build-fuzz/)
# on its regression inputs and for MORTAR_FUZZ_SECONDS (default 60) from its seed corpus.
# Fails on a failing test, a sanitizer report, or any crash, hang or memory blow-up a fuzzer finds.
# Usage: tools/sanitize_and_fuzz.sh [--asan | --fuzz]   (default: both)
set -euo pipefail
cd "$(dirname "$0")/.."

what=${1:-all}
case "$what" in
all | --asan | --fuzz) ;;
*)
    echo "usage: tools/sanitize_and_fuzz.sh [--asan | --fuzz]" >&2
    exit 2
    ;;
esac

source tools/packages.sh
extra=()
[ "$what" = --asan ] || extra=(clang libclang-rt-dev)  # in mortar_ci_packages: libFuzzer, clang's sanitizers
install_missing "${mortar_packages[@]}" "${extra[@]}"

werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
seconds=${MORTAR_FUZZ_SECONDS:-60}
export UBSAN_OPTIONS=print_stacktrace=1

# Configures one tree quietly (the log is printed only if something fails).
configure() {
    local tree=$1
    shift
    mkdir -p "$tree"
    cmake -S . -B "$tree" -DMORTAR_BENCH=OFF -DMORTAR_WERROR="$werror" "$@" > "$tree/ci.log" 2>&1 ||
        { cat "$tree/ci.log"; exit 1; }
}
# Builds a configured tree: everything, or the targets named.
compile() {
    local tree=$1
    shift
    local targets=()
    (($#)) && targets=(--target "$@")
    cmake --build "$tree" -j2 "${targets[@]}" >> "$tree/ci.log" 2>&1 || { tail -n 80 "$tree/ci.log"; exit 1; }
}

if [ "$what" != --fuzz ]; then
    start=$SECONDS
    configure build-asan -DCMAKE_BUILD_TYPE=Debug -DMORTAR_SANITIZE=ON
    compile build-asan
    built=$SECONDS
    ctest --test-dir build-asan --output-on-failure -j2
    echo "asan: build $((built - start)) s, tests $((SECONDS - built)) s"
fi

if [ "$what" != --asan ]; then
    start=$SECONDS
    targets=(frontend_fuzz slo_fuzz param_fuzz deflate_fuzz)
    configure build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DMORTAR_FUZZ=ON
    compile build-fuzz "${targets[@]}"
    echo "fuzz: build $((SECONDS - start)) s"
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
    failed=()
    for target in "${targets[@]}"; do
        bin=$PWD/build-fuzz/bin/$target
        # The corpus is a copy: libFuzzer adds what it finds to it, and the repository stays as it was.
        corpus=$work/$target
        mkdir -p "$corpus"
        options=(-timeout=25 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/$target-")
        case $target in
        frontend_fuzz)
            cp tests/fuzz/corpus/frontend_fuzz/* shaders/*.sl tests/lecture/*.sl "$corpus"
            options+=(-max_len=8192)
            ;;
        slo_fuzz) cp build-fuzz/tests/fuzz/corpus/slo_fuzz/*.slo "$corpus" ;;
        param_fuzz)
            cp tests/fuzz/corpus/param_fuzz/* "$corpus"
            options+=(-max_len=256)
            ;;
        deflate_fuzz)
            cp tests/fuzz/corpus/deflate_fuzz/* "$corpus"
            options+=(-max_len=100000)  # past deflate's 32 KB window and 64 KB
            ;;
        esac
        log=$work/$target.log
        regressions=(tests/fuzz/regressions/$target/*)
        if [ -e "${regressions[0]}" ] &&
            ! MORTAR_SLO_FUZZ_MUST_LOAD=1 "$bin" "${options[@]}" "${regressions[@]}" > "$log" 2>&1; then
            tail -n 60 "$log"
            echo "fuzz: $target: a regression input fails again"
            failed+=("$target")
            continue
        fi
        if ! (cd "$work" && "$bin" "${options[@]}" -max_total_time="$seconds" "$corpus") > "$log" 2>&1; then
            grep -v -E '^#[0-9]+' "$log" | tail -n 80
            for artifact in "$work/$target-"*; do
                [ -e "$artifact" ] || continue
                echo "fuzz: $target: the input, base64 (save it as tests/fuzz/regressions/$target/NAME):"
                base64 "$artifact"
            done
            failed+=("$target")
        fi
        runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
        echo "fuzz: $target: ${runs:-?} executions in ${seconds} s, corpus $(find "$corpus" -type f | wc -l) inputs"
    done
    if ((${#failed[@]})); then
        echo "fuzz: failed: ${failed[*]}"
        exit 1
    fi
    echo "fuzz: ${#targets[@]} targets, no crash ($((SECONDS - start)) s in all)"
fi
