# shellcheck shell=bash
# tessera raycast and tessera pick (issue 5). Sourced by tests/cli/run.sh (check, expect_grep,
# $bin, $tmp). Hand-checked on the generated cube (corners ±0.57735): every ray from a point
# inside a closed cube hits it; a 64×64 view from (0,0,5) sees the front face at distance
# 5 − 0.57735 ≈ 4.42 near the image centre, and with --all the back face behind it at ≈ 5.58.
rd=$tmp/raycast
mkdir -p "$rd"
"$bin" generate platonic --schlafli 4,3 -o "$rd/cube.off" >/dev/null
check raycast-help 0 "$bin" raycast --help
check pick-help 0 "$bin" pick --help
check raycast-incoherent 0 "$bin" raycast "$rd/cube.off" --rays incoherent --count 5000 --seed 3 --json
expect_grep raycast-incoherent-keys "$tmp/out" '"build_ms":.*"mrays_per_s":.*"rays":5000,"hits":5000'
check raycast-primary 0 "$bin" raycast "$rd/cube.off" --size 64x48 --eye 0,0,5 --target 0,0,0 --json -o "$rd/depth.png"
expect_grep raycast-primary-rays "$tmp/out" '"rays":3072'
check raycast-depth-png 0 test -s "$rd/depth.png"
check raycast-threads 0 bash -c "\"$bin\" raycast \"$rd/cube.off\" --size 64x48 --threads 1 --json | grep -o '\"hits\":[0-9]*' > \"$rd/h1\"; \"$bin\" raycast \"$rd/cube.off\" --size 64x48 --threads 2 --json | grep -o '\"hits\":[0-9]*' | diff - \"$rd/h1\""
check raycast-missing 1 "$bin" raycast "$rd/none.off"
expect_grep raycast-missing-named "$tmp/err" "none.off"
check raycast-bad-rays 2 "$bin" raycast "$rd/cube.off" --rays sideways
check pick-front 0 "$bin" pick "$rd/cube.off" --size 64x64 --eye 0,0,5 --target 0,0,0 --pixel 32,32 --json
expect_grep pick-front-distance "$tmp/out" '"distance":4.42'
check pick-all 0 "$bin" pick "$rd/cube.off" --size 64x64 --eye 0,0,5 --target 0,0,0 --pixel 32,32 --all --json
expect_grep pick-all-back "$tmp/out" '"distance":5.57'
check pick-miss 0 "$bin" pick "$rd/cube.off" --size 64x64 --eye 0,0,5 --target 0,0,0 --pixel 0,0
expect_grep pick-miss-nothing "$tmp/out" 'nothing'
check pick-outside 2 "$bin" pick "$rd/cube.off" --size 64x64 --pixel 64,3
check pick-missing 1 "$bin" pick "$rd/none.off" --pixel 1,1
