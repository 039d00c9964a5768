#!/bin/sh
# What installing flapsym needs besides Python: a C compiler and the Python headers (flapsym._native, the
# Python API's compiled module). As root, install what is missing from Debian; otherwise say what to install.
set -u
python=${1:-python3}
need=""
command -v cc >/dev/null 2>&1 || need="$need gcc libc6-dev"
"$python" -c 'import os, sysconfig, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' \
    || need="$need python3-dev"
. "$(dirname "$0")/debian-packages.sh"
# shellcheck disable=SC2086  # one word per package
install_missing "flapsym's compiled module needs a C compiler and the Python headers" $need
exit 0
