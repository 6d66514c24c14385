# shellcheck shell=bash
# tessera simplify (issue 6): edge-collapse decimation of a mesh file. Sourced by
# tests/cli/run.sh (check, expect_grep, $bin, $tmp). A generated torus (2,304 triangles,
# genus 1) keeps its genus; a cube goes down to a tetrahedron and no further; bad input exits 1
# naming the file, bad flags exit 2.
sd=$tmp/simplify
mkdir -p "$sd"
"$bin" generate torus --resolution 48 -o "$sd/torus.off" >/dev/null
check simplify-help 0 "$bin" simplify --help
if [[ -f $sd/torus.off ]]; then
  check simplify-ratio 0 "$bin" simplify "$sd/torus.off" "$sd/t10.off" --ratio 0.1 --json
  for k in triangles_in triangles_out ms max_error; do
    expect_grep "simplify-key-$k" "$tmp/out" "\"$k\":"
  done
  check simplify-ratio-info 0 "$bin" info --json "$sd/t10.off"
  expect_grep simplify-ratio-genus "$tmp/out" '"genus":1'
  expect_grep simplify-ratio-closed "$tmp/out" '"closed":true'
  check simplify-triangles 0 "$bin" simplify "$sd/torus.off" "$sd/t100.ply" --triangles 100 --json
  expect_grep simplify-triangles-out "$tmp/out" '"triangles_out": \(99\|100\)[,}]'
  check simplify-error 0 "$bin" simplify "$sd/torus.off" "$sd/te.obj" --error 0.05 --measure --json
  expect_grep simplify-error-hausdorff "$tmp/out" '"hausdorff": 0\.0[0-4]'
fi
"$bin" generate box --radius 1 -o "$sd/cube.off" >/dev/null
check simplify-cube 0 "$bin" simplify "$sd/cube.off" "$sd/c.off" --triangles 1 --json
# Down to a tetrahedron, never below: no collapse may close one (the link condition).
expect_grep simplify-cube-tetrahedron "$tmp/out" '"triangles_out": 4[,}]'
check simplify-cube-info 0 "$bin" info --json "$sd/c.off"
expect_grep simplify-cube-closed "$tmp/out" '"closed":true'
check simplify-no-target 2 "$bin" simplify "$sd/cube.off" "$sd/c.off"
expect_grep simplify-no-target-why "$tmp/err" "wants a target"
check simplify-bad-ratio 2 "$bin" simplify "$sd/cube.off" "$sd/c.off" --ratio 1.5
check simplify-bad-out 2 "$bin" simplify "$sd/cube.off" "$sd/c.xyz" --ratio 0.5
check simplify-missing 1 "$bin" simplify "$sd/none.off" "$sd/c.off" --ratio 0.5
expect_grep simplify-missing-named "$tmp/err" "none.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n' >"$sd/nan.off"
check simplify-nan 1 "$bin" simplify "$sd/nan.off" "$sd/c.off" --ratio 0.5
expect_grep simplify-nan-named "$tmp/err" "nan.off"
