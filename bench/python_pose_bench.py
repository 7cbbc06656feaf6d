#!/usr/bin/env python3
"""Rig.pose from Python against the same call in C++ (bench/pose_call_bench.cpp).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_pose_bench.py build/bench/pose_call_bench

Rigs: the shared Fox (1,728 vertices) and a made-up 1,000,000-vertex glTF
(written to a temporary folder). The machine is shared and noisy, so C++ and
Python take turns, 7 times: each turn is 3 C++ benchmark repetitions (their
median) and 5 rounds of Python calls (their median; a round is 64 poses,
times evenly over the first clip, as in C++). Printed: the median of the
turns for each, their ratio, and whether the returned array wraps Kinema's
own buffer (no copy). Results: docs/python.md.
"""
import json
import os
import pathlib
import statistics
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np

import kinema

SOURCE = pathlib.Path(__file__).resolve().parents[1]
SHARED = pathlib.Path(os.environ.get("KINEMA_SHARED_ASSETS", SOURCE.parent / "shared" / "assets"))


def write_big_rig(path, side=1000):
    """A side×side grid (side² vertices) skinned to a 4-bone chain along x, as a .glb."""
    u, v = np.meshgrid(np.linspace(0, 4, side, dtype=np.float32), np.linspace(-0.5, 0.5, side, dtype=np.float32))
    positions = np.stack([u.ravel(), np.zeros(side * side, np.float32), v.ravel()], axis=1)
    normals = np.tile(np.array([0, 1, 0], np.float32), (side * side, 1))
    bone = np.minimum(positions[:, 0].astype(np.int32), 3)
    blend = np.clip(positions[:, 0] - bone - 0.5, 0, 0.5).astype(np.float32)
    following = np.minimum(bone + 1, 3)
    joints = np.stack([bone, following, np.zeros_like(bone), np.zeros_like(bone)], axis=1).astype(np.uint8)
    weights = np.stack([1 - blend, blend, np.zeros_like(blend), np.zeros_like(blend)], axis=1).astype(np.float32)
    grid = np.arange(side * side, dtype=np.uint32).reshape(side, side)
    a, b, c, d = grid[:-1, :-1].ravel(), grid[:-1, 1:].ravel(), grid[1:, :-1].ravel(), grid[1:, 1:].ravel()
    indices = np.stack([a, c, b, b, c, d], axis=1).ravel()
    inverse_binds = np.stack([np.eye(4, dtype=np.float32) for _ in range(4)])
    for i in range(4):
        inverse_binds[i][3, 0] = -float(i)  # column-major: translation in the last column
    blobs = [positions, normals, joints, weights, indices, inverse_binds]
    views, accessors, data, offset = [], [], b"", 0
    kinds = [("VEC3", 5126), ("VEC3", 5126), ("VEC4", 5121), ("VEC4", 5126), ("SCALAR", 5125), ("MAT4", 5126)]
    for blob, (kind, component) in zip(blobs, kinds):
        raw = np.ascontiguousarray(blob).tobytes()
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(raw)})
        accessor = {"bufferView": len(views) - 1, "componentType": component, "type": kind,
                    "count": len(blob) if kind != "SCALAR" else blob.size}
        if len(accessors) == 0:
            accessor["min"], accessor["max"] = positions.min(0).tolist(), positions.max(0).tolist()
        accessors.append(accessor)
        data += raw + b"\0" * (-len(raw) % 4)
        offset = len(data)
    nodes = [{"name": "mesh", "mesh": 0, "skin": 0}]
    for i in range(4):
        nodes.append({"name": f"bone{i}", "translation": [1.0 if i else 0.0, 0, 0]} | ({"children": [i + 2]} if i < 3 else {}))
    gltf = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}], "nodes": nodes,
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "JOINTS_0": 2, "WEIGHTS_0": 3},
                                        "indices": 4}]}],
            "skins": [{"joints": [1, 2, 3, 4], "inverseBindMatrices": 5}],
            "accessors": accessors, "bufferViews": views, "buffers": [{"byteLength": len(data)}]}
    text = json.dumps(gltf).encode()
    text += b" " * (-len(text) % 4)
    with open(path, "wb") as out:
        out.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(data)))
        out.write(struct.pack("<II", len(text), 0x4E4F534A) + text)
        out.write(struct.pack("<II", len(data), 0x004E4942) + data)


def cpp_median_us(program, rig):
    done = subprocess.run([program, "--benchmark_format=json", "--benchmark_repetitions=3",
                           "--benchmark_report_aggregates_only=true"],
                          env=dict(os.environ, KINEMA_POSE_BENCH_RIG=rig), capture_output=True, text=True, check=True)
    rows = json.loads(done.stdout)["benchmarks"]
    return next(r["real_time"] for r in rows if r.get("aggregate_name") == "median")


def python_median_us(rig, rounds=5, calls=64):
    end = rig.clips[0].end if rig.clips else 0.0
    times = [end * i / 63.0 for i in range(64)]
    rig.pose(time=times[0])  # warm
    per_call = []
    for _ in range(rounds):
        begin = time.perf_counter()
        for i in range(calls):
            rig.pose(time=times[i % 64])
        per_call.append((time.perf_counter() - begin) / calls * 1e6)
    return statistics.median(per_call)


def main():
    program = sys.argv[1]
    with tempfile.TemporaryDirectory() as folder:
        big = os.path.join(folder, "grid_1m.glb")
        write_big_rig(big)
        print(f"{'rig':12} {'vertices':>9} {'C++ us':>10} {'Python us':>10} {'ratio':>6}  no copy")
        for name, path in [("Fox", str(SHARED / "gltf" / "Fox" / "Fox.glb")), ("grid 1M", big)]:
            rig = kinema.load(path)
            small = len(rig.vertices) < 100000
            turns = [(cpp_median_us(program, path), python_median_us(rig, calls=64 if small else 4))
                     for _ in range(7)]
            cpp = statistics.median(c for c, _ in turns)
            py = statistics.median(p for _, p in turns)
            U = rig.pose()
            wraps = not U.flags.owndata and type(U.base).__name__ == "PyCapsule"
            print(f"{name:12} {len(rig.vertices):>9} {cpp:>10.1f} {py:>10.1f} {py / cpp:>6.3f}  {wraps}")


if __name__ == "__main__":
    main()
