#!/usr/bin/env bash
# End-to-end checks of the tessera command line: exit codes, --help, --json keys.
# Usage: run.sh TESSERA   (TESSERA_MESHES=DIR adds the real-mesh checks)
set -uo pipefail
bin=$1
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
for sub in info convert generate scene bench; do check "$sub-help" 0 "$bin" "$sub" --help; done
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

# Scenes (issue 3 "CLI"): summary of a generated-only example scene, a mesh as a one-node scene,
# save → load → save byte-identical, bad .tsc files exit 1 naming the file.
scenes=$(cd "$(dirname "$0")/../../examples/scenes" && pwd)
check scene-instanced 0 "$bin" scene --json "$scenes/instanced.json"
for k in file format nodes by_kind depth meshes materials textures triangles unique_triangles bbox_min bbox_max; do
  expect_grep "scene-key-$k" "$tmp/out" "\"$k\":"
done
expect_grep scene-format-json "$tmp/out" '"format":"json"'
check scene-text 0 "$bin" scene "$scenes/instanced.json"
expect_grep scene-text-triangles "$tmp/out" "triangles .* instanced, .* unique"
check scene-mesh 0 "$bin" scene --json "$tmp/cube.off"
expect_grep scene-mesh-nodes "$tmp/out" '"nodes":2,'
expect_grep scene-mesh-geometry "$tmp/out" '"geometry":1,'
expect_grep scene-mesh-triangles "$tmp/out" '"triangles":12,'
check scene-save 0 "$bin" scene "$scenes/instanced.json" --save "$tmp/a.tsc"
check scene-load-save 0 "$bin" scene "$tmp/a.tsc" --save "$tmp/b.tsc"
check scene-roundtrip-cmp 0 cmp "$tmp/a.tsc" "$tmp/b.tsc"
check scene-tsc-json 0 "$bin" scene --json "$tmp/b.tsc"
expect_grep scene-format-tsc "$tmp/out" '"format":"tsc"'
head -c 40 "$tmp/a.tsc" >"$tmp/trunc.tsc"
check scene-truncated-tsc 1 "$bin" scene "$tmp/trunc.tsc"
expect_grep scene-truncated-named "$tmp/err" "trunc.tsc"
cp "$tmp/a.tsc" "$tmp/flip.tsc"
printf '\xff\xff\xff\xff' | dd of="$tmp/flip.tsc" bs=1 seek=$(($(wc -c <"$tmp/a.tsc") - 8)) conv=notrunc 2>/dev/null
check scene-corrupt-tsc 1 "$bin" scene "$tmp/flip.tsc"
expect_grep scene-corrupt-named "$tmp/err" "flip.tsc"
check scene-missing 1 "$bin" scene "$tmp/none.tsc"
check scene-no-file 2 "$bin" scene

# A glTF node hierarchy (parent → two instances of one triangle) and a glTF with a cycle.
cat >"$tmp/t.gltf" <<'EOT'
{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"name":"parent","translation":[1,0,0],"children":[1,2]},{"name":"a","mesh":0},{"name":"b","mesh":0,"scale":[2,2,2]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA="}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]}
EOT
check scene-gltf 0 "$bin" scene --json "$tmp/t.gltf"
expect_grep scene-gltf-instances "$tmp/out" '"triangles":2,"unique_triangles":1,'
sed 's/"scale":\[2,2,2\]}/"scale":[2,2,2],"children":[0]}/' "$tmp/t.gltf" >"$tmp/cycle.gltf"
check scene-gltf-cycle 1 "$bin" scene "$tmp/cycle.gltf"
expect_grep scene-gltf-cycle-why "$tmp/err" "cycle"

# Scene-graph benchmark: the four keys of issue 3, and usage errors.
check bench-sg-help 0 "$bin" bench scene-graph --help
check bench-sg 0 "$bin" bench scene-graph --leaves 2000 --json
for k in build_ms update_ms cull_ms visible_leaves; do expect_grep "bench-key-$k" "$tmp/out" "\"$k\":"; done
check bench-no-sub 2 "$bin" bench
check bench-bad-dirty 2 "$bin" bench scene-graph --dirty 2

# Further checks, one file per command family (tests/cli/checks/*.sh), sharing check/expect_grep.
for f in "$(dirname "$0")"/checks/*.sh; do
  [[ -e $f ]] && source "$f"
done

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
