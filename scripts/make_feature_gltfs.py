#!/usr/bin/env python3
"""Writes small glTF 2.0 files, one per feature that `kinema export` must keep.

Each file is a valid glTF (Khronos validator: no errors, no warnings) that
Kinema loads: at least one mesh node with triangles, and in most a skinned
ribbon (6 vertices, 3 joints Root/Mid/Tip with inverse bind matrices) with a
clip "Bend" that rotates Mid. On top of that each file holds one kind of
feature, which scripts/gltf_round_trip.py checks survives an export:

    attributes.gltf  COLOR_0 (float VEC4), COLOR_1 (normalized unsigned byte VEC3,
                     byteStride 4), TANGENT, TEXCOORD_0/1, _TEMPERATURE, unsigned short indices
    attributes.glb   the same as binary glTF (BIN chunk)
    materials.gltf   two materials on two primitives: every texture slot, factors, MASK,
                     doubleSided, KHR_texture_transform, KHR_materials_emissive_strength,
                     KHR_materials_clearcoat; two samplers; one PNG in a bufferView, one
                     as a data: URI
    cameras.gltf     perspective + orthographic cameras, KHR_lights_punctual point + spot
                     lights, a clip that also moves a camera node
    hierarchy.gltf   "Armature" empty above the root joint, "Props" group with rigid meshes
                     (one unnamed, one with a matrix), two scenes, extras on the root, a
                     scene, nodes, a mesh and a material, asset.copyright
    morph.gltf       two morph targets (POSITION, NORMAL, TANGENT deltas), the second
                     stored sparsely (or all zeros) without bufferViews, targetNames, mesh and node
                     weights, a LINEAR weights channel
    external.gltf    buffer in external.bin, image in external.png (same folder)
    shared.gltf      two primitives sharing POSITION/NORMAL/JOINTS/WEIGHTS accessors,
                     two nodes using one mesh

The output is deterministic (same bytes on every run).

usage: scripts/make_feature_gltfs.py OUTDIR
"""
import base64
import json
import math
import os
import struct
import sys
import zlib

FLOAT, UBYTE, USHORT = 5126, 5121, 5123
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
CODES = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def f32(x):
    """x rounded to single precision, as the file stores it (bounds must match exactly)."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def png(width, height, pixel):
    """A valid RGB PNG whose colour at (x, y) is pixel(x, y)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    rows = b"".join(b"\0" + bytes(c for x in range(width) for c in pixel(x, y)) for y in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows, 9))
            + chunk(b"IEND", b""))


