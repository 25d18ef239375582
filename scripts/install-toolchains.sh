#!/usr/bin/env bash
# Install (idempotently) the Debian packages the C code-generation tests need:
#   clang, gcc-arm-none-eabi (+ newlib), gcc-arm-linux-gnueabihf (+ libc6-dev-armhf-cross),
#   qemu-user, qemu-system-arm (processor in the loop on mps2-an386), cppcheck (MISRA C:2012 addon),
#   valgrind, binutils, cmake (fmpy's FMU rebuild test),
#   llvm (llvm-nm/-readobj/-readelf/-objdump/-lipo: symbols of the cross-built FMU binaries for ELF, PE and
#   Mach-O), qemu-user's qemu-aarch64 + libc6-arm64-cross (the aarch64-linux FMU binary run under emulation).
# Installs only what is missing; runs apt-get update at most once; no-op when all are present.
# Usage: scripts/install-toolchains.sh      (as root, or with sudo available)
set -euo pipefail

# tool -> Debian package
declare -A want=(
    [clang]=clang
    [arm-none-eabi-gcc]=gcc-arm-none-eabi
    [arm-linux-gnueabihf-gcc]=gcc-arm-linux-gnueabihf
    [qemu-arm]=qemu-user
    [qemu-aarch64]=qemu-user
    [llvm-nm]=llvm
    [llvm-readobj]=llvm
    [qemu-system-arm]=qemu-system-arm
    [cppcheck]=cppcheck
    [valgrind]=valgrind
    [nm]=binutils
    [gcc]=gcc
    [make]=make
    [cmake]=cmake
)
missing=()
for tool in "${!want[@]}"; do
    command -v "$tool" >/dev/null 2>&1 || missing+=("${want[$tool]}")
done
# libraries the cross builds need (no executable to probe)
[ -e /usr/lib/arm-none-eabi/newlib/libc.a ] || [ -e /usr/lib/arm-none-eabi/lib/libc.a ] || missing+=(libnewlib-arm-none-eabi)
[ -e /usr/arm-linux-gnueabihf/lib/libc.so.6 ] || missing+=(libc6-dev-armhf-cross)
[ -e /usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1 ] || missing+=(libc6-arm64-cross)

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-toolchains: all present"
    exit 0
fi
# de-duplicate
mapfile -t missing < <(printf '%s\n' "${missing[@]}" | sort -u)
sudo=""
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 || { echo "install-toolchains: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
fi
echo "install-toolchains: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-toolchains: done"
