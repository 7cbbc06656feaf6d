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
# pose between samples, assuming that the viewer slerps (glTF's LINEAR
# rotation). Blender keys each quaternion component as its own linear fcurve
# and normalises the result: nlerp, which parts from slerp by at most
# √3/432·θ³ radians (at 1/2 ± √3/6 of the interval; not at all in its middle)
# for a joint turning θ between samples. The fastest joint here, node 12 of
# the Fox's Walk, turns 0.43 rad in one 1/60 s interval: 3e-4 rad on a short
# bone, measured as 9e-6 of size. The bound allows the export's 2e-5 plus
# 1e-5 for nlerp and float storage (about 1e-7). A rig with faster joints
# would need a higher `kinema export --fps` for Blender: nlerp's part falls
# as the cube of the sample interval.
BOUND = 3e-5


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