class Gltf:
    """A glTF document being built: JSON plus one binary buffer."""

    def __init__(self):
        self.j = {"asset": {"version": "2.0", "generator": "Kinema scripts/make_feature_gltfs.py"}}
        self.bin = bytearray()

    def add(self, kind, item):
        self.j.setdefault(kind, []).append(item)
        return len(self.j[kind]) - 1

    def view(self, data, target=None, stride=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride:
            view["byteStride"] = stride
        if target:
            view["target"] = target
        self.bin += data
        return self.add("bufferViews", view)

    @staticmethod
    def pack(values, component, width, stride=None):
        code = "<" + CODES[component] * width
        size = struct.calcsize(code)
        out = bytearray()
        for i in range(0, len(values), width):
            out += struct.pack(code, *values[i:i + width])
            # Vertex elements must start on 4-byte boundaries, so small ones get padding.
            if stride:
                out += b"\0" * (stride - size)
        return bytes(out)

    def accessor(self, values, kind, component=FLOAT, target=None, normalized=False, bounds=False,
                 stride=None):
        width = WIDTHS[kind]
        view = self.view(self.pack(values, component, width, stride), target, stride)
        accessor = {"bufferView": view, "componentType": component, "type": kind,
                    "count": len(values) // width}
        if normalized:
            accessor["normalized"] = True
        if bounds:
            self.bound(accessor, values, width)
        return self.add("accessors", accessor)

    @staticmethod
    def bound(accessor, values, width):
        columns = [[f32(v) for v in values[c::width]] for c in range(width)]
        accessor["min"] = [min(c) for c in columns]
        accessor["max"] = [max(c) for c in columns]

    def sparse(self, count, kind, changes, bounds=False):
        """A float accessor of count zero elements with changes {index: element} and no bufferView."""
        width = WIDTHS[kind]
        indices = sorted(changes)
        values = [v for i in indices for v in changes[i]]
        accessor = {"componentType": FLOAT, "type": kind, "count": count, "sparse": {
            "count": len(indices),
            "indices": {"bufferView": self.view(self.pack(indices, USHORT, 1)), "componentType": USHORT},
            "values": {"bufferView": self.view(self.pack(values, FLOAT, width))}}}
        if bounds:
            full = [0.0] * (count * width)
            for i in indices:
                full[i * width:(i + 1) * width] = changes[i]
            self.bound(accessor, full, width)
        return self.add("accessors", accessor)

    def zeros(self, count, kind):
        """An accessor without bufferView: every element is zero."""
        return self.add("accessors", {"componentType": FLOAT, "type": kind, "count": count})

    def use(self, *extensions, required=()):
        used = self.j.setdefault("extensionsUsed", [])
        used += [e for e in extensions + tuple(required) if e not in used]
        if required:
            self.j.setdefault("extensionsRequired", []).extend(required)

    def json_bytes(self):
        return json.dumps(self.j, indent=1).encode("utf-8")

    def write_gltf(self, path, external_bin=None):
        buffer = {"byteLength": len(self.bin)}
        if external_bin:
            with open(os.path.join(os.path.dirname(path), external_bin), "wb") as f:
                f.write(self.bin)
            buffer["uri"] = external_bin
        else:
            buffer["uri"] = "data:application/octet-stream;base64," + base64.b64encode(self.bin).decode()
        self.j["buffers"] = [buffer]
        with open(path, "wb") as f:
            f.write(self.json_bytes())

    def write_glb(self, path):
        self.j["buffers"] = [{"byteLength": len(self.bin)}]
        text = self.json_bytes()
        text += b" " * (-len(text) % 4)
        data = bytes(self.bin) + b"\0" * (-len(self.bin) % 4)
        total = 12 + 8 + len(text) + 8 + len(data)
        with open(path, "wb") as f:
            f.write(struct.pack("<III", 0x46546C67, 2, total))
            f.write(struct.pack("<II", len(text), 0x4E4F534A) + text)
            f.write(struct.pack("<II", len(data), 0x004E4942) + data)


# The ribbon: a 0.4 x 2 strip in the xy plane, rows at y = 0, 1, 2, facing +z.
RIBBON_TRIANGLES = [0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4]
RIBBON_JOINTS = [0, 0, 0, 0] * 2 + [0, 1, 0, 0] * 2 + [1, 2, 0, 0] * 2
RIBBON_WEIGHTS = [1, 0, 0, 0] * 2 + [0.5, 0.5, 0, 0] * 2 + [0.25, 0.75, 0, 0] * 2


def ribbon_positions(dx=0.0):
    return [v for r in range(3) for c in range(2) for v in (dx - 0.2 + 0.4 * c, float(r), 0.0)]


def ribbon(g, dx=0.0, skinned=True, extra=None):
    """A primitive of the ribbon: POSITION, NORMAL, indices (+ JOINTS_0/WEIGHTS_0, + extra attributes)."""
    attributes = {
        "POSITION": g.accessor(ribbon_positions(dx), "VEC3", target=ARRAY_BUFFER, bounds=True),
        "NORMAL": g.accessor([0.0, 0.0, 1.0] * 6, "VEC3", target=ARRAY_BUFFER),
    }
    if skinned:
        attributes["JOINTS_0"] = g.accessor(RIBBON_JOINTS, "VEC4", UBYTE, ARRAY_BUFFER)
        attributes["WEIGHTS_0"] = g.accessor([float(w) for w in RIBBON_WEIGHTS], "VEC4", target=ARRAY_BUFFER)
    attributes.update(extra or {})
    return {"attributes": attributes,
            "indices": g.accessor(RIBBON_TRIANGLES, "SCALAR", USHORT, ELEMENT_ARRAY_BUFFER), "mode": 4}


def texcoords(g, flip=False):
    uv = [v for r in range(3) for c in range(2) for v in (float(c), 1.0 - r / 2.0)]
    if flip:
        uv = [1.0 - v for v in uv]
    return g.accessor(uv, "VEC2", target=ARRAY_BUFFER)


def skeleton(g, parent=None, offset=0.0):
    """Root/Mid/Tip joints one unit apart (under parent, which sits offset above the origin) and their skin."""
    tip = g.add("nodes", {"name": "Tip", "translation": [0.0, 1.0, 0.0]})
    mid = g.add("nodes", {"name": "Mid", "translation": [0.0, 1.0, 0.0], "children": [tip]})
    root = g.add("nodes", {"name": "Root", "children": [mid]})
    if parent is not None:
        g.j["nodes"][parent].setdefault("children", []).append(root)
    # Inverse bind matrices undo each joint's rest position (column-major translations).
    ibm = []
    for height in (offset, offset + 1.0, offset + 2.0):
        ibm += [1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, -height, 0, 1.0]
    skin = g.add("skins", {"name": "RibbonSkin", "joints": [root, mid, tip],
                           "inverseBindMatrices": g.accessor(ibm, "MAT4")})
    return {"root": root, "mid": mid, "tip": tip, "skin": skin}


def bend(g, joints, channels=()):
    """Clip "Bend": Mid tilts 30 degrees about z and back; channels adds (node, path, values) channels."""
    times = g.accessor([0.0, 0.5, 1.0], "SCALAR", bounds=True)
    s, c = math.sin(math.radians(15)), math.cos(math.radians(15))
    rotation = g.accessor([0, 0, 0, 1.0, 0, 0, s, c, 0, 0, 0, 1.0], "VEC4")
    samplers = [{"input": times, "output": rotation, "interpolation": "LINEAR"}]
    targets = [{"node": joints["mid"], "path": "rotation"}]
    for node, path, values, kind in channels:
        samplers.append({"input": times, "output": g.accessor(values, kind), "interpolation": "LINEAR"})
        targets.append({"node": node, "path": path})
    g.add("animations", {"name": "Bend", "samplers": samplers,
                         "channels": [{"sampler": i, "target": t} for i, t in enumerate(targets)]})


def skinned_scene(g, mesh, name="Body", extra_roots=()):
    """A skinned mesh node, the skeleton, a scene with both, and the Bend clip."""
    joints = skeleton(g)
    body = g.add("nodes", {"name": name, "mesh": mesh, "skin": joints["skin"]})
    g.j["scenes"] = [{"nodes": [body, joints["root"], *extra_roots]}]
    g.j["scene"] = 0
    return body, joints


def attributes_file():
    g = Gltf()
    tangents = g.accessor([1.0, 0.0, 0.0, 1.0] * 6, "VEC4", target=ARRAY_BUFFER)
    colors = [v for i in range(6) for v in (i / 5.0, 1.0 - i / 5.0, 0.5, 1.0 - i / 10.0)]
    color0 = g.accessor(colors, "VEC4", target=ARRAY_BUFFER)
    color1 = g.accessor([v for i in range(6) for v in (40 * i, 255 - 40 * i, 128)], "VEC3", UBYTE,
                        ARRAY_BUFFER, normalized=True, stride=4)
    temperature = g.accessor([20.0 + 1.5 * i for i in range(6)], "SCALAR", target=ARRAY_BUFFER)
    primitive = ribbon(g, extra={"TANGENT": tangents, "TEXCOORD_0": texcoords(g),
                                 "TEXCOORD_1": texcoords(g, flip=True), "COLOR_0": color0,
                                 "COLOR_1": color1, "_TEMPERATURE": temperature})
    mesh = g.add("meshes", {"name": "Ribbon", "primitives": [primitive]})
    _, joints = skinned_scene(g, mesh)
    bend(g, joints)
    return g


def checker(a, b):
    return lambda x, y: a if (x + y) % 2 == 0 else b


def materials_file():
    g = Gltf()
    tangents = g.accessor([1.0, 0.0, 0.0, 1.0] * 6, "VEC4", target=ARRAY_BUFFER)
    painted = ribbon(g, extra={"TANGENT": tangents, "TEXCOORD_0": texcoords(g),
                               "TEXCOORD_1": texcoords(g, flip=True)})
    painted["material"] = 0
    plain = ribbon(g, dx=0.6)
    plain["material"] = 1
    mesh = g.add("meshes", {"name": "Panels", "primitives": [painted, plain]})

    bricks = png(4, 4, checker((200, 60, 40), (240, 220, 200)))
    g.add("images", {"name": "bricks", "mimeType": "image/png", "bufferView": g.view(bricks)})
    bumps = png(2, 2, lambda x, y: (128 + 60 * x, 128 + 60 * y, 255))
    g.add("images", {"name": "bumps", "uri": "data:image/png;base64," + base64.b64encode(bumps).decode()})
    g.add("samplers", {"name": "repeat", "magFilter": 9729, "minFilter": 9987, "wrapS": 33648})
    g.add("samplers", {"name": "clamp", "magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071})
    g.add("textures", {"name": "bricks", "source": 0, "sampler": 0})
    g.add("textures", {"name": "bumps", "source": 1, "sampler": 1})
    g.add("textures", {"name": "bricks clamped", "source": 0, "sampler": 1})
    g.add("materials", {
        "name": "Painted",
        "pbrMetallicRoughness": {
            "baseColorFactor": [1.0, 0.8, 0.6, 1.0],
            "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {
                "offset": [0.25, 0.0], "rotation": 0.5, "scale": [2.0, 2.0]}}},
            "metallicFactor": 0.3, "roughnessFactor": 0.7,
            "metallicRoughnessTexture": {"index": 2, "texCoord": 1}},
        "normalTexture": {"index": 1, "scale": 0.8},
        "occlusionTexture": {"index": 2, "strength": 0.6, "texCoord": 1},
        "emissiveTexture": {"index": 0},
        "emissiveFactor": [1.0, 0.5, 0.2],
        "doubleSided": True,
        "alphaMode": "MASK", "alphaCutoff": 0.3,
        "extensions": {
            "KHR_materials_emissive_strength": {"emissiveStrength": 3.0},
            "KHR_materials_clearcoat": {"clearcoatFactor": 0.5, "clearcoatRoughnessFactor": 0.2,
                                        "clearcoatTexture": {"index": 1}}}})
    g.add("materials", {"name": "Plain", "pbrMetallicRoughness": {
        "baseColorFactor": [0.2, 0.4, 0.9, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.4}})
    g.use("KHR_materials_emissive_strength", "KHR_materials_clearcoat", required=("KHR_texture_transform",))
    _, joints = skinned_scene(g, mesh)
    bend(g, joints)
    return g


def cameras_file():
    g = Gltf()
    mesh = g.add("meshes", {"name": "Ribbon", "primitives": [ribbon(g)]})
    g.add("cameras", {"name": "Front", "type": "perspective", "perspective": {
        "yfov": 0.8, "znear": 0.1, "zfar": 100.0, "aspectRatio": 1.5}})
    g.add("cameras", {"name": "Top", "type": "orthographic", "orthographic": {
        "xmag": 2.0, "ymag": 1.5, "znear": 0.01, "zfar": 50.0}})
    down = [-math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4)]
    front = g.add("nodes", {"name": "FrontCamera", "camera": 0, "translation": [0.0, 1.0, 5.0]})
    top = g.add("nodes", {"name": "TopCamera", "camera": 1, "translation": [0.0, 6.0, 0.0], "rotation": down})
    g.j["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"name": "Bulb", "type": "point", "color": [1.0, 0.9, 0.7], "intensity": 20.0, "range": 10.0},
        {"name": "Beam", "type": "spot", "intensity": 50.0,
         "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}}]}}
    lamp = g.add("nodes", {"name": "Lamp", "translation": [1.0, 2.5, 1.0],
                           "extensions": {"KHR_lights_punctual": {"light": 0}}})
    spot = g.add("nodes", {"name": "Spot", "translation": [0.0, 4.0, 2.0], "rotation": down,
                           "extensions": {"KHR_lights_punctual": {"light": 1}}})
    g.use("KHR_lights_punctual")
    _, joints = skinned_scene(g, mesh, extra_roots=(front, top, lamp, spot))
    dolly = [0.0, 1.0, 5.0, 0.5, 1.2, 4.0, 0.0, 1.0, 5.0]
    bend(g, joints, channels=[(front, "translation", dolly, "VEC3")])
    return g


def hierarchy_file():
    g = Gltf()
    g.add("materials", {"name": "Skin", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.7, 0.6, 1.0]},
                        "extras": {"shader": "toon", "kinema": {"ignored": True}}})
    body_primitive = ribbon(g)
    body_primitive["material"] = 0
    body_mesh = g.add("meshes", {"name": "BodyMesh", "primitives": [body_primitive], "extras": {"lod": 0}})
    crate_mesh = g.add("meshes", {"name": "Crate", "primitives": [ribbon(g, skinned=False)]})
    body = g.add("nodes", {"name": "Body", "mesh": body_mesh})
    armature = g.add("nodes", {"name": "Armature", "translation": [0.0, 0.1, 0.0],
                               "extras": {"rig": "ribbon"}})
    joints = skeleton(g, parent=armature, offset=0.1)
    g.j["nodes"][body]["skin"] = joints["skin"]
    g.j["nodes"][joints["mid"]]["extras"] = {"bone_tag": "elbow"}
    crate = g.add("nodes", {"name": "Crate", "mesh": crate_mesh, "matrix": [
        0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0.3, 0.0, 0.2, 1.0]})
    unnamed = g.add("nodes", {"mesh": crate_mesh, "translation": [0.0, 0.0, -1.0], "scale": [1.0, 0.5, 1.0]})
    props = g.add("nodes", {"name": "Props", "translation": [1.5, 0.0, 0.0], "children": [crate, unnamed],
                            "extras": {"group": True}})
    g.j["scenes"] = [{"name": "Main", "nodes": [body, armature, props], "extras": {"purpose": "default"}},
                     {"name": "Alternate", "nodes": [body, armature]}]
    g.j["scene"] = 0
    g.j["extras"] = {"author": "make_feature_gltfs.py", "take": 3}
    g.j["asset"]["copyright"] = "CC0 1.0, Kinema feature test"
    bend(g, joints)
    return g


def morph_file():
    g = Gltf()
    tangents = g.accessor([1.0, 0.0, 0.0, 1.0] * 6, "VEC4", target=ARRAY_BUFFER)
    primitive = ribbon(g, extra={"TANGENT": tangents})
    # "Lift" pushes the top row out along +z (dense accessors); "Twist" moves two
    # vertices, stored sparsely over zeros (no bufferView) as exporters of face rigs
    # do, and leaves tangents alone (an accessor with neither bufferView nor sparse).
    lift = [0.0] * 12 + [0.0, 0.0, 0.3] * 2
    lift_normals = [0.0] * 12 + [0.0, -0.1, 0.0] * 2
    primitive["targets"] = [
        {"POSITION": g.accessor(lift, "VEC3", target=ARRAY_BUFFER, bounds=True),
         "NORMAL": g.accessor(lift_normals, "VEC3", target=ARRAY_BUFFER),
         "TANGENT": g.accessor([0.0, 0.0, 0.05] * 6, "VEC3", target=ARRAY_BUFFER)},
        {"POSITION": g.sparse(6, "VEC3", {1: [0.1, 0.0, -0.2], 4: [-0.15, 0.05, 0.0]}, bounds=True),
         "NORMAL": g.sparse(6, "VEC3", {1: [0.05, 0.0, 0.0], 4: [-0.05, 0.0, 0.0]}),
         "TANGENT": g.zeros(6, "VEC3")}]
    mesh = g.add("meshes", {"name": "Face", "primitives": [primitive], "weights": [0.25, 0.0],
                            "extras": {"targetNames": ["Lift", "Twist"]}})
    body, joints = skinned_scene(g, mesh)
    g.j["nodes"][body]["weights"] = [0.5, 0.1]
    bend(g, joints, channels=[(body, "weights", [0.5, 0.1, 1.0, 0.0, 0.0, 0.6], "SCALAR")])
    return g


def external_file():
    g = Gltf()
    primitive = ribbon(g, extra={"TEXCOORD_0": texcoords(g)})
    primitive["material"] = 0
    mesh = g.add("meshes", {"name": "Ribbon", "primitives": [primitive]})
    g.add("images", {"name": "stripes", "uri": "external.png"})
    g.add("textures", {"source": 0})
    g.add("materials", {"name": "Striped", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})
    _, joints = skinned_scene(g, mesh)
    bend(g, joints)
    return g


def shared_file():
    g = Gltf()
    first = ribbon(g)
    second = dict(first, attributes=dict(first["attributes"]), material=1)
    first["material"] = 0
    # Both primitives use the same vertex accessors and split the triangles between them.
    first["indices"] = g.accessor(RIBBON_TRIANGLES[:6], "SCALAR", USHORT, ELEMENT_ARRAY_BUFFER)
    second["indices"] = g.accessor(RIBBON_TRIANGLES[6:], "SCALAR", USHORT, ELEMENT_ARRAY_BUFFER)
    body_mesh = g.add("meshes", {"name": "TwoTone", "primitives": [first, second]})
    tile_mesh = g.add("meshes", {"name": "Tile", "primitives": [ribbon(g, skinned=False)]})
    g.add("materials", {"name": "Red", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.1, 0.1, 1.0]}})
    g.add("materials", {"name": "Blue", "pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.1, 0.8, 1.0]}})
    _, joints = skinned_scene(g, body_mesh)
    tile_a = g.add("nodes", {"name": "TileA", "mesh": tile_mesh, "translation": [0.5, 0.0, 0.0],
                             "scale": [0.25, 0.25, 0.25]})
    tile_b = g.add("nodes", {"name": "TileB", "mesh": tile_mesh, "translation": [-0.5, 0.0, 0.0],
                             "scale": [0.25, 0.25, 0.25]})
    g.j["nodes"][joints["mid"]]["children"] += [tile_a]
    g.j["nodes"][joints["tip"]]["children"] = [tile_b]
    bend(g, joints)
    return g


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    out = argv[1]
    os.makedirs(out, exist_ok=True)
    written = []

    def gltf(name, g, **kwargs):
        path = os.path.join(out, name)
        g.write_gltf(path, **kwargs)
        written.append(path)

    gltf("attributes.gltf", attributes_file())
    glb = os.path.join(out, "attributes.glb")
    attributes_file().write_glb(glb)
    written.append(glb)
    gltf("materials.gltf", materials_file())
    gltf("cameras.gltf", cameras_file())
    gltf("hierarchy.gltf", hierarchy_file())
    gltf("morph.gltf", morph_file())
    with open(os.path.join(out, "external.png"), "wb") as f:
        f.write(png(4, 2, lambda x, y: (30 * x, 200, 60 + 100 * y)))
    gltf("external.gltf", external_file(), external_bin="external.bin")
    gltf("shared.gltf", shared_file())
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
