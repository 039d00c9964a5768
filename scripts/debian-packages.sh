#!/bin/sh
# install_missing WHY PACKAGES...: as root, install the Debian packages from apt; otherwise say what to
# install and why. Never fails: sourced by build-tools.sh and system-packages.sh.
install_missing() {
    why=$1
    shift
    [ $# -eq 0 ] && return 0
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "installing Debian packages: $*"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq && apt-get install -y -qq --no-install-recommends "$@" >/dev/null || \
            echo "warning: apt-get could not install: $*" >&2
    else
        echo "$why; install the Debian packages: $*" >&2
    fi
}
