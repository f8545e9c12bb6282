#!/usr/bin/env bash
# glTF import by Blender's own importer (issue 17): writes a blend of two shared takes with
# `blend --gltf` (and the same motion as BVH), imports the .glb headless in Blender, and compares
# every bone's head at every frame with gaitspace's forward kinematics of the BVH (world frame:
# Z up, metres, which is Blender's). Prints the largest difference; exit 1 if over 0.5 mm.
# Needs Blender (apt-get install blender: ~300 MB, so not in CI) and the Python module
# (build/python). Usage: scripts/blender_gltf_check.sh [SHARED_DATA]   (about 30 s)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
data=$(realpath "${1:-$root/../shared/data}")
bin=$root/build/bin/gaitspace
command -v blender >/dev/null || { echo "$0: blender is not installed (apt-get install blender)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
b2=$data/bandai-namco-walk
"$bin" fit "$b2"/dataset-2_walk_normal_001.bvh "$b2"/dataset-2_walk_elderly_001.bvh -o "$tmp/set.json" >/dev/null
for out in "--gltf $tmp/blend.glb" "--bvh $tmp/blend.bvh"; do
  # shellcheck disable=SC2086
  "$bin" blend "$tmp/set.json" --weights elderly=1.5 --fps 30 $out >/dev/null
done
PYTHONPATH=$root/build/python /usr/bin/python3 - "$tmp" <<'PY'
import json, sys, gaitspace as gs
m = gs.read_bvh(sys.argv[1] + "/blend.bvh")
json.dump({"names": m.joint_names, "positions": m.world_positions().tolist(), "frame_time": m.frame_time},
          open(sys.argv[1] + "/fk.json", "w"))
PY
cat >"$tmp/import.py" <<'PY'
import json, sys
import bpy
import numpy
# Debian's Blender 3.4 importer still says np.bool, which Debian's numpy 1.24 removed (its mesh
# smoothing step fails): restore the alias it means.
if not hasattr(numpy, "bool"):
    numpy.bool = bool
tmp = sys.argv[sys.argv.index("--") + 1]
fk = json.load(open(tmp + "/fk.json"))
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.context.scene.render.fps = round(1 / fk["frame_time"])  # one Blender frame per clip frame
bpy.ops.import_scene.gltf(filepath=tmp + "/blend.glb")
arm = next(o for o in bpy.context.scene.objects if o.type == "ARMATURE")
action = arm.animation_data.action
first = int(round(action.frame_range[0]))
worst, where = 0.0, ""
for f, pose in enumerate(fk["positions"]):
    bpy.context.scene.frame_set(first + f)
    for name, p in zip(fk["names"], pose):
        head = arm.matrix_world @ arm.pose.bones[name].head
        d = sum((head[i] - p[i]) ** 2 for i in range(3)) ** 0.5
        if d > worst:
            worst, where = d, f"{name} at frame {f}"
print(f"BLENDER_CHECK {len(fk['positions'])} frames x {len(fk['names'])} joints: worst {worst * 1000:.4f} mm ({where})")
PY
line=$(blender -b --factory-startup --python "$tmp/import.py" -- "$tmp" 2>&1 | grep BLENDER_CHECK || true)
[[ -n $line ]] || { echo "$0: Blender did not report (import failed?)" >&2; exit 1; }
echo "blender $(blender --version 2>/dev/null | head -1 | awk '{print $2}'): ${line#BLENDER_CHECK }"
python3 -c "import sys; sys.exit(0 if float('${line}'.split('worst ')[1].split(' mm')[0]) < 0.5 else 1)"
