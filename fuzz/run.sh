#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan + coverage) in a build folder of
# their own and runs each for a bounded time from a seed corpus; fails on any crash,
# sanitizer report, leak, timeout or out-of-memory.
#
#   bash fuzz/run.sh [SECONDS_PER_TARGET]        (default 60)
#
# Environment: FUZZ_BUILD (build folder, default build/fuzz), CXX (default clang++),
# FUZZ_JOBS (parallel build jobs, default 2).  Findings are written to
# $FUZZ_BUILD/findings/<target>/ (crash-*, leak-*, timeout-*, oom-*): reproduce one with
#   $FUZZ_BUILD/fuzz/scene_fuzz $FUZZ_BUILD/findings/scene_fuzz/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
build=${FUZZ_BUILD:-build/fuzz}
cxx=${CXX:-clang++}

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DMAGBEADS_FUZZ=ON -DMAGBEADS_RENDER=OFF -DMAGBEADS_OPENMP=OFF -DMAGBEADS_NATIVE=OFF \
  -DMAGBEADS_TESTS=OFF -DMAGBEADS_EXAMPLES=OFF -DMAGBEADS_BENCH=OFF >/dev/null
ninja -C "$build" -j "${FUZZ_JOBS:-2}" scene_fuzz xyz_fuzz

# Seed corpora, rebuilt every run from the tree: every scene and bad scene, and snapshots.
corpus=$build/corpus
rm -rf "$corpus"
mkdir -p "$corpus/scene_fuzz" "$corpus/xyz_fuzz"
for f in scenes/*.yaml tests/data/bad/*.yaml tests/data/scenes/*.yaml fuzz/seeds/*.yaml; do
  [ -f "$f" ] && cp "$f" "$corpus/scene_fuzz/$(echo "$f" | tr '/' '_')"
done
for f in tests/data/*.xyz fuzz/seeds/*.xyz; do
  [ -f "$f" ] && cp "$f" "$corpus/xyz_fuzz/$(echo "$f" | tr '/' '_')"
done

status=0
for t in scene_fuzz xyz_fuzz; do
  out=$build/findings/$t
  mkdir -p "$out" "$build/work/$t"
  cp "$corpus/$t"/* "$build/work/$t/"
  echo "fuzz: $t for ${secs} s"
  # -rss_limit_mb / -malloc_limit_mb: a few kB of input must never need 2 GB.
  # -timeout: no input may take 10 s.  The YAML dictionary of libFuzzer is not needed:
  # the seeds carry the keys and units.
  if ! "$build/fuzz/$t" "$build/work/$t" -max_total_time="$secs" -max_len=4096 -timeout=10 \
      -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$out/" \
      >"$build/$t.log" 2>&1; then
    echo "fuzz: $t FAILED; the last lines of $build/$t.log:"
    tail -n 40 "$build/$t.log"
    ls "$out"
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$build/$t.log" | sed "s/^/fuzz: $t /"
  fi
done
exit $status
