#!/usr/bin/env bash
# The sparse LDLT for the Raspberry Pi 4 (aarch64): compiles with Debian's cross compiler and the flags
# ocp/CMakeLists.txt gives it (-ffp-contract=off), warning-free, and its object holds no fused
# multiply-add (so it rounds as the x86-64 build does). Exits 77 (ctest: skipped) without the compiler.
# Usage: test-aarch64-ldlt.sh SOURCE_DIR SCRATCH_DIR EIGEN_INCLUDE AMD_INCLUDE
set -euo pipefail
src=$1 scratch=$2 eigen=$3 amd=$4
cxx=aarch64-linux-gnu-g++
if ! command -v "$cxx" >/dev/null; then
  echo "skipped: $cxx is not installed (scripts/install-deps.sh installs g++-aarch64-linux-gnu)"
  exit 77
fi
mkdir -p "$scratch"
object=$scratch/sparse_ldlt.aarch64.o
"$cxx" -std=c++17 -O2 -ffp-contract=off -Wall -Wextra -Wpedantic -Werror -c "$src/ocp/src/sparse_ldlt.cpp" \
  -I"$src/ocp/include" -isystem "$eigen" -isystem "$amd" -o "$object"
aarch64-linux-gnu-objdump -f "$object" | grep -q 'architecture: aarch64' || { echo "not an aarch64 object"; exit 1; }
fused=$(aarch64-linux-gnu-objdump -d "$object" | grep -c -E '\s(fmla|fmls|fmadd|fmsub|fnmadd|fnmsub)\s' || true)
if [ "$fused" -ne 0 ]; then
  echo "$fused fused multiply-add instructions in the aarch64 LDLT"
  exit 1
fi
echo "aarch64 LDLT: built, $(aarch64-linux-gnu-objdump -d "$object" | grep -c -E '\sfmul\s') fmul, no fused multiply-add"
