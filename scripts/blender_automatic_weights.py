# Blender 3.4's "With Automatic Weights" (bone heat) on a course rig, written as a .dmat
# for comparison with kinema bind (tests/engine/bone_heat_test.cpp, docs/rigging.md).
# usage: blender -b --factory-startup --python scripts/blender_automatic_weights.py -- RIG.json OUT.dmat
# The rig's PLY must be binary little endian, as the course rigs' and kinema bind's are.
import bpy, sys, os, json, struct, time, math
from mathutils import Vector, Matrix

argv = sys.argv[sys.argv.index("--") + 1:]
rig_path, out_path = argv[0], argv[1]
rig = json.load(open(rig_path))
base = os.path.dirname(os.path.abspath(rig_path))
ply_path = os.path.join(base, rig["model"]["file"])

# ---------- PLY reader (binary_little_endian, general header) ----------
TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
         "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I",
         "float": "f", "float32": "f", "double": "d", "float64": "d"}

def read_ply(path):
    data = open(path, "rb").read()
    end = data.index(b"end_header")
    end = data.index(b"\n", end) + 1
    header = data[:end].decode("ascii").splitlines()
    assert header[0].strip() == "ply"
    elements = []
    for line in header[1:]:
        t = line.split()
        if not t or t[0] in ("comment", "obj_info", "end_header"):
            continue
        if t[0] == "format":
            assert t[1] == "binary_little_endian", t[1]
        elif t[0] == "element":
            elements.append((t[1], int(t[2]), []))
        elif t[0] == "property":
            if t[1] == "list":
                elements[-1][2].append((t[4], "list", TYPES[t[2]], TYPES[t[3]]))
            else:
                elements[-1][2].append((t[2], "scalar", TYPES[t[1]], None))
    off = end
    out = {}
    for name, count, props in elements:
        rows = []
        if all(p[1] == "scalar" for p in props):
            fmt = "<" + "".join(p[2] for p in props)
            sz = struct.calcsize(fmt)
            for r in struct.iter_unpack(fmt, data[off:off + sz * count]):
                rows.append(dict(zip([p[0] for p in props], r)))
            off += sz * count
        else:
            for _ in range(count):
                row = {}
                for pname, kind, t1, t2 in props:
                    if kind == "scalar":
                        (v,) = struct.unpack_from("<" + t1, data, off); off += struct.calcsize(t1)
                    else:
                        (n,) = struct.unpack_from("<" + t1, data, off); off += struct.calcsize(t1)
                        v = struct.unpack_from("<%d%s" % (n, t2), data, off); off += n * struct.calcsize(t2)
                    row[pname] = v
                rows.append(row)
        out[name] = rows
    assert off == len(data), (off, len(data))
    return header, out

header, ply = read_ply(ply_path)
verts = [(v["x"], v["y"], v["z"]) for v in ply["vertex"]]
faces = [list(f.get("vertex_indices", f.get("vertex_index"))) for f in ply.get("face", [])]
print("PLY header:", " | ".join(header))
print("PLY: %d vertices, %d faces" % (len(verts), len(faces)))

# ---------- clean scene ----------
if bpy.context.object and bpy.context.object.mode != 'OBJECT':
    bpy.ops.object.mode_set(mode='OBJECT')
for ob in list(bpy.data.objects):
    bpy.data.objects.remove(ob, do_unlink=True)

# ---------- mesh ----------
me = bpy.data.meshes.new("mesh")
me.from_pydata(verts, [], faces)
me.update()
mesh_ob = bpy.data.objects.new("mesh", me)
bpy.context.scene.collection.objects.link(mesh_ob)
assert len(me.vertices) == len(verts), (len(me.vertices), len(verts))
assert len(me.polygons) == len(faces), (len(me.polygons), len(faces))
# vertex order check
for i in (0, len(verts) // 2, len(verts) - 1):
    assert (me.vertices[i].co - Vector(verts[i])).length < 1e-5

xs, ys, zs = zip(*verts)
diag = math.sqrt((max(xs) - min(xs)) ** 2 + (max(ys) - min(ys)) ** 2 + (max(zs) - min(zs)) ** 2)
print("bbox diagonal:", diag)

# ---------- armature ----------
arm = bpy.data.armatures.new("armature")
arm_ob = bpy.data.objects.new("armature", arm)
bpy.context.scene.collection.objects.link(arm_ob)
bpy.context.view_layer.objects.active = arm_ob
bpy.ops.object.mode_set(mode='EDIT')
bones = rig["bones"]
ebones = []
name_to_wid = {}
for i, b in enumerate(bones):
    T = Matrix(b["rest_T"])
    xaxis = T.to_3x3() @ Vector((1, 0, 0))
    zaxis = T.to_3x3() @ Vector((0, 0, 1))
    head = (T @ Vector((0, 0, 0, 1))).xyz
    L = b["length"]
    if L > 0:
        tail = (T @ Vector((L, 0, 0, 1))).xyz
    else:
        tail = head + 1e-4 * diag * xaxis.normalized()
    name = "bone%d" % i
    eb = arm.edit_bones.new(name)
    eb.head = head
    eb.tail = tail
    # Blender bone Y = canonical x (along bone); align Blender Z with canonical z
    eb.align_roll(zaxis)
    eb.use_connect = False
    eb.use_deform = b["weight_id"] >= 0
    ebones.append(eb)
    name_to_wid[name] = b["weight_id"]
for i, b in enumerate(bones):
    if b["parent_id"] >= 0:
        ebones[i].parent = ebones[b["parent_id"]]
bpy.ops.object.mode_set(mode='OBJECT')
assert len(arm.bones) == len(bones), (len(arm.bones), len(bones))
for i, b in enumerate(bones):
    bb = arm.bones["bone%d" % i]
    print("bone%d head=%s tail=%s len=%.6g deform=%s wid=%d" % (
        i, tuple(round(c, 6) for c in bb.head_local), tuple(round(c, 6) for c in bb.tail_local),
        bb.length, bb.use_deform, b["weight_id"]))

# ---------- bind ----------
bpy.ops.object.select_all(action='DESELECT')
mesh_ob.select_set(True)
arm_ob.select_set(True)
bpy.context.view_layer.objects.active = arm_ob
t0 = time.perf_counter()
res = bpy.ops.object.parent_set(type='ARMATURE_AUTO')
t1 = time.perf_counter()
secs = t1 - t0
print("parent_set result:", res)
print("PARENT_SET_SECONDS %.6f" % secs)

# ---------- read weights ----------
ncols = max(b["weight_id"] for b in bones) + 1
n = len(me.vertices)
gi_to_col = {}
for vg in mesh_ob.vertex_groups:
    wid = name_to_wid.get(vg.name, -1)
    print("vertex group", vg.name, "-> column", wid)
    if wid >= 0:
        gi_to_col[vg.index] = wid
W = [[0.0] * ncols for _ in range(n)]
nozero = 0
for v in me.vertices:
    row = W[v.index]
    for g in v.groups:
        c = gi_to_col.get(g.group)
        if c is not None:
            row[c] += g.weight
    s = sum(row)
    if s > 0:
        W[v.index] = [x / s for x in row]
    else:
        nozero += 1
print("VERTICES_WITHOUT_WEIGHT %d of %d" % (nozero, n))

with open(out_path, "w") as f:
    f.write("%d %d\n" % (ncols, n))
    for c in range(ncols):
        for r in range(n):
            f.write("%.17g\n" % W[r][c])
print("wrote", out_path)
