# shellcheck shell=bash
# tessera collide (issue 7): OBB-tree queries between two meshes, B placed by a pose. Sourced by
# tests/cli/run.sh (check, expect_grep, $bin, $tmp). Hand-computed answers on two cubes
# [-1, 1]³; bad pose files exit 1 naming the file and line; bad flags exit 2.
cd_=$tmp/collide
mkdir -p "$cd_"
"$bin" generate box --radius 1 -o "$cd_/cube.off" >/dev/null
cat >"$cd_/poses.txt" <<'EOP'
# idx qw qx qy qz tx ty tz
0 1 0 0 0 1.5 0 0

1 1 0 0 0 4 0 0
7 0.9238795325112867 0 0 0.3826834323650898 3 0 0
9 2 0 0 0 2 0 0
EOP
# (9: an unnormalised quaternion, normalised; B's face touches A's at x = 1.)
check collide-help 0 "$bin" collide --help
check collide-overlap 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --pose 1,0,0,0,1.5,0,0
expect_grep collide-overlap-out "$tmp/out" "^colliding 1$"
check collide-apart 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --pose 1,0,0,0,4,0,0
expect_grep collide-apart-out "$tmp/out" "^colliding 0$"
check collide-distance 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --pose 1,0,0,0,4,0,0 --mode distance
expect_grep collide-distance-out "$tmp/out" "^distance 2$"
# B at (1.5, 0.5, 0.5): its corner (0.5, −0.5, −0.5) is 0.5 deep in A, A's (1, 1, 1) 0.5 in B.
check collide-penetration 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --pose 1,0,0,0,1.5,0.5,0.5 --mode penetration
expect_grep collide-penetration-out "$tmp/out" "^penetration 0.5$"
check collide-penetration-apart 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --pose 1,0,0,0,4,0,0 --mode penetration
expect_grep collide-penetration-apart-out "$tmp/out" "^penetration 0$"
check collide-aabb-tree 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --pose 1,0,0,0,1.5,0,0 --tree aabb
expect_grep collide-aabb-tree-out "$tmp/out" "^colliding 1$"
check collide-poses-boolean 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --poses "$cd_/poses.txt" --out "$cd_/b.txt"
check collide-poses-boolean-out 0 test "$(cat "$cd_/b.txt" | tr '\n' ' ')" = "0 1 1 0 7 0 9 1 "
check collide-poses-distance 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --poses "$cd_/poses.txt" --out "$cd_/d.txt" --mode distance
# Rotated 45° about z at x = 3: B's nearest edge at x = 3 − √2, 2 − √2 from A's face x = 1.
check collide-poses-distance-out 0 awk 'NR==1&&!($1==0&&$2==0){e=1} NR==2&&!($1==1&&$2==2){e=1}
  NR==3&&!($1==7&&($2-0.585786437627)^2<1e-14){e=1} NR==4&&!($1==9&&$2==0){e=1}
  END{exit e||NR!=4}' "$cd_/d.txt"
check collide-poses-contacts 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --poses "$cd_/poses.txt" --mode contacts --json
expect_grep collide-json-keys "$tmp/out" '"build_ms": .*"queries": 4, "queries_per_s": .*"colliding": 2}'
expect_grep collide-contacts-to-stdout "$tmp/out" "^1 0$"

# The same results on 1 and 2 threads, for 300 random poses.
awk 'BEGIN{srand(5); for(i=0;i<300;i++) printf "%d %f %f %f %f %f %f %f\n", i, rand()-0.5,
  rand()-0.5, rand()-0.5, rand()-0.5, 6*rand()-3, 6*rand()-3, 6*rand()-3}' >"$cd_/many.txt"
check collide-threads-1 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --poses "$cd_/many.txt" --out "$cd_/t1.txt" --mode distance --threads 1
check collide-threads-2 0 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --poses "$cd_/many.txt" --out "$cd_/t2.txt" --mode distance --threads 2
check collide-threads-same 0 cmp "$cd_/t1.txt" "$cd_/t2.txt"

# Bad input: exit 1 with the file and line; bad flags: exit 2.
printf '0 1 0 0 0 0 0 0\n1 1 0 0 zero 0 0 0\n' >"$cd_/bad.txt"
check collide-bad-line 1 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --poses "$cd_/bad.txt" --out "$cd_/x.txt"
expect_grep collide-bad-line-named "$tmp/err" "bad.txt:2: want"
printf '3 0 0 0 0 1 2 3\n' >"$cd_/zero.txt"
check collide-zero-quaternion 1 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --poses "$cd_/zero.txt"
expect_grep collide-zero-quaternion-named "$tmp/err" "zero.txt:1: the quaternion is zero"
echo "OFF garbage" >"$cd_/broken.off"
check collide-bad-mesh 1 "$bin" collide "$cd_/broken.off" "$cd_/cube.off"
expect_grep collide-bad-mesh-named "$tmp/err" "broken.off"
check collide-bad-mode 2 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --mode nearest
check collide-bad-tree 2 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --tree kdop
check collide-bad-pose 2 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --pose 1,0,0
check collide-pose-and-poses 2 "$bin" collide "$cd_/cube.off" "$cd_/cube.off" --pose 1,0,0,0,0,0,0 --poses "$cd_/poses.txt"

if [[ -n "${TESSERA_MESHES:-}" && -f "$TESSERA_MESHES/armadillo.off" ]]; then
  check collide-real-meshes 0 "$bin" collide "$TESSERA_MESHES/armadillo.off" "$TESSERA_MESHES/bunny00.off" --poses "$cd_/many.txt" --json
  expect_grep collide-real-meshes-json "$tmp/out" '"queries": 300'
fi
