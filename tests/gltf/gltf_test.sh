#!/usr/bin/env bash
# glTF 2.0 output checked by the Khronos validator (issue 17, ctest gltf.validator): a blend
# written by `blend --gltf` and the plausible blends of a small sweep written by `export
# --format gltf` (one file, an animation per blend) must have no validator errors; the export's
# selection.json names each blend's animation. (Blender's import: scripts/blender_gltf_check.sh.)
# Usage: gltf_test.sh GAITSPACE_BIN NODE_MODULES_DIR SHARED_DATA
set -euo pipefail
bin=$(realpath "$1") modules=$2 data=$(realpath "$3")
here=$(dirname "$(realpath "$0")")
[[ -d $modules/gltf-validator ]] || {
  echo "gltf: FAIL: $modules/gltf-validator is missing (scripts/setup.sh installs it: npm ci --prefix tests/gltf)" >&2
  exit 1
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
b2=$data/bandai-namco-walk
"$bin" fit "$b2"/dataset-2_walk_normal_001.bvh "$b2"/dataset-2_walk_elderly_001.bvh -o "$tmp/set.json" >/dev/null
"$bin" blend "$tmp/set.json" --weights normal=0.5,elderly=0.5 --gltf "$tmp/blend.glb" >/dev/null
node "$here/validate.mjs" "$modules" "$tmp/blend.glb"
"$bin" sweep "$tmp/set.json" --line normal:elderly --range 0:1 --step 0.5 --cycles 2 --controller none \
  -o "$tmp/line.csv" --quiet || true  # some points may be implausible: export takes the others
"$bin" export "$tmp/line.csv" --plausible --set "$tmp/set.json" -o "$tmp/export" --format gltf --cycles 2 >/dev/null
node "$here/validate.mjs" "$modules" "$tmp/export/blends.glb"
python3 - "$tmp/export" <<'PY'
import json, struct, sys
d = sys.argv[1]
sel = json.load(open(d + "/selection.json"))
with open(d + "/blends.glb", "rb") as f:
    glb = f.read()
n = struct.unpack_from("<I", glb, 12)[0]
doc = json.loads(glb[20:20 + n])
names = [a["name"] for a in doc["animations"]]
want = [b["animation"] for b in sel["blends"]]
assert sel["gltf"] == "blends.glb" and names == want and len(names) == sel["exported"] > 0, (names, want)
print(f"gltf: export holds {len(names)} animations, as selection.json names them")
PY
