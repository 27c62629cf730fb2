#!/usr/bin/env bash
# Regenerates the pinned output hashes (tests/data/pinned/<isa>/<scene>.sha256) with the
# magbeads of a build folder, for that build's instruction set; run it only for a change that
# is meant to move a run's outputs, and say why in the commit.
#   bash tools/pin_hashes.sh build/release      # AVX-512 machine: avx512
#   bash tools/pin_hashes.sh build/portable     # MAGBEADS_NATIVE=OFF: portable
set -euo pipefail
build=${1:?usage: tools/pin_hashes.sh BUILD_DIR}
src=$(cd "$(dirname "$0")/.." && pwd)
isa=$(sed -n 's/^MAGBEADS_PIN_ISA:INTERNAL=//p' "$build/CMakeCache.txt")
[ -n "$isa" ] || { echo "pin_hashes.sh: $build/CMakeCache.txt has no MAGBEADS_PIN_ISA" >&2; exit 2; }
# The runs go into one temporary folder, removed however the script ends.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for yaml in "$src"/tests/data/pinned/*.yaml; do
  scene=$(basename "$yaml" .yaml)
  cmake -DBIN="$build/magbeads" -DSCENE="$yaml" -DOUTDIR="$tmp/$scene" \
        -DEXPECTED="$src/tests/data/pinned/$isa/$scene.sha256" -DTHREADS=1 -DUPDATE=ON \
        -P "$src/tests/pinned_run.cmake"
done
