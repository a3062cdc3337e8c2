#!/usr/bin/env bash
# The sparse LDLT for the Raspberry Pi 4 (aarch64): compiled with Debian's cross compiler and the very
# flags this build compiles it with (from compile_commands.json), warning-free, and its object holds no
# fused multiply-add (so it rounds as the x86-64 build does). Exits 77 (ctest: skipped) without the
# cross compiler. Usage: test-aarch64-ldlt.sh BUILD_DIR SCRATCH_DIR
set -euo pipefail
build=$1 scratch=$2
cxx=aarch64-linux-gnu-g++
if ! command -v "$cxx" >/dev/null; then
  echo "skipped: $cxx is not installed (scripts/install-deps.sh installs g++-aarch64-linux-gnu)"
  exit 77
fi
mkdir -p "$scratch"
object=$scratch/sparse_ldlt.aarch64.o
# the library's compile command (not the _nomalloc variant's), with the cross compiler and our object
command=$(python3 - "$build/compile_commands.json" <<'PY'
import json, shlex, sys
for e in json.load(open(sys.argv[1])):
    if e["file"].endswith("ocp/src/sparse_ldlt.cpp") and "/ocp.dir/" in e["command"]:
        args = shlex.split(e["command"])[1:]
        out = args.index("-o")
        del args[out:out + 2]
        print(shlex.join(args))
        break
PY
)
[ -n "$command" ] || { echo "no compile command for ocp/src/sparse_ldlt.cpp in $build/compile_commands.json"; exit 1; }
grep -q -- '-ffp-contract=off' <<< "$command" || { echo "the LDLT is not compiled with -ffp-contract=off: $command"; exit 1; }
eval "$cxx $command -Werror -o $object"
aarch64-linux-gnu-objdump -f "$object" | grep -q 'architecture: aarch64' || { echo "not an aarch64 object"; exit 1; }
fused=$(aarch64-linux-gnu-objdump -d "$object" | grep -c -E '\s(fmla|fmls|fmadd|fmsub|fnmadd|fnmsub)\s' || true)
if [ "$fused" -ne 0 ]; then
  echo "$fused fused multiply-add instructions in the aarch64 LDLT"
  exit 1
fi
echo "aarch64 LDLT: built with the build's flags, $(aarch64-linux-gnu-objdump -d "$object" | grep -c -E '\sfmul\s') fmul, no fused multiply-add"
