#!/usr/bin/env python3
"""Lists the features of a glTF 2.0 file and compares two files feature by feature.

The point is a round-trip check for `kinema export`: an export of a glTF
source should keep everything the source holds, even where it renumbers
accessors, bufferViews and buffers (it merges buffers, repacks the data and
embeds images). So features are keyed by what stays stable (node name paths,
mesh/material/camera/... indices) and valued by decoded content (accessor
values as floats, image bytes as SHA-256, texture references resolved to
image + sampler), never by accessor or bufferView indices.

As a module:
    load(path)      -> Document: .json, .accessor(i) (flat list of floats),
                       .image_bytes(i), .total_bytes (file + external files)
    features(path)  -> {feature key: comparable value}
    compare(source, export, tolerance=1e-6, animations=True)
                    -> list of "lost: ...", "changed: ...", "added: ..." lines
                       (empty when the export keeps every feature)

As a command:
    gltf_features.py list FILE               prints every feature key and a short value
    gltf_features.py compare SRC EXPORT [--tolerance T] [--ignore-animations]
                                             prints the differences, exits 1 if any

Objects keyed by index carry their name in the key for readability
(meshes[0] "Body".primitives[0]...) and as a feature of its own
(meshes[0] name); compare() pairs keys by index, so a rename is one
"changed: ... name" line. Nodes are keyed by name path (unnamed: #index).

Floats compare relative to max(1, |a|). Extras are compared without their
"kinema" key (Kinema's own); an export may add that key and entries to
extensionsUsed without it counting as a difference. Extras of accessors,
bufferViews and buffers are not compared, since those objects are repacked.
"""
import argparse
import base64
import hashlib
import json
import math
import os
import re
import struct
import sys
import urllib.parse

COMPONENTS = {  # componentType -> (struct code, byte size, divisor when normalized)
    5120: ("b", 1, 127.0),
    5121: ("B", 1, 255.0),
    5122: ("h", 2, 32767.0),
    5123: ("H", 2, 65535.0),
    5125: ("I", 4, 4294967295.0),
    5126: ("f", 4, None),
}
TYPE_SIZES = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
GLB_MAGIC, GLB_JSON, GLB_BIN = 0x46546C67, 0x4E4F534A, 0x004E4942
IDENTITY = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]


