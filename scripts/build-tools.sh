#!/bin/sh
# What installing flapsym needs besides Python: a C compiler and the Python headers (flapsym._native, the
# Python API's compiled module). As root, install what is missing from Debian; otherwise say what to install.
set -u
python=${1:-python3}
need=""
command -v cc >/dev/null 2>&1 || need="$need gcc libc6-dev"
"$python" -c 'import os, sysconfig, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' \
    || need="$need python3-dev"
[ -z "$need" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "installing Debian packages:$need"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq --no-install-recommends $need >/dev/null || \
        echo "warning: apt-get could not install:$need" >&2
else
    echo "flapsym's compiled module needs the Debian packages:$need" >&2
fi
exit 0
