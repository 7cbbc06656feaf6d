#!/usr/bin/env python3
"""Writes assets/morph/blob.gltf, Kinema's own morph-target sample: a head on
a neck (a UV sphere of 32 x 20 vertices over a two-joint chain, skinned by
height) with three targets that a face rig would have, stored sparsely in
the file's sense (every target's deltas are dense accessors, but most are
zero): "puff" swells the cheeks, "squash" flattens the top, "nose" pulls a
snout out along +z. One clip, "talk" (2 s), nods the head (LINEAR rotation)
while a LINEAR weights channel runs the three targets. Names follow the
Blender and three.js convention (mesh.extras.targetNames).

The file is deterministic (no random numbers), so rerunning this script
gives the same bytes. Used by the README's editor screenshot, the Blender
check (scripts/check_blender.sh) and the tests.

usage: scripts/make_morph_sample.py [OUT.gltf]   (default assets/morph/blob.gltf)
"""
import base64
import json
import math
import os
import struct
import sys

RINGS, SEGMENTS = 20, 32


def sphere():
    """Positions, normals and triangles of a unit sphere centred at (0, 1.6, 0), radius 0.6."""
    positions, normals = [], []
    for r in range(RINGS + 1):
        phi = math.pi * r / RINGS
        for s in range(SEGMENTS):
            theta = 2 * math.pi * s / SEGMENTS
            n = (math.sin(phi) * math.sin(theta), math.cos(phi), math.sin(phi) * math.cos(theta))
            normals.append(n)
            positions.append((0.6 * n[0], 1.6 + 0.6 * n[1], 0.6 * n[2]))
    triangles = []
    for r in range(RINGS):
        for s in range(SEGMENTS):
            a, b = r * SEGMENTS + s, r * SEGMENTS + (s + 1) % SEGMENTS
            c, d = a + SEGMENTS, b + SEGMENTS
            if r > 0:
                triangles += [a, c, b]
            if r < RINGS - 1:
                triangles += [b, c, d]
    return positions, normals, triangles


def targets(positions, normals):
    """The three targets' position deltas, and puff's normal deltas."""
    puff, squash, nose, puff_normals = [], [], [], []
    for (x, y, z), (nx, ny, nz) in zip(positions, normals):
        cheek = max(0.0, 1.0 - ((y - 1.5) / 0.25) ** 2) * max(0.0, abs(nx) - 0.3)
        puff.append((0.25 * cheek * nx, 0.0, 0.1 * cheek * nz))
        puff_normals.append((0.3 * cheek * nx, 0.0, 0.0))
        top = max(0.0, ny - 0.2)
        squash.append((0.15 * top * nx, -0.3 * top * ny, 0.15 * top * nz))
        snout = max(0.0, nz - 0.8) / 0.2
        nose.append((0.0, 0.0, 0.35 * snout * snout))
    return puff, squash, nose, puff_normals


class Buffer:
    def __init__(self):
        self.bin = b""
        self.views, self.accessors = [], []

    def add(self, values, fmt, component, kind, count, target=None, bounds=False):
        while len(self.bin) % 4:
            self.bin += b"\0"
        data = struct.pack("<" + fmt * len(values), *values)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target:
            view["target"] = target
        self.bin += data
        self.views.append(view)
        accessor = {"bufferView": len(self.views) - 1, "componentType": component, "type": kind, "count": count}
        if bounds:
            width = len(values) // count
            # Bounds of the values as stored (single precision).
            stored = struct.unpack("<" + "f" * len(values), data)
            accessor["min"] = [min(stored[i::width]) for i in range(width)]
            accessor["max"] = [max(stored[i::width]) for i in range(width)]
        self.accessors.append(accessor)
        return len(self.accessors) - 1


