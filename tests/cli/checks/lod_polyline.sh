# shellcheck shell=bash
# tessera lod polyline (issue 6): the seed 002 §18 heap reduction of a polyline file. Sourced by
# tests/cli/run.sh (check, expect_grep, $bin, $tmp). A closed 8-point outline whose three
# near-collinear bumps go first (hand-checked weights: 0.01, 0.02 and the flat corner of the
# spike), bad files exit 1 naming file and line, bad flags exit 2.
pd=$tmp/polyline
mkdir -p "$pd"
printf 'closed\n0 0\n1 0.01\n2 0\n3 1\n4 0\n5 0.02\n6 0\n6 3\n' >"$pd/outline.txt"
check polyline-help 0 "$bin" lod polyline --help
check polyline-keep4 0 "$bin" lod polyline "$pd/outline.txt" --keep 4
expect_grep polyline-keep4-closed "$tmp/out" '^closed$'
expect_grep polyline-keep4-spike "$tmp/out" '^3 1$'
expect_grep polyline-keep4-corner "$tmp/out" '^6 3$'
check polyline-keep4-count 0 bash -c "\"$bin\" lod polyline \"$pd/outline.txt\" --keep 4 | grep -c '^[0-9]' | grep -qx 4"
check polyline-json 0 "$bin" lod polyline "$pd/outline.txt" --keep 5 --json
expect_grep polyline-json-keys "$tmp/out" '"points_in": 8, "points_out": 5, "closed": true'
check polyline-out 0 "$bin" lod polyline "$pd/outline.txt" --keep 6 -o "$pd/six.txt"
check polyline-out-reread 0 "$bin" lod polyline "$pd/six.txt" --keep 6 --json
expect_grep polyline-out-six "$tmp/out" '"points_in": 6'
check polyline-missing 1 "$bin" lod polyline "$pd/none.txt" --keep 3
expect_grep polyline-missing-named "$tmp/err" "none.txt"
printf '0 0\n1 nan\n2 0\n' >"$pd/nan.txt"
check polyline-nan 1 "$bin" lod polyline "$pd/nan.txt" --keep 2
expect_grep polyline-nan-line "$tmp/err" "nan.txt:2"
check polyline-no-keep 2 "$bin" lod polyline "$pd/outline.txt"
