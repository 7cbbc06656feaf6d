# Runs inside Blender (`blender -b --factory-startup --python evaluate.py --
# PLAN.json RESULTS.json`), called by scripts/check_blender.sh.
#
# For every file of the plan: import it with Blender's own glTF add-on, make
# each of its animations the armature's (and the shape keys') action in turn, evaluate the deformed
# meshes (the depsgraph's evaluated objects, world matrix applied) at the
# planned times, and compare them with Kinema's poses of the same times as
# point sets: for every Blender vertex the distance to the nearest Kinema
# vertex and for every Kinema vertex the distance to the nearest Blender
# vertex, since the importer may reorder and split vertices. Distances are in
# units of the model's size (the bounding box diagonal of the bind mesh).
# RESULTS.json gets, per file, clip, time and reference, the largest and the
# median distance; scripts/blender/report.py judges them.
import json
import math
import os
import struct
import sys
import traceback

import numpy

# Debian 12's numpy 1.24 removed the alias numpy.bool, which Blender 3.4's
# glTF add-on still uses; set it before the add-on is imported.
numpy.bool = bool

import bpy  # noqa: E402
from mathutils.kdtree import KDTree  # noqa: E402


def gltf_from_blender(v):
    # The importer turns glTF's Y-up into Blender's Z-up, (x, y, z) -> (x, -z, y);
    # Kinema's OBJ is in glTF's frame, so turn Blender's points back.
    return (v[0], v[2], -v[1])


def read_obj(path):
    points = []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                _, x, y, z = line.split()[:4]
                points.append((float(x), float(y), float(z)))
    if not points:
        raise RuntimeError(path + ": no vertices")
    return points


def kd_tree(points):
    tree = KDTree(len(points))
    for i, p in enumerate(points):
        tree.insert(p, i)
    tree.balance()
    return tree


def deviations(a, b):
    # Both directions of nearest-neighbour distance, so that a vertex of
    # either set with no partner nearby counts.
    tree_a, tree_b = kd_tree(a), kd_tree(b)
    d = [tree_b.find(p)[2] for p in a] + [tree_a.find(p)[2] for p in b]
    return numpy.asarray(d)


def mesh_objects():
    meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    if not meshes:
        raise RuntimeError("the import made no mesh object")
    return meshes


def armatures():
    return [o for o in bpy.context.scene.objects if o.type == "ARMATURE"]


def world_points(objects, depsgraph):
    points = []
    for o in objects:
        evaluated = o.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        m = evaluated.matrix_world
        points.extend(gltf_from_blender(m @ v.co) for v in mesh.vertices)
        evaluated.to_mesh_clear()
    return points


def bind_size(objects):
    # The bind mesh: each mesh's own vertices, not deformed, in world space.
    points = numpy.asarray([gltf_from_blender(o.matrix_world @ v.co) for o in objects for v in o.data.vertices])
    return float(numpy.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def set_time(scene, seconds):
    frame = seconds * scene.render.fps / scene.render.fps_base
    whole = math.floor(frame)
    scene.frame_set(int(whole), subframe=frame - whole)


def without_animations(glb, path):
    # A copy of the GLB with its animations left out: the same nodes, skins
    # and meshes, so the same armature.
    with open(glb, "rb") as f:
        data = f.read()
    json_length = struct.unpack_from("<I", data, 12)[0]
    document = json.loads(data[20:20 + json_length])
    document.pop("animations", None)
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    rest = data[20 + json_length:]
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(text) + len(rest)))
        f.write(struct.pack("<I4s", len(text), b"JSON") + text + rest)


def node_poses(glb, work_dir, fps):
    # Each pose bone's values for its node's own transform, which is where
    # glTF leaves a node that an animation does not drive. The add-on sets
    # them on import, but then plays the first animation, which overwrites
    # them; so they are read from an import of the file without animations.
    still = os.path.join(work_dir, "still.glb")
    without_animations(glb, still)
    reset_scene(fps)
    bpy.ops.import_scene.gltf(filepath=still)
    bones = {b.name: (b.location.copy(), b.rotation_quaternion.copy(), b.scale.copy())
             for o in armatures() for b in o.pose.bones}
    # Shape key values the file sets without animation (its default morph weights).
    shapes = {(o.data.name, k.name): k.value for o in mesh_objects() if o.data.shape_keys
              for k in o.data.shape_keys.key_blocks}
    return bones, shapes


def reset_scene(fps):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.scene.render.fps = fps
    bpy.context.scene.render.fps_base = 1.0


def play_track(data, track_name):
    # The add-on stashes each animation's action on every object (and shape
    # key set) it drives, in a muted NLA track named after the animation. Play
    # that action directly (the strip would offset it to the scene's first
    # frame), and nothing else: every track stays muted.
    tracks = [t for t in data.nla_tracks if t.name == track_name] if data else []
    for track in (data.nla_tracks if data else []):
        track.mute = True
    if data:
        data.action = tracks[0].strips[0].action if tracks else None
    return len(tracks)


def play(armature_objects, track_name, rest):
    bones, shapes = rest
    played = 0
    for o in armature_objects:
        played += play_track(o.animation_data, track_name)
        # A bone that this animation leaves alone stays at its node's own
        # transform in glTF; Blender would keep whatever the previous action
        # left on it.
        for bone in o.pose.bones:
            bone.location, bone.rotation_quaternion, bone.scale = bones[bone.name]
    # Morph weights: the animation's weights channel, else the file's defaults.
    for o in mesh_objects():
        if not o.data.shape_keys:
            continue
        for k in o.data.shape_keys.key_blocks:
            k.value = shapes[(o.data.name, k.name)]
        play_track(o.data.shape_keys.animation_data, track_name)
    if played == 0:
        raise RuntimeError('no armature has an NLA track "%s"' % track_name)


def measure(entry, work_dir, fps):
    rest = node_poses(entry["glb"], work_dir, fps)
    reset_scene(fps)
    scene = bpy.context.scene
    bpy.ops.import_scene.gltf(filepath=entry["glb"])
    meshes = mesh_objects()
    rigs = armatures()
    size = bind_size(meshes)
    result = {"name": entry["name"], "size": size, "blender_vertices": sum(len(o.data.vertices) for o in meshes), "clips": []}
    for clip in entry["clips"]:
        if clip["animation"] is not None:
            play(rigs, clip["animation"], rest)
        times = []
        for sample in clip["times"]:
            set_time(scene, sample["t"])
            blender = world_points(meshes, bpy.context.evaluated_depsgraph_get())
            row = {"t": sample["t"]}
            for reference in ("export", "source"):
                d = deviations(blender, read_obj(sample[reference])) / size
                row[reference] = {"max": float(d.max()), "median": float(numpy.median(d))}
            times.append(row)
        result["clips"].append({"index": clip["index"], "name": clip["name"], "times": times})
    return result


def main():
    plan_path, results_path = sys.argv[sys.argv.index("--") + 1:]
    with open(plan_path) as f:
        plan = json.load(f)
    work_dir = os.path.dirname(os.path.abspath(results_path))
    results = {"blender": bpy.app.version_string, "files": [measure(entry, work_dir, plan["fps"]) for entry in plan["files"]]}
    with open(results_path, "w") as f:
        json.dump(results, f, indent=1)


try:
    main()
except Exception:  # Blender exits 0 after a failed script unless told otherwise
    traceback.print_exc()
    sys.exit(1)
