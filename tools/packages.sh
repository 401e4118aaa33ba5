# Sourced by the set-up, CI and other scripts: the Debian 12 packages the project needs, in groups
# by who needs them, and install_missing, which installs whichever of a list are missing (as root,
# or through sudo). tools/check_packages.sh checks that these lists name every package the project
# reads or runs; a package the project comes to need goes here in the same commit.

# Building and the test suite (tools/setup.sh). openimageio-tools: OpenImageIO's CMake config
# refuses to load without its programs (iconvert, oiiotool, ...), and the scripts use oiiotool.
mortar_packages=(cmake g++ make re2c bison ccache pkg-config libglm-dev libfmt-dev libcli11-dev
                 libopenimageio-dev openimageio-tools libopencv-core-dev libgtest-dev libgmock-dev
                 libbenchmark-dev libcpp-httplib-dev nlohmann-json3-dev libhwy-dev libopenexr-dev libpng-dev libdeflate-dev
                 hyperfine time)
# CI's other stages: the live preview's browser test (tests/browser/run.sh) and the sanitizer and
# fuzz builds (tools/sanitize_and_fuzz.sh; libclang-rt-dev has libFuzzer and clang's sanitizers).
mortar_ci_packages=(chromium clang libclang-rt-dev)
# Node.js for the browser test, which installs these only when `node` is missing: a machine may
# have another build of nodejs that bundles npm and conflicts with Debian's npm package.
mortar_node_packages=(nodejs npm)
# The documentation's scripts (docs/*.sh: oiiotool and a font for the labels), the study's charts
# (bench/study/run.sh) and the README's examples (the Slurm recipe's bc).
mortar_doc_packages=(openimageio-tools fonts-dejavu-core python3 python3-matplotlib bc)
# The farm test (tests/farm/run.sh): a one-node Slurm cluster that runs the README's job array
# (slurm-client has sbatch).
mortar_farm_packages=(slurmctld slurmd slurm-client munge)
mortar_all_packages=("${mortar_packages[@]}" "${mortar_ci_packages[@]}" "${mortar_node_packages[@]}"
                     "${mortar_doc_packages[@]}" "${mortar_farm_packages[@]}")

install_missing() {
    local missing=() p sudo=""
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    ((${#missing[@]})) || return 0
    echo "setup: installing ${missing[*]}"
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}
