#!/bin/sh
# Debian packages the report, embedded and MISRA tests need. As root, install what is missing; otherwise say
# what to install. Never fails on its own: a test that needs a tool fails when it is absent under CI=true
# or as root with apt-get (where this installs it), and is skipped, with what to install, elsewhere.
set -u
need=""
command -v latexmk >/dev/null 2>&1 || need="$need latexmk texlive-latex-base texlive-latex-recommended"
command -v pdftotext >/dev/null 2>&1 || need="$need poppler-utils"
command -v arm-none-eabi-gcc >/dev/null 2>&1 || need="$need gcc-arm-none-eabi libnewlib-arm-none-eabi"
command -v qemu-system-arm >/dev/null 2>&1 || need="$need qemu-system-arm"
command -v cmake >/dev/null 2>&1 || need="$need cmake"
command -v gcc >/dev/null 2>&1 || need="$need gcc libc6-dev"
command -v cppcheck >/dev/null 2>&1 || need="$need cppcheck"
. "$(dirname "$0")/debian-packages.sh"
# shellcheck disable=SC2086  # one word per package
install_missing "missing tools" $need
exit 0