class Document:
    """A loaded glTF: its JSON, its buffers' bytes, and decoders for accessors and images."""

    def __init__(self, path):
        self.path = path
        self.folder = os.path.dirname(os.path.abspath(path))
        self.total_bytes = os.path.getsize(path)
        with open(path, "rb") as f:
            data = f.read()
        self.glb_bin = None
        if data[:4] == b"glTF":
            self.json = self._parse_glb(data)
        else:
            self.json = json.loads(data.decode("utf-8"))
        self._buffers = {}
        self._external = set()
        # External files count towards the source's size (the size bound of the round trip).
        for item in self.json.get("buffers", []) + self.json.get("images", []):
            uri = item.get("uri")
            if uri and not uri.startswith("data:"):
                name = self._external_path(uri)
                if name not in self._external and os.path.exists(name):
                    self._external.add(name)
                    self.total_bytes += os.path.getsize(name)

    def _parse_glb(self, data):
        magic, version, length = struct.unpack_from("<III", data, 0)
        if magic != GLB_MAGIC or version != 2:
            raise ValueError(f"{self.path}: not a glTF 2.0 binary")
        offset, document = 12, None
        while offset + 8 <= min(length, len(data)):
            chunk_length, chunk_type = struct.unpack_from("<II", data, offset)
            chunk = data[offset + 8:offset + 8 + chunk_length]
            if chunk_type == GLB_JSON:
                document = json.loads(chunk.decode("utf-8"))
            elif chunk_type == GLB_BIN and self.glb_bin is None:
                self.glb_bin = chunk
            offset += 8 + chunk_length
        if document is None:
            raise ValueError(f"{self.path}: GLB without a JSON chunk")
        return document

    def _external_path(self, uri):
        return os.path.join(self.folder, urllib.parse.unquote(uri))

    def _uri_bytes(self, uri):
        if uri.startswith("data:"):
            header, _, payload = uri.partition(",")
            if header.endswith(";base64"):
                return base64.b64decode(payload)
            return urllib.parse.unquote_to_bytes(payload)
        with open(self._external_path(uri), "rb") as f:
            return f.read()

    def buffer(self, index):
        if index not in self._buffers:
            item = self.json["buffers"][index]
            if "uri" in item:
                self._buffers[index] = self._uri_bytes(item["uri"])
            elif index == 0 and self.glb_bin is not None:
                self._buffers[index] = self.glb_bin
            else:
                raise ValueError(f"{self.path}: buffers[{index}] has no data")
        return self._buffers[index]

    def buffer_view(self, index):
        view = self.json["bufferViews"][index]
        start = view.get("byteOffset", 0)
        return self.buffer(view["buffer"])[start:start + view["byteLength"]]

    def image_bytes(self, index):
        image = self.json["images"][index]
        if "bufferView" in image:
            return self.buffer_view(image["bufferView"])
        return self._uri_bytes(image["uri"])

    def _read(self, view_index, byte_offset, component_type, type_name, count, normalized, packed=False):
        """count elements as a flat list of floats; view_index None gives zeros.

        packed: ignore the view's byteStride (sparse indices and values are tightly packed)."""
        width = TYPE_SIZES[type_name]
        if view_index is None:
            return [0.0] * (count * width)
        code, size, divisor = COMPONENTS[component_type]
        # Matrix columns start on 4-byte boundaries (MAT2 of bytes, MAT3 of bytes or shorts).
        if type_name.startswith("MAT") and size < 4:
            rows = int(math.isqrt(width))
            column = (rows * size + 3) // 4 * 4
            offsets = [c * column + r * size for c in range(rows) for r in range(rows)]
            element = column * rows
        else:
            offsets = [i * size for i in range(width)]
            element = size * width
        view = self.json["bufferViews"][view_index]
        stride = element if packed else view.get("byteStride") or element
        data = self.buffer_view(view_index)
        values = []
        for i in range(count):
            base = byte_offset + i * stride
            for o in offsets:
                value = struct.unpack_from("<" + code, data, base + o)[0]
                if normalized and divisor:
                    value = max(value / divisor, -1.0)
                values.append(float(value))
        return values

    def accessor(self, index):
        """The accessor's elements as one flat list of floats (sparse values applied)."""
        a = self.json["accessors"][index]
        width = TYPE_SIZES[a["type"]]
        normalized = a.get("normalized", False)
        values = self._read(a.get("bufferView"), a.get("byteOffset", 0), a["componentType"],
                            a["type"], a["count"], normalized)
        sparse = a.get("sparse")
        if sparse:
            ind, val = sparse["indices"], sparse["values"]
            indices = self._read(ind["bufferView"], ind.get("byteOffset", 0), ind["componentType"],
                                 "SCALAR", sparse["count"], False, packed=True)
            replaced = self._read(val["bufferView"], val.get("byteOffset", 0), a["componentType"],
                                  a["type"], sparse["count"], normalized, packed=True)
            for k, i in enumerate(indices):
                i = int(i)
                values[i * width:(i + 1) * width] = replaced[k * width:(k + 1) * width]
        return values


def load(path):
    return Document(path)


def sniff_mime(data):
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return "image/png"
    if data[:3] == b"\xff\xd8\xff":
        return "image/jpeg"
    if data[:4] == b"RIFF" and data[8:12] == b"WEBP":
        return "image/webp"
    if data[:12] == b"\xabKTX 20\xbb\r\n\x1a\n":
        return "image/ktx2"
    return None


def strip_extras(extras):
    """Extras without Kinema's own key; None when nothing else is left."""
    if isinstance(extras, dict):
        extras = {k: v for k, v in extras.items() if k != "kinema"}
        return extras or None
    return extras


def label(kind, index, item):
    name = item.get("name")
    return f'{kind}[{index}] "{name}"' if name is not None else f"{kind}[{index}]"


def unnamed(key):
    """key without the names after indices: meshes[0] "Body".x -> meshes[0].x (to follow renames)."""
    return re.sub(r'(\w\[\d+\]) "[^"]*"', r"\1", key)


