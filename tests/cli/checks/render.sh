# tessera render (issue 4 "CLI: the main job"): the default scene, mesh files, scenes, the
# --json keys, turntables, and bad input / usage errors.
check render-help 0 "$bin" render --help
check render-default 0 "$bin" render -o "$tmp/demo.png" --size 320x180
expect_grep render-default-says "$tmp/out" "320x180"
check render-default-png 0 test -s "$tmp/demo.png"
check render-json 0 "$bin" render -o "$tmp/demo.png" --size 160x90 --repeat 2 --json
for k in frame_ms_median frame_ms_min triangles pixels_covered stages vertex_ms setup_ms raster_ms; do
  expect_grep "render-json-$k" "$tmp/out" "\"$k\":"
done
"$bin" generate torus -o "$tmp/torus.off" >/dev/null
check render-mesh 0 "$bin" render "$tmp/torus.off" -o "$tmp/torus.png" --size 200x150 \
  --shading flat --cull none --background 0,0,0 --threads 2
check render-mesh-eye 0 "$bin" render "$tmp/torus.off" -o "$tmp/torus.png" --size 64x64 \
  --eye 0,3,3 --target 0,0,0 --up 0,1,0 --fovy 50 --near 0.5 --far 20 --wireframe
check render-scene 0 "$bin" render "$(dirname "$0")/../../examples/scenes/solids.json" -o "$tmp/s.png" --size 96x64
check render-turntable 0 "$bin" render "$tmp/torus.off" -o "$tmp/tt.png" --size 48x48 --turntable 3
check render-turntable-files 0 test -s "$tmp/tt_0002.png"
# Byte-identical PNGs on 1, 2 and 4 threads and without SIMD: the default scene, and armadillo
# when the real meshes are there (issue 4 "Determinism").
determinism() {  # determinism NAME ARGS...
  local name=$1
  shift
  "$bin" render "$@" -o "$tmp/$name-ref.png" --threads 1 >/dev/null
  for variant in "--threads 2" "--threads 4" "--threads 2 --no-simd" "--threads 1 --no-simd"; do
    # shellcheck disable=SC2086
    "$bin" render "$@" -o "$tmp/$name-v.png" $variant >/dev/null
    check "render-deterministic-$name-${variant// /}" 0 cmp "$tmp/$name-ref.png" "$tmp/$name-v.png"
  done
}
determinism default --size 640x360
determinism default-flat --size 320x180 --shading flat --wire-overlay
if [[ -n ${TESSERA_MESHES:-} && -e $TESSERA_MESHES/armadillo.off ]]; then
  determinism armadillo "$TESSERA_MESHES/armadillo.off" --size 800x600
  determinism armadillo-gouraud "$TESSERA_MESHES/armadillo.off" --size 640x480 --shading gouraud
fi
check render-missing 1 "$bin" render "$tmp/none.off" -o "$tmp/x.png"
expect_grep render-missing-named "$tmp/err" "none.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' >"$tmp/broken.off"
check render-broken 1 "$bin" render "$tmp/broken.off" -o "$tmp/x.png"
check render-no-output 2 "$bin" render
check render-bad-size 2 "$bin" render -o "$tmp/x.png" --size 12
check render-huge-size 2 "$bin" render -o "$tmp/x.png" --size 100000x10
check render-bad-shading 2 "$bin" render -o "$tmp/x.png" --shading toon
check render-eye-alone 2 "$bin" render -o "$tmp/x.png" --eye 1,2,3
check render-eye-is-target 1 "$bin" render -o "$tmp/x.png" --eye 1,2,3 --target 1,2,3
check render-bad-background 2 "$bin" render -o "$tmp/x.png" --background 0,0,300
check render-unwritable 1 "$bin" render -o "/nonexistent-dir/x.png" --size 16x16
# --scene-camera: the JSON scene's camera; none in the default scene; not with --eye.
check render-scene-camera 0 "$bin" render "$(dirname "$0")/../../examples/scenes/mesh_file.json" \
  --scene-camera -o "$tmp/sc.png" --size 96x54
check render-scene-camera-none 1 "$bin" render --scene-camera -o "$tmp/sc.png" --size 32x32
expect_grep render-scene-camera-none-why "$tmp/err" "no camera node"
check render-scene-camera-eye 2 "$bin" render --scene-camera --eye 1,1,1 --target 0,0,0 -o "$tmp/sc.png"
