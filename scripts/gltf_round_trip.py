#!/usr/bin/env python3
"""Round-trip check: does `kinema export` keep every feature of a glTF source?

For each input glTF (.gltf or .glb) it runs
    BIN export FILE --out DIR/<stem>.gltf     and the same with .glb
and checks each export:
  - gltf_features.compare(FILE, export) finds no difference (animations included,
    since nothing was edited);
  - the .glb export is at most 1.02 x the source's total bytes (the file plus the
    external buffers and images it references) + 4096 bytes;
  - `BIN info EXPORT` exits 0;
  - with --validator NODE_MODULES_DIR, tools/validate_gltf.js (run with `node`
    from PATH) exits 0 on it; where the source itself fails (sample rigs with
    warnings, fuzz seeds that break rules on purpose), the export passes with no
    more errors and no more warnings than the source, since keeping the source
    means keeping its faults.

Prints one line per input ("ok FILE: N features kept", or "FAIL FILE" followed
by the problems of each export), then a total; exits 1 if any input failed.

usage: scripts/gltf_round_trip.py --kinema BIN --work DIR [--validator NODE_MODULES_DIR]
                                  [--tolerance T] [--max-lines N] FILE...
"""
import argparse
import os
import re
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ left in scripts/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gltf_features  # noqa: E402

VALIDATE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tools", "validate_gltf.js")


def run(command, lines=3):
    """(exit status, its last lines of output joined by " | ") of command."""
    try:
        done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
    except subprocess.TimeoutExpired:
        return 124, "timed out after 300 s"
    except OSError as error:
        return 127, str(error)
    text = done.stdout.decode("utf-8", "replace").strip().splitlines()
    return done.returncode, " | ".join(text[-lines:])


def validate(modules, path):
    """(exit status, errors, warnings, the error and warning messages) from tools/validate_gltf.js."""
    status, output = run(["node", VALIDATE, modules, path], lines=1000)
    found = re.search(r": (\d+) errors, (\d+) warnings", output)
    errors, warnings = (int(found.group(1)), int(found.group(2))) if found else (None, None)
    serious = [m.strip() for m in output.split(" | ") if "(severity 0)" in m or "(severity 1)" in m]
    return status, errors, warnings, " | ".join(serious[:3]) or output[-300:]


_source_validation = {}


def source_validation(modules, source):
    if source not in _source_validation:
        _source_validation[source] = validate(modules, source)
    return _source_validation[source]


def check_export(args, source, out, source_bytes):
    """The problems of one export of source to out (empty when it keeps everything)."""
    status, output = run([args.kinema, "export", source, "--out", out])
    if status != 0 or not os.path.exists(out):
        return [f"export failed (exit {status}): {output}"]
    try:
        problems = gltf_features.compare(source, out, args.tolerance)
    except Exception as error:  # an unreadable export is a finding, not a crash of the check
        problems = [f"cannot read the export: {type(error).__name__}: {error}"]
    if out.endswith(".glb"):
        size, limit = os.path.getsize(out), source_bytes * 1.02 + 4096
        if size > limit:
            problems.append(f"too large: {size} bytes > {limit:.0f} (source {source_bytes} bytes x 1.02 + 4096)")
    status, output = run([args.kinema, "info", out])
    if status != 0:
        problems.append(f"kinema info failed (exit {status}): {output}")
    if args.validator:
        status, errors, warnings, messages = validate(args.validator, out)
        if status != 0:
            # An export that keeps the source as it is keeps its faults too (fuzz seeds
            # break rules on purpose, sample rigs have warnings): where the source
            # fails, only more errors or more warnings count against the export.
            base_status, base_errors, base_warnings, _ = source_validation(args.validator, source)
            inherited = (base_status == 1 and None not in (errors, warnings, base_errors, base_warnings)
                         and errors <= base_errors and warnings <= base_warnings)
            if not inherited:
                problems.append(f"validator failed (exit {status}, {errors} errors, {warnings} warnings): {messages}")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--kinema", required=True, help="the kinema binary")
    parser.add_argument("--work", required=True, help="folder for the exports")
    parser.add_argument("--validator", help="node_modules folder holding gltf-validator")
    parser.add_argument("--tolerance", type=float, default=1e-6)
    parser.add_argument("--max-lines", type=int, default=20, help="problems printed per export")
    parser.add_argument("files", nargs="+")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)

    failed, stems = 0, set()
    for source in args.files:
        # attributes.gltf and attributes.glb would otherwise overwrite each other's exports.
        stem = os.path.splitext(os.path.basename(source))[0]
        if stem in stems:
            stem += "_" + os.path.splitext(source)[1].lstrip(".")
        stems.add(stem)
        try:
            kept = len(gltf_features.features(source))
            source_bytes = gltf_features.load(source).total_bytes
        except Exception as error:
            print(f"FAIL {source}: cannot read the source: {type(error).__name__}: {error}")
            failed += 1
            continue
        report = []
        for extension in (".gltf", ".glb"):
            out = os.path.join(args.work, stem + extension)
            if os.path.exists(out):
                os.remove(out)  # a stale export must not pass for a fresh one
            problems = check_export(args, source, out, source_bytes)
            if problems:
                kinds = {k: sum(p.startswith(k + ":") for p in problems) for k in ("lost", "changed", "added")}
                counts = ", ".join(f"{n} {k}" for k, n in kinds.items() if n)
                report.append(f"  {out}: {len(problems)} problems" + (f" ({counts})" if counts else ""))
                report += ["    " + p for p in problems[:args.max_lines]]
                if len(problems) > args.max_lines:
                    report.append(f"    ... and {len(problems) - args.max_lines} more")
        if report:
            failed += 1
            print(f"FAIL {source}")
            print("\n".join(report))
        else:
            print(f"ok {source}: {kept} features kept")
    total = len(args.files)
    print(f"{total - failed} of {total} files ok, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