def local_matrix(node):
    """The node's local transform as a column-major 4x4, whether it is given as TRS or matrix."""
    if "matrix" in node:
        return [float(v) for v in node["matrix"]]
    tx, ty, tz = node.get("translation", [0, 0, 0])
    x, y, z, w = node.get("rotation", [0, 0, 0, 1])
    sx, sy, sz = node.get("scale", [1, 1, 1])
    r = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    s = [sx, sy, sz]
    m = []
    for c in range(3):
        m += [float(r[row][c] * s[c]) for row in range(3)] + [0.0]
    return m + [float(tx), float(ty), float(tz), 1.0]


class Extractor:
    """Walks one document and collects its features (see features())."""

    def __init__(self, doc):
        self.doc = doc
        self.j = doc.json
        self.out = {}
        self.paths = self._node_paths()
        self._image_hashes = {}

    def put(self, key, value):
        # Keys must be unique; a clash (e.g. two channels on one target) gets a counter.
        unique, n = key, 2
        while unique in self.out:
            unique = f"{key} #{n}"
            n += 1
        self.out[unique] = value

    def put_name(self, kind, index, item):
        # Names are features of their own; compare() follows a renamed object by its index.
        if "name" in item:
            self.put(f"{kind}[{index}] name", item["name"])

    def put_extras(self, where, item):
        extras = strip_extras(item.get("extras"))
        if extras is not None:
            self.put(f"extras at {where}", extras)

    def _node_paths(self):
        nodes = self.j.get("nodes", [])
        parent = {}
        for i, node in enumerate(nodes):
            for c in node.get("children", []):
                parent.setdefault(c, i)
        paths, taken = {}, set()

        def path(i, depth=0):
            if i in paths:
                return paths[i]
            name = nodes[i].get("name")
            step = name if name else f"#{i}"
            p = step if i not in parent or depth > len(nodes) else path(parent[i], depth + 1) + "/" + step
            # Same-named siblings would share a path: the later one gets its index appended.
            if p in taken:
                p = f"{p}#{i}"
            taken.add(p)
            paths[i] = p
            return p

        for i in range(len(nodes)):
            path(i)
        return paths

    def node(self, index):
        return self.paths.get(index, f"#{index}")

    def image_hash(self, index):
        if index not in self._image_hashes:
            self._image_hashes[index] = hashlib.sha256(self.doc.image_bytes(index)).hexdigest()
        return self._image_hashes[index]

    def sampler(self, index):
        s = dict(self.j["samplers"][index]) if index is not None else {}
        s.pop("name", None)
        extras = strip_extras(s.pop("extras", None))
        if extras is not None:
            s["extras"] = extras
        s.setdefault("wrapS", 10497)
        s.setdefault("wrapT", 10497)
        return s

    def texture(self, index):
        """A texture as what it shows: image hashes (source and extension sources) and sampler."""
        t = self.j["textures"][index]
        value = {"image": self.image_hash(t["source"]) if "source" in t else None,
                 "sampler": self.sampler(t.get("sampler"))}
        extensions = {}
        for name, ext in t.get("extensions", {}).items():
            ext = dict(ext)
            if "source" in ext:
                ext["source"] = self.image_hash(ext["source"])
            extensions[name] = ext
        if extensions:
            value["extensions"] = extensions
        return value

    def texture_info(self, info):
        value = {k: v for k, v in info.items() if k not in ("index", "extras")}
        value["texture"] = self.texture(info["index"])
        value.setdefault("texCoord", 0)
        extras = strip_extras(info.get("extras"))
        if extras is not None:
            value["extras"] = extras
        return value

    def material_value(self, where, item):
        """Material JSON without its texture references, which become their own features."""
        if isinstance(item, dict):
            result = {}
            for k, v in item.items():
                if k.endswith("Texture") and isinstance(v, dict) and "index" in v:
                    info = self.texture_info(v)
                    if k == "normalTexture":
                        info.setdefault("scale", 1)
                    if k == "occlusionTexture":
                        info.setdefault("strength", 1)
                    self.put(f"{where}.{k}", info)
                elif k == "extras":
                    extras = strip_extras(v)
                    if extras is not None:
                        result[k] = extras
                else:
                    result[k] = self.material_value(f"{where}.{k}", v)
            return result
        if isinstance(item, list):
            return [self.material_value(f"{where}[{i}]", v) for i, v in enumerate(item)]
        return item

    def materials(self):
        for i, m in enumerate(self.j.get("materials", [])):
            where = label("materials", i, m)
            self.put_name("materials", i, m)
            value = self.material_value(where, m)
            value.pop("name", None)
            value.pop("extras", None)  # a feature of its own (put_extras)
            # Defaults written out or left implicit mean the same material.
            pbr = value.setdefault("pbrMetallicRoughness", {})
            pbr.setdefault("baseColorFactor", [1, 1, 1, 1])
            pbr.setdefault("metallicFactor", 1)
            pbr.setdefault("roughnessFactor", 1)
            value.setdefault("emissiveFactor", [0, 0, 0])
            value.setdefault("alphaMode", "OPAQUE")
            value.setdefault("doubleSided", False)
            if value["alphaMode"] == "MASK":
                value.setdefault("alphaCutoff", 0.5)
            else:
                value.pop("alphaCutoff", None)
            self.put(where, value)
            self.put_extras(where, m)

    def textures(self):
        for i, t in enumerate(self.j.get("textures", [])):
            self.put_name("textures", i, t)
            self.put(label("textures", i, t), self.texture(i))
            self.put_extras(label("textures", i, t), t)
        for i, s in enumerate(self.j.get("samplers", [])):
            self.put_name("samplers", i, s)
            self.put(label("samplers", i, s), self.sampler(i))
        for i, image in enumerate(self.j.get("images", [])):
            where = label("images", i, image)
            self.put_name("images", i, image)
            data = self.doc.image_bytes(i)
            self.put(f"{where} bytes", hashlib.sha256(data).hexdigest())
            mime = image.get("mimeType")
            if mime is None and image.get("uri", "").startswith("data:"):
                mime = image["uri"][5:].split(";")[0].split(",")[0] or None
            self.put(f"{where} mimeType", mime or sniff_mime(data))
            self.put_extras(where, image)

    def attribute(self, accessor_index):
        a = self.j["accessors"][accessor_index]
        return {"type": a["type"], "values": self.doc.accessor(accessor_index)}

    def meshes(self):
        for i, mesh in enumerate(self.j.get("meshes", [])):
            where = label("meshes", i, mesh)
            self.put_name("meshes", i, mesh)
            targets = 0
            for p, prim in enumerate(mesh.get("primitives", [])):
                pw = f"{where}.primitives[{p}]"
                for name, index in prim.get("attributes", {}).items():
                    self.put(f"{pw}.attributes.{name}", self.attribute(index))
                if "indices" in prim:
                    self.put(f"{pw}.indices", [int(v) for v in self.doc.accessor(prim["indices"])])
                else:
                    self.put(f"{pw}.indices", None)
                self.put(f"{pw}.mode", prim.get("mode", 4))
                self.put(f"{pw}.material", prim.get("material"))
                for t, target in enumerate(prim.get("targets", [])):
                    for name, index in target.items():
                        self.put(f"{pw}.targets[{t}].{name}", self.attribute(index))
                targets = max(targets, len(prim.get("targets", [])))
                if prim.get("extensions"):
                    self.put(f"{pw}.extensions", prim["extensions"])
                self.put_extras(pw, prim)
            if targets:
                self.put(f"{where}.weights", [float(w) for w in mesh.get("weights", [0.0] * targets)])
                names = (mesh.get("extras") or {}).get("targetNames")
                if names is not None:
                    self.put(f"{where}.targetNames", names)
            if mesh.get("extensions"):
                self.put(f"{where}.extensions", mesh["extensions"])
            self.put_extras(where, mesh)

    def cameras(self):
        for i, c in enumerate(self.j.get("cameras", [])):
            where = label("cameras", i, c)
            self.put_name("cameras", i, c)
            self.put(where, {k: v for k, v in c.items() if k not in ("name", "extras")})
            self.put_extras(where, c)

    def lights(self):
        lights = self.j.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
        for i, light in enumerate(lights):
            where = label("KHR_lights_punctual.lights", i, light)
            self.put_name("KHR_lights_punctual.lights", i, light)
            value = {k: v for k, v in light.items() if k not in ("name", "extras")}
            value.setdefault("color", [1, 1, 1])
            value.setdefault("intensity", 1)
            if value.get("type") == "spot":
                spot = value.setdefault("spot", {})
                spot.setdefault("innerConeAngle", 0)
                spot.setdefault("outerConeAngle", math.pi / 4)
            self.put(where, value)
            self.put_extras(where, light)

    def nodes(self):
        meshes = self.j.get("meshes", [])
        for i, node in enumerate(self.j.get("nodes", [])):
            where = f'nodes "{self.node(i)}"'
            self.put(f"{where} name+parent", i)
            for field in ("mesh", "skin", "camera"):
                if field in node:
                    self.put(f"{where} {field}", node[field])
            self.put(f"{where} rest matrix", local_matrix(node))
            if "mesh" in node and node["mesh"] < len(meshes):
                # The weights a viewer starts from: the node's, else the mesh's, else zeros.
                mesh = meshes[node["mesh"]]
                count = max([len(p.get("targets", [])) for p in mesh.get("primitives", [])] + [0])
                if count:
                    weights = node.get("weights", mesh.get("weights", [0.0] * count))
                    self.put(f"{where} morph weights", [float(w) for w in weights])
            for name, ext in node.get("extensions", {}).items():
                if name == "KHR_lights_punctual" and isinstance(ext, dict) and set(ext) <= {"light"}:
                    self.put(f"{where} light", ext.get("light"))
                else:
                    self.put(f"{where} extensions.{name}", ext)
            self.put_extras(where, node)

    def scenes(self):
        for i, s in enumerate(self.j.get("scenes", [])):
            where = label("scenes", i, s)
            self.put_name("scenes", i, s)
            self.put(where, sorted(self.node(n) for n in s.get("nodes", [])))
            if s.get("extensions"):
                self.put(f"{where}.extensions", s["extensions"])
            self.put_extras(where, s)
        self.put("scene (default)", self.j.get("scene"))

    def skins(self):
        for i, skin in enumerate(self.j.get("skins", [])):
            where = label("skins", i, skin)
            self.put_name("skins", i, skin)
            joints = skin.get("joints", [])
            self.put(f"{where} joints", [self.node(n) for n in joints])
            if "inverseBindMatrices" in skin:
                ibm = self.doc.accessor(skin["inverseBindMatrices"])
            else:
                ibm = IDENTITY * len(joints)
            self.put(f"{where} inverseBindMatrices", ibm)
            if "skeleton" in skin:
                self.put(f"{where} skeleton", self.node(skin["skeleton"]))
            self.put_extras(where, skin)

    def animations(self):
        for i, anim in enumerate(self.j.get("animations", [])):
            where = label("animations", i, anim)
            self.put_name("animations", i, anim)
            samplers = anim.get("samplers", [])
            self.put(where, len(anim.get("channels", [])))
            for channel in anim.get("channels", []):
                target = channel.get("target", {})
                node = self.node(target["node"]) if "node" in target else "<no node>"
                sampler = samplers[channel["sampler"]]
                value = {"interpolation": sampler.get("interpolation", "LINEAR"),
                         "input": self.doc.accessor(sampler["input"]),
                         "output": self.doc.accessor(sampler["output"])}
                if target.get("extensions"):
                    value["target extensions"] = target["extensions"]
                self.put(f"{where} channel {node}.{target.get('path')}", value)
            self.put_extras(where, anim)

    def root(self):
        for field in ("extensionsUsed", "extensionsRequired"):
            for name in self.j.get(field, []):
                self.put(f"{field} {name}", True)
        for name, ext in self.j.get("extensions", {}).items():
            if name == "KHR_lights_punctual":
                rest = {k: v for k, v in ext.items() if k != "lights"}
                if rest:
                    self.put(f"extensions.{name}", rest)
            else:
                self.put(f"extensions.{name}", ext)
        asset = self.j.get("asset", {})
        for field in ("version", "minVersion", "copyright"):
            if field in asset:
                self.put(f"asset.{field}", asset[field])
        self.put_extras("asset", asset)
        self.put_extras("root", self.j)

    def run(self):
        self.root()
        self.scenes()
        self.nodes()
        self.meshes()
        self.materials()
        self.textures()
        self.cameras()
        self.lights()
        self.skins()
        self.animations()
        return self.out


