# Run by scripts/check_fbx.sh inside Blender (blender -b --python THIS -- IN OUT.fbx TRUTH.npz):
# imports a glTF rig, writes it as FBX with every action baked (no
# simplification, no leaf bones), and saves Blender's own deformed mesh at
# every frame of every action, in the FBX file's space (Y up: Blender's
# (x, y, z) is (x, z, -y) there; metres), as the truth the import is held to.
import sys

import numpy

numpy.bool = bool  # Blender 3.4's glTF add-on still uses it
import bpy

src, fbx, truth = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
bpy.ops.export_scene.fbx(filepath=fbx, bake_anim=True, bake_anim_simplify_factor=0.0, add_leaf_bones=False)
scene = bpy.context.scene
fps = scene.render.fps / scene.render.fps_base
armature = [o for o in scene.objects if o.type == "ARMATURE"][0]
meshes = [o for o in scene.objects if o.type == "MESH"]
frames_of = {}
for action in bpy.data.actions:
    armature.animation_data.action = action
    start, end = [int(round(x)) for x in action.frame_range]
    frames = []
    for frame in range(start, end + 1):
        scene.frame_set(frame)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        vertices = []
        for mesh in meshes:
            evaluated = mesh.evaluated_get(depsgraph)
            data = evaluated.to_mesh()
            for v in data.vertices:
                w = evaluated.matrix_world @ v.co
                vertices.append((w.x, w.z, -w.y))
            evaluated.to_mesh_clear()
        frames.append(vertices)
    frames_of[action.name] = numpy.array(frames)
    frames_of[action.name + "__times"] = numpy.array([(f - start) / fps for f in range(start, end + 1)])
numpy.savez(truth, **frames_of)
