# Plans the Blender comparison of scripts/check_blender.sh (Debian's python3
# and numpy only): python3 plan.py KINEMA OUT_DIR TIMES NAME=SOURCE:GLB ...
#
# For each exported GLB it reads the animations (names and sample times)
# from the file itself, picks TIMES times per animation between samples, and
# has Kinema pose both the GLB and its source at each of them (`kinema pose
# FILE --time T --clip K --out OBJ`). It writes OUT_DIR/plan.json for
# scripts/blender/evaluate.py. A GLB without animations is compared once, at
# its bind pose.
import json
import os
import struct
import subprocess
import sys

import numpy

# Blender's scene rate while evaluating; any rate works since times are set
# with subframes, so this only has to be the rate that the importer and the
# evaluation both use.
FPS = 60


def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF" or version != 2 or length != len(data):
        raise RuntimeError(path + ": not a binary glTF 2.0 file")
    chunks, offset = {}, 12
    while offset < length:
        size, kind = struct.unpack_from("<I4s", data, offset)
        chunks[kind] = data[offset + 8:offset + 8 + size]
        offset += 8 + size
    return json.loads(chunks[b"JSON"]), chunks.get(b"BIN\x00", b"")


def times_of(document, binary, accessor_index):
    accessor = document["accessors"][accessor_index]
    if accessor["componentType"] != 5126 or accessor["type"] != "SCALAR":
        raise RuntimeError("a sampler input that is not a float scalar")
    view = document["bufferViews"][accessor["bufferView"]]
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    return numpy.frombuffer(binary, dtype="<f4", count=accessor["count"], offset=start).astype(numpy.float64)


def planned_times(samples, count):
    # `count` times spread over the clip, each in the middle of the sampling
    # interval nearest to its even share of the clip. The middle is where
    # LINEAR playback strays furthest from a curved motion (what Kinema's
    # sampling bounds), and where a viewer's nlerp of quaternions (Blender keys
    # each component as its own linear fcurve) meets glTF's slerp exactly: off
    # the middle, nlerp parts from slerp by up to √3/432·θ³ for a joint turning
    # θ between keys, which says how Blender plays the file's keys, not whether
    # the file is Kinema's pose (an export keeps a source animation as it came,
    # the Fox's Run turning some joints by more than a radian between its keys).
    # The intervals are those of the union of every channel's times, so no
    # time is a sample of any channel; intervals under 1e-4 s (the float time
    # before a step key) are left out, as their inside would test float
    # rounding only.
    samples = numpy.unique(samples)
    gaps = numpy.diff(samples) > 1e-4
    lows, highs = samples[:-1][gaps], samples[1:][gaps]
    times = []
    for j in range(count):
        target = samples[0] + (samples[-1] - samples[0]) * (j + 0.5) / count
        k = int(numpy.argmin(numpy.abs((lows + highs) / 2 - target)))
        times.append(float(lows[k] + 0.5 * (highs[k] - lows[k])))
    return sorted(set(times))


def pose(kinema, source, clip, t, out):
    command = [kinema, "pose", source, "--time", repr(t), "--out", out]
    if clip is not None:
        command[3:3] = ["--clip", str(clip)]
    subprocess.run(command, check=True, stderr=subprocess.DEVNULL)


def main():
    kinema, out_dir, count = sys.argv[1], sys.argv[2], int(sys.argv[3])
    files = []
    for argument in sys.argv[4:]:
        name, paths = argument.split("=", 1)
        source, glb = paths.split(":", 1)
        document, binary = read_glb(glb)
        animations = document.get("animations", [])
        clips = []
        for k, animation in enumerate(animations):
            samples = numpy.concatenate([times_of(document, binary, s["input"]) for s in animation["samplers"]])
            # Blender's glTF add-on names its NLA tracks so (names being unique).
            track = animation.get("name") or "Anim_%d" % k
            clips.append({"index": k, "name": animation.get("name", str(k)), "animation": track,
                          "times": planned_times(samples, count)})
        if not clips:
            clips.append({"index": None, "name": "(bind pose)", "animation": None, "times": [0.0]})
        for clip in clips:
            rows = []
            for j, t in enumerate(clip["times"]):
                stem = os.path.join(out_dir, "%s-%s-%d" % (name, clip["index"], j))
                pose(kinema, glb, clip["index"], t, stem + "-export.obj")
                pose(kinema, source, clip["index"], t, stem + "-source.obj")
                rows.append({"t": t, "export": stem + "-export.obj", "source": stem + "-source.obj"})
            clip["times"] = rows
        files.append({"name": name, "source": source, "glb": glb, "clips": clips})
    with open(os.path.join(out_dir, "plan.json"), "w") as f:
        json.dump({"fps": FPS, "files": files}, f, indent=1)


main()
