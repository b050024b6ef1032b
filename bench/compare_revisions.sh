#!/usr/bin/env bash
# Runs the README's bind and per-frame benchmarks of two revisions side by
# side in one script: OLD is built (benchmarks only) in a temporary worktree,
# NEW is the given build folder; each benchmark program of both runs in turn,
# ROUNDS times, interleaved, and the script prints per benchmark the fastest
# real time of each and NEW/OLD.
#   bench/compare_revisions.sh OLD_REV [build-dir] [rounds]
# Example: bench/compare_revisions.sh 60ca24f build 2
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
old_rev="${1:?usage: bench/compare_revisions.sh OLD_REV [build-dir] [rounds]}"
build="$(cd "${2:-$root/build}" && pwd)"
rounds="${3:-2}"
work="$(mktemp -d)"
cleanup() {
  git -C "$root" worktree remove --force "$work/src" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT

git -C "$root" worktree add --detach "$work/src" "$old_rev" >/dev/null
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$work/src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
programs=(bench_mvc bench_methods bench_vector_field)
cmake --build "$work/build" -j"$(nproc)" --target "${programs[@]}" >/dev/null
cmake -DDEST="$build/test-data" -P "$root/tests/fetch_test_meshes.cmake"
ln -sfn "$build/test-data" "$work/build/test-data"

# The bind and per-frame rows of the README (not the accuracy or CHOLMOD rows).
filter='BM_Mvc|BM_Dense|HarmonicBind/(32|64)/|GreenBindPairs|MvcBindPairs|FfdBspline|HarmonicDeform|Vf|Drag|Step'
echo "== machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); old $old_rev, new $(git -C "$root" rev-parse --short HEAD)"
for ((r = 1; r <= rounds; ++r)); do
  for p in "${programs[@]}"; do
    for side in old new; do
      dir="$build"; [[ $side == old ]] && dir="$work/build"
      (cd "$dir" && "$dir/bin/$p" --benchmark_filter="$filter" --benchmark_format=json \
        --benchmark_out="$work/$side-$p-$r.json" --benchmark_out_format=json >/dev/null 2>&1) ||
        echo "($side $p failed in round $r)"
    done
  done
done
python3 - "$work" <<'EOF'
import glob, json, os, sys
work = sys.argv[1]
best = {}
for f in glob.glob(os.path.join(work, '*.json')):
    side = os.path.basename(f).split('-')[0]
    try:
        data = json.load(open(f))
    except ValueError:
        continue
    for b in data.get('benchmarks', []):
        if b.get('run_type') == 'aggregate':
            continue
        t = b['real_time'] * {'ns': 1e-9, 'us': 1e-6, 'ms': 1e-3, 's': 1.0}[b['time_unit']]
        key = (b['name'], side)
        best[key] = min(best.get(key, t), t)
names = sorted({n for n, _ in best})
print(f"{'benchmark':48s} {'old':>12s} {'new':>12s} {'new/old':>8s}")
for n in names:
    o, w = best.get((n, 'old')), best.get((n, 'new'))
    fmt = lambda x: f"{x * 1e3:10.3f}ms" if x is not None else f"{'-':>12s}"
    ratio = f"{w / o:8.3f}" if o and w else f"{'-':>8s}"
    print(f"{n:48s} {fmt(o)} {fmt(w)} {ratio}")
EOF
