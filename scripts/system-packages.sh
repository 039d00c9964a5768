#!/bin/sh
# Debian packages the report, embedded and MISRA tests need. As root, install what is missing; otherwise say
# what to install. Never fails on its own: the tests that need a tool fail under CI=true when it is absent.
set -u
need=""
command -v latexmk >/dev/null 2>&1 || need="$need latexmk texlive-latex-base texlive-latex-recommended"
command -v pdftotext >/dev/null 2>&1 || need="$need poppler-utils"
command -v arm-none-eabi-gcc >/dev/null 2>&1 || need="$need gcc-arm-none-eabi libnewlib-arm-none-eabi"
command -v qemu-system-arm >/dev/null 2>&1 || need="$need qemu-system-arm"
command -v cmake >/dev/null 2>&1 || need="$need cmake"
command -v gcc >/dev/null 2>&1 || need="$need gcc libc6-dev"
command -v cppcheck >/dev/null 2>&1 || need="$need cppcheck"
[ -z "$need" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "installing Debian packages:$need"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq --no-install-recommends $need >/dev/null || \
        echo "warning: apt-get could not install:$need" >&2
else
    echo "missing tools; install the Debian packages:$need" >&2
fi
exit 0
