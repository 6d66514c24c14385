# shellcheck shell=bash
# tessera draw2d (issue 4 "raster: 2D"): JSON shapes → PNG with the scan conversion of seed 004
# slides 1–12. Sourced by tests/cli/run.sh (check, expect_grep, $bin, $tmp). Bad documents exit
# 1 naming the file and the JSON pointer; bad flags exit 2.
d2=$tmp/draw2d
mkdir -p "$d2"
cat >"$d2/shapes.json" <<'EOF'
{"size": [96, 64], "background": [255, 255, 255],
 "shapes": [
  {"polygon": [[[4, 4], [60, 4], [60, 60], [4, 60]], [[20, 20], [44, 20], [44, 44], [20, 44]]],
   "rule": "evenodd", "color": [40, 90, 200]},
  {"fill": [30, 30], "color": [250, 200, 0], "connectivity": 4},
  {"tessellate": [[70, 4], [92, 20], [66, 14], [90, 6], [76, 26]], "rule": "nonzero",
   "color": [200, 40, 40], "edges": true},
  {"line": [0, 63, 95, 30]},
  {"line": [0, 0, 95, 63], "algorithm": "dda", "color": [0, 128, 0]},
  {"line": [10, 62, 40, 2], "algorithm": "equation"},
  {"line": [50.5, 62.25, 94.5, 40.75], "algorithm": "wu", "color": [0, 0, 255]},
  {"line": [50.5, 58.25, 94.5, 36.75], "algorithm": "area", "color": [0, 0, 0, 160]}
 ]}
EOF
# PNG width and height: bytes 16..23 of the file (the IHDR chunk), big-endian.
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{print $3*256+$4 "x" $7*256+$8}'; }

check draw2d-help 0 "$bin" draw2d --help
check draw2d-ok 0 "$bin" draw2d "$d2/shapes.json" -o "$d2/a.png"
check draw2d-size-from-document 0 test "$(png_size "$d2/a.png")" = 96x64
check draw2d-size-flag 0 "$bin" draw2d "$d2/shapes.json" -o "$d2/b.png" --size 40x30 --background 0,0,0
check draw2d-size-flag-wins 0 test "$(png_size "$d2/b.png")" = 40x30
check draw2d-deterministic 0 "$bin" draw2d "$d2/shapes.json" -o "$d2/c.png"
check draw2d-same-bytes 0 cmp "$d2/a.png" "$d2/c.png"
echo '[{"fill": [0, 0], "color": [1, 2, 3]}]' >"$d2/bare.json"
check draw2d-bare-array 0 "$bin" draw2d "$d2/bare.json" -o "$d2/d.png"
check draw2d-default-size 0 test "$(png_size "$d2/d.png")" = 256x256

# Bad documents: exit 1, the file and the JSON pointer named.
echo '[{"line": [0, 0, 1, 1]' >"$d2/truncated.json"
check draw2d-bad-json 1 "$bin" draw2d "$d2/truncated.json" -o "$d2/x.png"
expect_grep draw2d-bad-json-named "$tmp/err" "truncated.json: invalid JSON"
echo '{"shapes": [{"fill": [0, 0]}, {"line": [0, 0, "x", 1]}]}' >"$d2/type.json"
check draw2d-bad-type 1 "$bin" draw2d "$d2/type.json" -o "$d2/x.png"
expect_grep draw2d-bad-type-path "$tmp/err" "type.json: /shapes/1/line/2: expected an integer"
echo '{"size": [100000, 100000], "shapes": []}' >"$d2/huge.json"
check draw2d-huge-size 1 "$bin" draw2d "$d2/huge.json" -o "$d2/x.png"
expect_grep draw2d-huge-size-path "$tmp/err" "huge.json: /size/0: expected an integer in 1..16384"
echo '[{"polygon": [[0, 0], [1e400, 0], [1, 1]]}]' >"$d2/overflow.json"
check draw2d-number-overflow 1 "$bin" draw2d "$d2/overflow.json" -o "$d2/x.png"
expect_grep draw2d-number-overflow-named "$tmp/err" "overflow.json: invalid JSON"
echo '[{"polygon": [[0, 0], [1, 0], [1, 1]], "rule": "odd"}]' >"$d2/rule.json"
check draw2d-bad-rule 1 "$bin" draw2d "$d2/rule.json" -o "$d2/x.png"
expect_grep draw2d-bad-rule-path "$tmp/err" 'rule.json: /0/rule: expected one of "evenodd", "nonzero"'
check draw2d-missing-file 1 "$bin" draw2d "$d2/none.json" -o "$d2/x.png"
expect_grep draw2d-missing-file-named "$tmp/err" "none.json"
check draw2d-unwritable 1 "$bin" draw2d "$d2/shapes.json" -o "$d2/no/such/dir/x.png"

# Usage errors: exit 2.
check draw2d-no-output 2 "$bin" draw2d "$d2/shapes.json"
check draw2d-bad-size 2 "$bin" draw2d "$d2/shapes.json" -o "$d2/x.png" --size 0x10
check draw2d-size-too-big 2 "$bin" draw2d "$d2/shapes.json" -o "$d2/x.png" --size 20000x10
check draw2d-size-junk 2 "$bin" draw2d "$d2/shapes.json" -o "$d2/x.png" --size 10x10x
check draw2d-bad-background 2 "$bin" draw2d "$d2/shapes.json" -o "$d2/x.png" --background 1,2
check draw2d-background-range 2 "$bin" draw2d "$d2/shapes.json" -o "$d2/x.png" --background 1,2,256