def flat(rows):
    return [c for row in rows for c in row]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "assets", "morph", "blob.gltf")
    positions, normals, triangles = sphere()
    puff, squash, nose, puff_normals = targets(positions, normals)
    n = len(positions)
    # Below y = 1.2 the neck holds a vertex fully, above 1.8 the head; between, a blend.
    joints, weights = [], []
    for (_, y, _) in positions:
        head = min(1.0, max(0.0, (y - 1.2) / 0.6))
        # glTF wants a joint with zero weight to be 0.
        if head in (0.0, 1.0):
            joints += [int(head), 0, 0, 0]
            weights += [1.0, 0.0, 0.0, 0.0]
        else:
            joints += [0, 1, 0, 0]
            weights += [1.0 - head, head, 0.0, 0.0]

    b = Buffer()
    attributes = {
        "POSITION": b.add(flat(positions), "f", 5126, "VEC3", n, 34962, bounds=True),
        "NORMAL": b.add(flat(normals), "f", 5126, "VEC3", n, 34962),
        "JOINTS_0": b.add(joints, "B", 5121, "VEC4", n, 34962),
        "WEIGHTS_0": b.add(weights, "f", 5126, "VEC4", n, 34962),
    }
    morph_targets = [
        {"POSITION": b.add(flat(puff), "f", 5126, "VEC3", n, 34962, bounds=True),
         "NORMAL": b.add(flat(puff_normals), "f", 5126, "VEC3", n, 34962)},
        {"POSITION": b.add(flat(squash), "f", 5126, "VEC3", n, 34962, bounds=True)},
        {"POSITION": b.add(flat(nose), "f", 5126, "VEC3", n, 34962, bounds=True)},
    ]
    indices = b.add(triangles, "H", 5123, "SCALAR", len(triangles), 34963)
    # Inverse bind matrices: the neck joint at y = 1.0, the head at y = 1.6 (column-major).
    ibm = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1.0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1.6, 0, 1]
    ibm_accessor = b.add(ibm, "f", 5126, "MAT4", 2)

    # talk: the head nods 20 degrees and back; the targets take turns.
    times = [0.0, 0.5, 1.0, 1.5, 2.0]
    nod = []
    for t in times:
        angle = math.radians(20.0) * math.sin(math.pi * t)
        nod += [math.sin(angle / 2), 0.0, 0.0, math.cos(angle / 2)]
    talk = [0.0, 0.0, 0.0,
            1.0, 0.0, 0.2,
            0.3, 1.0, 0.0,
            0.0, 0.2, 1.0,
            0.0, 0.0, 0.0]
    input_times = b.add(times, "f", 5126, "SCALAR", len(times), bounds=True)
    nod_output = b.add(nod, "f", 5126, "VEC4", len(times))
    talk_output = b.add(talk, "f", 5126, "SCALAR", len(talk))

    document = {
        "asset": {"version": "2.0", "generator": "Kinema scripts/make_morph_sample.py"},
        "scene": 0,
        "scenes": [{"nodes": [0, 2]}],
        "nodes": [
            {"name": "neck", "translation": [0, 1.0, 0], "children": [1]},
            {"name": "head", "translation": [0, 0.6, 0]},
            {"name": "blob", "mesh": 0, "skin": 0},
        ],
        "meshes": [{
            "name": "blob",
            "primitives": [{"attributes": attributes, "indices": indices, "targets": morph_targets, "mode": 4}],
            "weights": [0.0, 0.0, 0.0],
            "extras": {"targetNames": ["puff", "squash", "nose"]},
        }],
        "skins": [{"joints": [0, 1], "inverseBindMatrices": ibm_accessor, "skeleton": 0}],
        "animations": [{
            "name": "talk",
            "samplers": [
                {"input": input_times, "output": nod_output, "interpolation": "LINEAR"},
                {"input": input_times, "output": talk_output, "interpolation": "LINEAR"},
            ],
            "channels": [
                {"sampler": 0, "target": {"node": 1, "path": "rotation"}},
                {"sampler": 1, "target": {"node": 2, "path": "weights"}},
            ],
        }],
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{"byteLength": len(b.bin),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(b.bin).decode("ascii")}],
    }
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w") as f:
        json.dump(document, f, indent=1)
        f.write("\n")
    print(f"wrote {out} ({n} vertices, {len(triangles) // 3} triangles, 3 morph targets)")


if __name__ == "__main__":
    main()
