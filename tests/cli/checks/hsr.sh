# shellcheck shell=bash
# tessera render --hsr and --hidden-line (issue 5). Sourced by tests/cli/run.sh (check,
# expect_grep, $bin, $tmp). On the default scene the polygon methods that resolve visibility
# exactly (painter's, BSP, scanline, Warnock) agree with the flat z-buffer reference on every
# pixel (docs/hidden-surface.md), so their PNGs are byte-identical to each other.
hd=$tmp/hsr
mkdir -p "$hd"
for m in zbuffer painter bsp scanline raycast listpriority warnock; do
  check "hsr-$m" 0 "$bin" render --hsr "$m" --size 160x90 -o "$hd/$m.png" --json
  expect_grep "hsr-$m-json" "$tmp/out" "\"hsr\":\"$m\""
done
for m in bsp scanline warnock; do check "hsr-$m-equals-painter" 0 cmp "$hd/painter.png" "$hd/$m.png"; done
check hsr-unknown 2 "$bin" render --hsr zbuf --size 16x16 -o "$hd/x.png"
check hidden-line 0 "$bin" render --hidden-line appel --size 160x90 -o "$hd/lines.png"
check hidden-line-svg 0 grep -q "<svg" "$hd/lines.svg"
check hidden-line-svg-path 0 "$bin" render --hidden-line appel --size 64x36 -o "$hd/l2.png" --svg "$hd/other.svg"
check hidden-line-svg-written 0 test -s "$hd/other.svg"
check hidden-line-unknown 2 "$bin" render --hidden-line roberts --size 16x16 -o "$hd/x.png"
