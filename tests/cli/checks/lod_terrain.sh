# shellcheck shell=bash
# tessera lod terrain (seed 001 §5: view-dependent P-quadtree refinement of a height field).
# Sourced by tests/cli/run.sh (check, expect_grep, $bin, $tmp). The JSON keys, the written mesh's
# topology read back by `tessera info` (a disc: one boundary loop, manifold, genus 0 — no cracks),
# thread-count independence, a PGM height map, and bad input / usage errors.
ld_=$tmp/lod_terrain
mkdir -p "$ld_"
check lod-help 0 "$bin" lod --help
check lod-terrain-help 0 "$bin" lod terrain --help
expect_grep lod-terrain-help-pixel "$tmp/out" "--pixel-error"
check lod-no-subcommand 2 "$bin" lod
check lod-terrain-json 0 "$bin" lod terrain --size 129 --seed 3 --json
for k in nodes_total nodes_selected select_ms triangulate_ms triangles; do
  expect_grep "lod-terrain-key-$k" "$tmp/out" "\"$k\":"
done
expect_grep lod-terrain-nodes-total "$tmp/out" '"nodes_total":5461,'  # (4^7 − 1) / 3
check lod-terrain-text 0 "$bin" lod terrain --size 65
expect_grep lod-terrain-text-says "$tmp/out" "terrain 65x65: 1365 nodes"

# Without cone culling the mesh is a disc (only the terrain border is boundary): read it back.
check lod-terrain-ply 0 "$bin" lod terrain --size 257 --no-cone-cull --eye 0,60,120 \
  --target 0,0,-40 --pixel-error 2 -o "$ld_/t1.ply" --threads 1
check lod-terrain-info 0 "$bin" info --json "$ld_/t1.ply"
expect_grep lod-terrain-one-loop "$tmp/out" '"boundary_loops":1,'
expect_grep lod-terrain-manifold "$tmp/out" '"manifold":true'
expect_grep lod-terrain-genus0 "$tmp/out" '"genus":0'
expect_grep lod-terrain-connected "$tmp/out" '"components":1,'
check lod-terrain-ply-2 0 "$bin" lod terrain --size 257 --no-cone-cull --eye 0,60,120 \
  --target 0,0,-40 --pixel-error 2 -o "$ld_/t2.ply" --threads 2
check lod-terrain-threads-same 0 cmp "$ld_/t1.ply" "$ld_/t2.ply"

# A coarser pixel error selects fewer nodes.
"$bin" lod terrain --size 257 --pixel-error 1 --json >"$ld_/p1.json"
"$bin" lod terrain --size 257 --pixel-error 8 --json >"$ld_/p8.json"
sel() { sed 's/.*"nodes_selected":\([0-9]*\).*/\1/' "$1"; }
check lod-terrain-pixel-error-coarser 0 test "$(sel "$ld_/p8.json")" -lt "$(sel "$ld_/p1.json")"

# A 16-bit binary PGM height map (5 × 5, resampled to 33 × 33).
printf 'P5\n5 5\n65535\n' >"$ld_/h.pgm"
for i in $(seq 1 25); do printf '%b' "$(printf '\\x%02x\\x%02x' $((i * 9)) $((i * 7)))"; done >>"$ld_/h.pgm"
check lod-terrain-pgm-size 0 test "$(wc -c <"$ld_/h.pgm")" -eq 63
check lod-terrain-heightmap 0 "$bin" lod terrain --size 33 --heightmap "$ld_/h.pgm" --json

# Bad input: exit 1 naming the file; bad flags: exit 2.
check lod-terrain-missing-heightmap 1 "$bin" lod terrain --heightmap "$ld_/none.pgm"
expect_grep lod-terrain-missing-named "$tmp/err" "none.pgm"
head -c 20 "$ld_/h.pgm" >"$ld_/trunc.pgm"
check lod-terrain-truncated-heightmap 1 "$bin" lod terrain --size 33 --heightmap "$ld_/trunc.pgm"
expect_grep lod-terrain-truncated-named "$tmp/err" "trunc.pgm: byte .*truncated raster"
check lod-terrain-bad-size 2 "$bin" lod terrain --size 100
expect_grep lod-terrain-bad-size-why "$tmp/err" "2^m + 1"
check lod-terrain-size-two 2 "$bin" lod terrain --size 2
check lod-terrain-bad-image 2 "$bin" lod terrain --image 12
check lod-terrain-bad-pixel-error 2 "$bin" lod terrain --pixel-error 0
check lod-terrain-eye-alone 2 "$bin" lod terrain --eye 1,2,3
check lod-terrain-unwritable 1 "$bin" lod terrain --size 33 -o /nonexistent-dir/t.ply

# tessera render --terrain: the selected terrain rendered for the render camera.
check render-terrain 0 "$bin" render --terrain --terrain-size 129 --seed 2 --pixel-error 2 \
  -o "$ld_/terrain.png" --size 160x90
check render-terrain-png 0 test -s "$ld_/terrain.png"
check render-terrain-with-input 2 "$bin" render "$ld_/t1.ply" --terrain -o "$ld_/x.png"
check render-terrain-bad-size 2 "$bin" render --terrain --terrain-size 100 -o "$ld_/x.png"
check render-terrain-missing-heightmap 1 "$bin" render --terrain --heightmap "$ld_/none.pgm" \
  -o "$ld_/x.png"
expect_grep render-terrain-missing-named "$tmp/err" "none.pgm"
check render-terrain-threads-1 0 "$bin" render --terrain --terrain-size 257 -o "$ld_/r1.png" \
  --size 320x180 --threads 1
check render-terrain-threads-2 0 "$bin" render --terrain --terrain-size 257 -o "$ld_/r2.png" \
  --size 320x180 --threads 2
check render-terrain-threads-same 0 cmp "$ld_/r1.png" "$ld_/r2.png"
check render-terrain-turntable 0 "$bin" render --terrain --terrain-size 65 --turntable 2 \
  -o "$ld_/tt.png" --size 64x36
check render-terrain-turntable-files 0 test -s "$ld_/tt_0001.png"
