#!/usr/bin/env bash
# A short closed-loop walk (Ipopt primary, DDP fallback, Bullet) under valgrind's memcheck: any use of
# an uninitialised value or an invalid read/write fails (exit 3). Leak checking is off (Ipopt's and
# MUMPS's process-lifetime allocations). Run by ctest as experiments.MemcheckOfAShortWalk.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=$(realpath "${1:-build}")
out=$(mktemp -d /tmp/solo12-memcheck.XXXXXX)
trap 'rm -rf "$out"' EXIT
# (--soname-synonyms: memcheck replaces tcmalloc's malloc, the tools' allocator, as it does glibc's; its
# operator delete and free are one function there, so mismatched frees cannot be told apart)
valgrind --error-exitcode=3 --leak-check=no --track-origins=yes -q --soname-synonyms=somalloc='*tcmalloc*' \
  --show-mismatched-frees=no \
  "$build_dir"/bin/solo12_walk --config tests/experiments/data/memcheck.yaml --out "$out/run"
echo "memcheck: a short walk with no memory error"
