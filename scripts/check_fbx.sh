#!/usr/bin/env bash
# FBX import held to the authoring tool: Blender (Debian's `blender`, 3.4)
# writes each shared glTF rig as FBX and records its own deformed mesh at
# every frame (scripts/blender/fbx_from_gltf.py); Kinema opens the FBX
# through Assimp and poses it (scripts/blender/fbx_compare.py). Prints one
# line per take and exits 1 when a vertex strays more than 1e-5 of the size.
# Figures: docs/import.md. Blender is heavy, so this is not part of CI.
#
# usage: scripts/check_fbx.sh [OUT_DIR]   (default build/fbx-check, replaced)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build/fbx-check}"
rm -rf "$out" && mkdir -p "$out"
status=0
for rig in Fox/Fox.glb RiggedFigure/RiggedFigure.gltf RiggedSimple/RiggedSimple.gltf SimpleSkin/SimpleSkin.gltf; do
  name="$(basename "${rig%.*}")"
  blender -b --python "$root/scripts/blender/fbx_from_gltf.py" -- "$root/../shared/assets/gltf/$rig" \
    "$out/$name.fbx" "$out/$name.truth.npz" >"$out/$name.blender.log" 2>&1
  PYTHONPATH="$root/build/python" /usr/bin/python3 "$root/scripts/blender/fbx_compare.py" \
    "$out/$name.truth.npz" "$out/$name.fbx" || status=1
done
exit $status
