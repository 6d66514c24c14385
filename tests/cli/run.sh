#!/usr/bin/env bash
# End-to-end checks of the tessera command line: exit codes, --help, --json keys.
# Usage: run.sh TESSERA DATA_DIR
set -uo pipefail
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
check() {  # check NAME EXPECTED_STATUS CMD...
  local name=$1 want=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [[ $got -eq $want ]]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL $name: status $got, wanted $want"
    sed 's/^/  stdout: /' "$tmp/out" | head -5
    sed 's/^/  stderr: /' "$tmp/err" | head -5
  fi
}
expect_grep() {  # expect_grep NAME FILE PATTERN
  if grep -q -- "$3" "$2"; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAIL $1: '$3' not in $2:"; head -5 "$2"; fi
}

check help 0 "$bin" --help
check no-subcommand 2 "$bin"
check unknown-flag 2 "$bin" info --no-such-flag x
for sub in info convert generate; do check "$sub-help" 0 "$bin" "$sub" --help; done
check missing-file 1 "$bin" info "$tmp/none.off"
expect_grep missing-file-named "$tmp/err" "none.off"

check generate-cube 0 "$bin" generate platonic --schlafli 4,3 -o "$tmp/cube.off"
check info-cube 0 "$bin" info --json "$tmp/cube.off"
expect_grep cube-json "$tmp/out" '"vertices":8'
expect_grep cube-genus "$tmp/out" '"genus":0'
keys='file format vertices unreferenced_vertices edges faces triangles boundary_edges boundary_loops components nonmanifold_edges nonmanifold_vertices manifold closed orientable euler genus bbox_min bbox_max'
for k in $keys; do expect_grep "key-$k" "$tmp/out" "\"$k\":"; done
check bad-schlafli 2 "$bin" generate platonic --schlafli 4,4 -o "$tmp/x.off"
expect_grep bad-schlafli-why "$tmp/err" "2/p + 2/q"

printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' >"$tmp/bad.off"
check bad-index 1 "$bin" info "$tmp/bad.off"
expect_grep bad-index-line "$tmp/err" "bad.off:6"

check convert-stl 0 "$bin" convert "$tmp/cube.off" "$tmp/cube.stl"
check convert-weld 0 "$bin" convert --weld 1e-6 "$tmp/cube.stl" "$tmp/cube2.ply"
check info-welded 0 "$bin" info --json "$tmp/cube2.ply"
expect_grep welded-closed "$tmp/out" '"closed":true'
expect_grep welded-vertices "$tmp/out" '"vertices":8'

# Real meshes (Debian's CGAL data, fetched by .ci/run): `info --json` against counts made
# independently (a brute-force count over edge maps and union-find in
# tests/mesh/topology_realmesh_test.cpp, and the meshes' known genus).
if [[ -n ${TESSERA_MESHES:-} && -f $TESSERA_MESHES/armadillo.off ]]; then
  while read -r file expect; do
    check "info-$file" 0 "$bin" info --json "$TESSERA_MESHES/$file"
    for kv in $expect; do expect_grep "$file-$kv" "$tmp/out" "\"${kv%%=*}\":${kv#*=}[,}]"; done
  done <<'EOT'
armadillo.off vertices=26002 edges=78000 faces=52000 boundary_loops=0 components=1 closed=true genus=0
bunny00.off vertices=37706 edges=113112 faces=75408 boundary_loops=0 components=1 closed=true genus=0
double-torus-example.off vertices=231 edges=453 faces=220 boundary_loops=0 components=1 closed=true genus=2
3torus.off vertices=19 edges=46 faces=23 boundary_loops=0 components=1 closed=true genus=3
elephant-with-holes.off vertices=2798 edges=7371 faces=4463 boundary_loops=106 components=1 closed=false genus=3
mesh_with_border.off vertices=548 edges=1561 faces=1014 boundary_loops=1 components=1 closed=false genus=0
cube-ouvert.off vertices=9 unreferenced_vertices=1 edges=17 faces=10 boundary_loops=1 components=1 genus=0
EOT
else
  echo "TESSERA_MESHES not set: real-mesh checks skipped"
fi

# A generated Möbius strip is not orientable and has one boundary loop.
check gen-moebius 0 "$bin" generate moebius --resolution 40 -o "$tmp/m.off"
check info-moebius 0 "$bin" info --json "$tmp/m.off"
expect_grep moebius-orientable "$tmp/out" '"orientable":false'
expect_grep moebius-loops "$tmp/out" '"boundary_loops":1,'
expect_grep moebius-genus "$tmp/out" '"genus":null'

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
