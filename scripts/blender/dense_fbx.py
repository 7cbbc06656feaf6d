# Run by hand for bench/import_bench.cpp (blender -b --python THIS -- IN.glb OUT.fbx LEVELS):
# the glTF rig with its meshes subdivided LEVELS times (Catmull-Clark, the
# skin weights interpolated by Blender), written as FBX with its actions
# baked: a dense character of the kind artists hand over.
import sys

import numpy

numpy.bool = bool
import bpy

src, out, levels = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
for obj in [o for o in bpy.context.scene.objects if o.type == "MESH"]:
    bpy.context.view_layer.objects.active = obj
    modifier = obj.modifiers.new("subdivide", "SUBSURF")
    modifier.levels = int(levels)
    # Above the armature, so the weights are subdivided with the mesh.
    while obj.modifiers[0].name != "subdivide":
        bpy.ops.object.modifier_move_up(modifier="subdivide")
    bpy.ops.object.modifier_apply(modifier="subdivide")
    print(obj.name, len(obj.data.vertices), "vertices")
bpy.ops.export_scene.fbx(filepath=out, bake_anim=True, bake_anim_simplify_factor=0.0, add_leaf_bones=False)
