"""Run by scripts/check_fbx.sh: Kinema's pose of an FBX file (import kinema)
against Blender's own deformed mesh (fbx_from_gltf.py's truth), at every frame
of every take that the file holds. Each Kinema vertex is matched to Blender's
nearest at the take's first frame (the FBX writer and Assimp order vertices
their own ways). Prints one line per take; exits 1 past the bound."""
import sys

import numpy as np

import kinema

BOUND = 1e-5  # of the size (bounding-box diagonal), issue 17's target for Blender's FBX files

truth = np.load(sys.argv[1])
rig = kinema.load(sys.argv[2])
worst_of_all = 0.0
for c, clip in enumerate(rig.clips):
    actions = [k for k in truth.files if not k.endswith("__times") and k in clip.name]
    if not actions:
        print(f"{sys.argv[2]}: take {clip.name} has no Blender action")
        sys.exit(1)
    frames, times = truth[actions[0]], truth[actions[0] + "__times"]
    first = frames[0]
    size = np.linalg.norm(first.max(0) - first.min(0))
    nearest = np.array([((first - v) ** 2).sum(1).argmin() for v in rig.pose(time=0.0, clip=c)])
    errors = [np.linalg.norm(frames[k][nearest] - rig.pose(time=float(t), clip=c), axis=1).max() / size
              for k, t in enumerate(times) if t <= clip.end + 1e-9]
    worst_of_all = max(worst_of_all, max(errors))
    print(f"{sys.argv[2]}: {clip.name}: {len(errors)} frames, median {np.median(errors):.2e}, "
          f"max {max(errors):.2e} of the size")
sys.exit(0 if worst_of_all <= BOUND else 1)
