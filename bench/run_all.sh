#!/usr/bin/env bash
# Runs every benchmark program and the CLI's --stats on the real meshes, one
# after the other in one script, so the figures in the README come from one
# quiet run. Needs a built tree (scripts/setup.sh) and the test meshes.
#   bench/run_all.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
bin="$build/bin"
cmake -DDEST="$build/test-data" -P "$root/tests/fetch_test_meshes.cmake"
echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== MVC bind (fast vs plain, same binary) and dense per-frame deform"
"$bin/bench_mvc"
echo "== FFD, harmonic and Green"
"$bin/bench_methods"
echo "== closed-form coordinates: bind pairs/s of MVC, Green, Wachspress, biharmonic in one run"
"$bin/bench_coords"
echo "== vector field drag step"
"$bin/bench_vector_field"
echo "== automatic cages"
"$bin/bench_autocage"
echo "== CLI --stats, armadillo in its automatic 250-vertex cage"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$bin/cagedeform" cage --mesh "$build/test-data/armadillo.off" --target-vertices 250 -o "$tmp/cage.obj" >/dev/null
for m in mvc green harmonic biharmonic; do
  "$bin/cagedeform" deform --mesh "$build/test-data/armadillo.off" --cage "$tmp/cage.obj" \
    --method "$m" -o "$tmp/out.obj" --stats
done
"$bin/cagedeform" lattice --mesh "$build/test-data/armadillo.off" --dims 4x4x4 -o "$tmp/lat.obj"
for b in bernstein bspline; do
  "$bin/cagedeform" deform --mesh "$build/test-data/armadillo.off" --cage "$tmp/lat.obj" \
    --method ffd --basis "$b" -o "$tmp/out.obj" --stats
done
