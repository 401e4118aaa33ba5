# Sourced by the set-up and CI scripts: the Debian 12 packages the build needs, and installing
# whichever of a list are missing (as root, or through sudo).
mortar_packages=(cmake g++ make re2c bison ccache pkg-config libglm-dev libfmt-dev libcli11-dev
                 libopenimageio-dev libopencv-core-dev libgtest-dev libgmock-dev libbenchmark-dev
                 libcpp-httplib-dev nlohmann-json3-dev)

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