def features(path):
    """{feature key: value} for the glTF file at path."""
    return Extractor(load(path)).run()


def _numbers(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _diff(a, b, tolerance, where=""):
    """Where a and b differ, as a list of (path, a, b); numbers within the tolerance are equal."""
    if _numbers(a) and _numbers(b):
        return [] if abs(a - b) <= tolerance * max(1.0, abs(a)) else [(where, a, b)]
    if isinstance(a, dict) and isinstance(b, dict):
        found = []
        for k in list(a) + [k for k in b if k not in a]:
            sub = f"{where}.{k}" if where else str(k)
            if k not in b:
                found.append((sub, a[k], "<absent>"))
            elif k not in a:
                found.append((sub, "<absent>", b[k]))
            else:
                found += _diff(a[k], b[k], tolerance, sub)
        return found
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [((where + " " if where else "") + "length", len(a), len(b))]
        found = []
        for i, (x, y) in enumerate(zip(a, b)):
            found += _diff(x, y, tolerance, f"{where}[{i}]")
        return found
    same = a == b and isinstance(a, bool) == isinstance(b, bool)
    return [] if same else [(where, a, b)]


def _short(value, limit=80):
    text = value if value == "<absent>" else json.dumps(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _describe(a, b, tolerance):
    found = _diff(a, b, tolerance)
    if not found:
        return None
    where, x, y = found[0]
    prefix = f"{where}: " if where else ""
    text = f"{prefix}{_short(x)} -> {_short(y)}"
    if len(found) > 1:
        text += f" ({len(found)} values differ)"
    return text


def _ignored_addition(key):
    # Kinema's own extras never make a key (strip_extras), and it may declare extensions it uses.
    return key.startswith("extensionsUsed ")


def compare(source_path, export_path, tolerance=1e-6, animations=True):
    """Differences between a source and its export, as human-readable lines (empty: all kept)."""
    source, export = features(source_path), features(export_path)
    if not animations:
        source = {k: v for k, v in source.items() if not k.startswith("animations[")}
        export = {k: v for k, v in export.items() if not k.startswith("animations[")}
    # A renamed mesh (material, camera, ...) keeps its index: pair its features by the
    # key without the name, so the rename is one difference ("... name") rather than
    # every feature lost and added again.
    by_unnamed = {}
    for key in export:
        by_unnamed.setdefault(unnamed(key), []).append(key)
    paired = {}
    for key in source:
        if key in export:
            paired[key] = key
        else:
            candidates = [k for k in by_unnamed.get(unnamed(key), []) if k not in source]
            if len(candidates) == 1:
                paired[key] = candidates[0]
    differences = []
    for key, value in source.items():
        if key not in paired:
            differences.append(f"lost: {key}")
            continue
        change = _describe(value, export[paired[key]], tolerance)
        if change:
            differences.append(f"changed: {key}: {change}")
    matched = set(paired.values())
    for key in export:
        if key not in matched and not _ignored_addition(key):
            differences.append(f"added: {key}")
    return differences


def _summary(value):
    if isinstance(value, dict) and "values" in value and isinstance(value["values"], list):
        return f'{value.get("type", "")} x {len(value["values"])} values'
    if isinstance(value, dict) and "input" in value and "output" in value:
        return f'{value["interpolation"]}, {len(value["input"])} keys, {len(value["output"])} output values'
    if isinstance(value, list) and len(value) > 16 and all(_numbers(v) for v in value):
        return f"{len(value)} values"
    return _short(value, 120)


def main(argv=None):
    parser = argparse.ArgumentParser(description="List or compare the features of glTF files.")
    sub = parser.add_subparsers(dest="command", required=True)
    listing = sub.add_parser("list", help="print every feature of FILE")
    listing.add_argument("file")
    comparing = sub.add_parser("compare", help="print what EXPORT lost, changed or added; exit 1 if anything")
    comparing.add_argument("source")
    comparing.add_argument("export")
    comparing.add_argument("--tolerance", type=float, default=1e-6)
    comparing.add_argument("--ignore-animations", action="store_true",
                           help="leave animations out (for an export whose clips were edited)")
    args = parser.parse_args(argv)
    if args.command == "list":
        found = features(args.file)
        for key, value in found.items():
            print(f"{key}: {_summary(value)}")
        print(f"{len(found)} features")
        return 0
    differences = compare(args.source, args.export, args.tolerance, not args.ignore_animations)
    for line in differences:
        print(line)
    print(f"{len(differences)} differences")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
