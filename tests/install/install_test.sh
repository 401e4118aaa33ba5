#!/usr/bin/env bash
# Installs a build tree into a fresh prefix, builds examples/embed against it with find_package(Mortar),
# and checks the example's results against values worked out here, from the inputs alone.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR [CXX_COMPILER [SANITIZER_FLAGS]]
# (a sanitizer build's libraries need the example built with the same sanitizers)
set -euo pipefail
build=$1 src=$2 cxx=${3:-c++} san=${4:-}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mortar-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install failed"; }
for f in bin/slc bin/slinfo bin/slrun bin/slrender include/mortar/mortar.h include/mortar/image.h \
         lib/libmortar.so lib/libmortar_image.so lib/libmortar_oiio.so lib/libmortar_http.so lib/cmake/Mortar/MortarConfig.cmake \
         lib/cmake/Mortar/MortarConfigVersion.cmake lib/cmake/Mortar/MortarTargets.cmake \
         share/mortar/shaders/brick.sl share/mortar/shaders/classic/noisefns.h; do
    [ -e "$prefix/$f" ] || fail "the install has no $f"
done
# The core library must not pull in OpenImageIO; only mortar_image does.
if readelf -d "$prefix/lib/libmortar.so" | grep -q OpenImageIO; then fail "libmortar.so needs OpenImageIO"; fi
# Nor do slrender and libmortar_image.so: they open the plugin when a texture or a format needs it.
for f in bin/slrender lib/libmortar_image.so; do
    if readelf -d "$prefix/$f" | grep -q OpenImageIO; then fail "$f needs OpenImageIO"; fi
done
# The installed tools run from the prefix, on the installed shaders.
"$prefix/bin/slc" --version | grep -q "slc (Mortar)" || fail "installed slc --version"
"$prefix/bin/slinfo" "$prefix/share/mortar/shaders/brick.sl" | grep -q "^surface brick$" || fail "installed slinfo"
# The installed slrender finds the installed plugin (bin/../lib) for a TIFF.
"$prefix/bin/slrender" --res 8 8 -o "$tmp/plugin.tif" > /dev/null || fail "installed slrender cannot write a TIFF"
[ "$(head -c 4 "$tmp/plugin.tif" | od -An -tx1 | tr -d ' \n')" = "49492a00" ] || fail "plugin.tif is not a TIFF"

# A project outside this tree, warnings as errors, so the public headers compile cleanly for hosts.
cmake -S "$src/examples/embed" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="-Wall -Wextra -Wpedantic -Werror $san" \
      -DCMAKE_EXE_LINKER_FLAGS="$san" > "$tmp/configure.log" 2>&1 ||
    { cat "$tmp/configure.log"; fail "configuring the example failed"; }
cmake --build "$tmp/example" -j2 > "$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "building the example failed"; }
# A version the package does not promise to be compatible with is refused.
mkdir -p "$tmp/wrong"
printf 'cmake_minimum_required(VERSION 3.16)\nproject(w LANGUAGES CXX)\nfind_package(Mortar 9.0 REQUIRED)\n' > "$tmp/wrong/CMakeLists.txt"
if cmake -S "$tmp/wrong" -B "$tmp/wrong/b" -DCMAKE_PREFIX_PATH="$prefix" > /dev/null 2>&1; then
    fail "find_package(Mortar 9.0) accepted version 0.1"
fi

out=$("$tmp/example/shade_points" 0.125 0.375 0.8125) || fail "shade_points failed: $out"
echo "$out"
expect() { grep -qxF -- "$1" <<< "$out" || fail "expected the line '$1'"; }
grep -q "^message: error oops.sl:2:[0-9]*: .*'colr'" <<< "$out" || fail "no error at oops.sl line 2 naming 'colr'"
expect "param: uniform color c = 1 1 1"
expect "param: uniform float unused = 6"
# Exactly the colour given on the command line, at every point.
expect "constant: 1000 points, first Ci 0.125 0.375 0.8125, 0 components differ from the colour set"
# Ci = (s, t, 0) at each point printed, with s and t as the example made them: s = i/1000, t = (i mod 37)/37.
lines=$(grep -c "^st: point" <<< "$out")
[ "$lines" -eq 10 ] || fail "expected 10 st lines, got $lines"
awk '/^st: point/ {
        i = $3; s = i / 1000; t = (i % 37) / 37;
        if ($5 != $9 || $7 != $10 || $11 != 0) { print "Ci is not (s, t, 0): " $0; bad = 1 }
        if ($5 - s > 1e-6 || s - $5 > 1e-6 || $7 - t > 1e-6 || t - $7 > 1e-6) { print "s or t is not the input: " $0; bad = 1 }
     }
     END { exit bad }' <<< "$out" || fail "the st shader did not give back s and t"
# The plane covers the centre (the constant colour); a corner sees the default background.
expect "render: 32x32, centre 0.125 0.375 0.8125, corner 0.0799999982 0.0799999982 0.100000001"

"$tmp/example/render_file" "$tmp/brick.png" > /dev/null || fail "render_file failed"
[ "$(head -c 8 "$tmp/brick.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "brick.png is not a PNG"
echo "install_test: ok"
