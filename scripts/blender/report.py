# Judges scripts/blender/evaluate.py's results (Debian's python3 only):
# python3 report.py RESULTS.json. Prints one row per file and clip, with the
# largest and the median point-set distance between Blender's deformed mesh
# and Kinema's pose over the clip's times, in units of the model's size, and
# exits 1 when a largest distance exceeds BOUND.
#
# Two references: "export" is `kinema pose X.glb` (Kinema and Blender reading
# the same file), "source" is `kinema pose` of the file that was exported
# (the course rig, the glTF sample or the .kinema document): the whole trip.
import json
import sys

# Kinema's export keeps joints within 2e-5 of the model size of the source's
# pose between samples (a source animation it keeps is the source's pose
# exactly), for a viewer that slerps (glTF's LINEAR rotation). Blender nlerps
# (each quaternion component its own linear fcurve, normalised), which meets
# slerp at the middle of each interval, where plan.py puts every time, but
# only for unit keys: files store rounded keys, which glTF viewers normalise
# first (SPEC §4, as the Khronos Sample Viewer does) and Blender interpolates
# raw. SimpleSkin's keys are off unit by up to 2.3e-4, which Blender shows as
# 3.8e-5 of size at mid-interval; an export keeps those keys as they came.
# The bound is the issue's: 1e-4 of size.
BOUND = 1e-4


def main():
    with open(sys.argv[1]) as f:
        results = json.load(f)
    print("Blender %s; distances in units of the model's size (bind-mesh bounding box diagonal)" % results["blender"])
    print("| file | clip | times | Blender vertices | vs export: max | median | vs source: max | median |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    failed = []
    for entry in results["files"]:
        for clip in entry["clips"]:
            rows = clip["times"]
            worst = {r: max(t[r]["max"] for t in rows) for r in ("export", "source")}
            median = {r: sorted(t[r]["median"] for t in rows)[len(rows) // 2] for r in ("export", "source")}
            print("| %s | %s | %d | %d | %.1e | %.1e | %.1e | %.1e |" % (
                entry["name"], clip["name"], len(rows), entry["blender_vertices"],
                worst["export"], median["export"], worst["source"], median["source"]))
            for r in ("export", "source"):
                if worst[r] > BOUND:
                    failed.append("%s, clip %s: %.2e of size from Kinema's %s pose" % (entry["name"], clip["name"], worst[r], r))
    print("bound: %.0e of size" % BOUND)
    for line in failed:
        print("check_blender: over the bound: " + line, file=sys.stderr)
    return 1 if failed else 0


sys.exit(main())
