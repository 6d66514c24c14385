#!/usr/bin/env bash
# Builds the benchmarks and the peer benchmarks (Release, TESSERA_PEERS=ON) in build-bench/ and
# runs them all, 5 repetitions each, printing medians. The numbers in bench/RESULTS.md come from
# this script. Usage: bench/run.sh [MESH_DIR]   (MESH_DIR: get-meshes.sh output, for the
# real-mesh rows; default ../data/meshes if present)
set -euo pipefail
cd "$(dirname "$0")/.."
meshes=${1:-}
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DTESSERA_TESTS=OFF -DTESSERA_PEERS=ON >/dev/null
cmake --build build-bench -j"$(nproc)" >/dev/null
args=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_color=false)
for b in io_bench mesh_bench scene_bench cull_bench peer_obj_peer peer_vcache_peer peer_scene_peer; do
  echo "== $b"
  TESSERA_MESHES=${meshes:-${TESSERA_MESHES:-}} ./build-bench/$b "${args[@]}" 2>&1 | grep -E "_median|^Run|^CPU|^Load" || true
done
# Programs that print their own tables (medians inside): ray casting against Embree, the
# hidden-surface comparison of docs/hidden-surface.md, and the spatial structures.
for b in peer_raycast_peer hsr_table; do
  echo "== $b"
  [[ -x ./build-bench/$b ]] || { echo "(not built: a peer library is missing)"; continue; }
  TESSERA_MESHES=${meshes:-${TESSERA_MESHES:-}} ./build-bench/$b
done
echo "== spatial_bench"
./build-bench/spatial_bench "${args[@]}" 2>&1 | grep -E "_median|^Run|^CPU|^Load" || true
