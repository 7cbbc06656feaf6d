// EXT_meshopt_compression on the project's own morph rig (assets/morph),
// encoded here with meshoptimizer's encoders, which are lossless at the byte
// level when no filter is used: the compressed file must load as exactly the
// model the plain file gives, pose for pose. Malformed streams, modes,
// counts, strides and fallback views are refused with errors that name them.
// The export's own --compress meshopt must load as exactly its plain export.
// (Files from another encoder, gltf-transform, with filters and quantization,
// are checked on the shared rigs in tests/gpu/compressed_gltf_test.cpp.)
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "gltf_load_error.h"
#include "gltf_test_file.h"
#include "kinema/document/opened_file.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/error.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {

GltfFile read_blob() {
  GltfFile f;
  f.doc = json::parse(read_all(kinema_test::source_path("assets/morph/blob.gltf")));
  const std::string uri = f.doc["buffers"][0]["uri"];
  f.bin = base64_decode(uri.substr(uri.find(',') + 1));
  f.doc.erase("buffers");
  return f;
}

// The same file with every buffer view (but those whose length is not a
// multiple of 4) compressed: triangle indices in TRIANGLES mode, the rest as
// ATTRIBUTES of their stride (4 bytes when they have none). The compressed
// streams lie in buffer 0; buffer 1 is the fallback, which holds no data.
struct MeshoptFile {
  json doc;
  std::string bin;
  std::size_t fallback_bytes = 0;

  std::string glb() const {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()}},
                                {{"byteLength", fallback_bytes}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
    std::string j = d.dump(), b = bin;
    while (j.size() % 4) j += ' ';
    while (b.size() % 4) b += '\0';
    auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    return "glTF" + u32(2) + u32(static_cast<std::uint32_t>(12 + 8 + j.size() + 8 + b.size())) +
           u32(static_cast<std::uint32_t>(j.size())) + "JSON" + j + u32(static_cast<std::uint32_t>(b.size())) +
           std::string("BIN\0", 4) + b;
  }
};

MeshoptFile meshopt_compressed(const GltfFile& plain) {
  MeshoptFile out;
  out.doc = plain.doc;
  std::set<int> index_views;
  for (const json& mesh : plain.doc["meshes"])
    for (const json& primitive : mesh["primitives"])
      if (primitive.contains("indices")) index_views.insert(plain.doc["accessors"][primitive["indices"].get<int>()]["bufferView"].get<int>());
  std::string kept = plain.bin;  // uncompressed views stay where they were
  for (std::size_t v = 0; v < out.doc["bufferViews"].size(); ++v) {
    json& view = out.doc["bufferViews"][v];
    const std::size_t offset = view.value("byteOffset", 0), length = view["byteLength"];
    const std::string bytes = plain.bin.substr(offset, length);
    const int accessor_component = [&] {
      for (const json& a : plain.doc["accessors"])
        if (a.value("bufferView", -1) == static_cast<int>(v)) return a["componentType"].get<int>();
      return 0;
    }();
    std::vector<unsigned char> stream;
    json meshopt;
    if (index_views.count(static_cast<int>(v)) && (accessor_component == kUnsignedInt || accessor_component == kUnsignedShort)) {
      const std::size_t size = accessor_component == kUnsignedInt ? 4 : 2, count = length / size;
      std::vector<unsigned int> indices(count);
      for (std::size_t k = 0; k < count; ++k) {
        indices[k] = 0;
        std::memcpy(&indices[k], bytes.data() + k * size, size);
      }
      stream.resize(meshopt_encodeIndexBufferBound(count, count));
      stream.resize(meshopt_encodeIndexBuffer(stream.data(), stream.size(), indices.data(), count));
      meshopt = {{"mode", "TRIANGLES"}, {"byteStride", size}, {"count", count}};
    } else if (length % 4 == 0) {
      const std::size_t stride = view.value("byteStride", 4), count = length / stride;
      stream.resize(meshopt_encodeVertexBufferBound(count, stride));
      stream.resize(meshopt_encodeVertexBuffer(stream.data(), stream.size(), bytes.data(), count, stride));
      meshopt = {{"mode", "ATTRIBUTES"}, {"byteStride", stride}, {"count", count}};
    } else {
      continue;
    }
    while (kept.size() % 4) kept.push_back('\0');
    meshopt["buffer"] = 0;
    meshopt["byteOffset"] = kept.size();
    meshopt["byteLength"] = stream.size();
    kept.append(reinterpret_cast<const char*>(stream.data()), stream.size());
    view["buffer"] = 1;
    view["byteOffset"] = out.fallback_bytes;
    out.fallback_bytes += (length + 3) / 4 * 4;
    view["extensions"] = {{"EXT_meshopt_compression", meshopt}};
  }
  out.bin = kept;
  out.doc["extensionsUsed"] = {"EXT_meshopt_compression"};
  out.doc["extensionsRequired"] = {"EXT_meshopt_compression"};
  return out;
}

std::string write(const std::string& name, const std::string& bytes, const std::string& file = "rig.glb") {
  const std::string path = kinema_test::scratch_dir("gltf_meshopt_" + name) + "/" + file;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The same mesh, skin, morph targets and clips, posed to the bit.
void expect_same_model(const kinema::Model& a, const kinema::Model& b) {
  EXPECT_EQ(a.V, b.V);
  EXPECT_EQ(a.F, b.F);
  EXPECT_EQ(a.N, b.N);
  EXPECT_EQ(a.skin.weights, b.skin.weights);
  EXPECT_EQ(a.skin.bones(), b.skin.bones());
  ASSERT_EQ(a.morphs.size(), b.morphs.size());
  ASSERT_EQ(a.clips.size(), b.clips.size());
  for (std::size_t c = 0; c < a.clips.size(); ++c)
    for (const double t : {0.0, 0.37, 0.81, 1.5}) {
      Eigen::MatrixXd ua, ub;
      kinema::posed_mesh(a, kinema::model_pose_at(a, static_cast<int>(c), t), kinema::SkinningMethod::Lbs, ua, nullptr);
      kinema::posed_mesh(b, kinema::model_pose_at(b, static_cast<int>(c), t), kinema::SkinningMethod::Lbs, ub, nullptr);
      EXPECT_EQ(ua, ub) << "clip " << c << " at " << t;
    }
}

// The first compressed view's extension object.
json& first_meshopt(MeshoptFile& f, const std::string& mode) {
  for (json& view : f.doc["bufferViews"])
    if (view.contains("extensions") && view["extensions"]["EXT_meshopt_compression"]["mode"] == mode)
      return view["extensions"]["EXT_meshopt_compression"];
  throw std::runtime_error("no " + mode + " view");
}

}  // namespace

TEST(GltfMeshopt, LoadsAsExactlyThePlainFile) {
  const GltfFile plain = read_blob();
  const MeshoptFile compressed = meshopt_compressed(plain);
  ASSERT_GT(compressed.fallback_bytes, plain.bin.size() / 2);  // most of the data went through the codec
  const kinema::Model a = kinema::load_gltf(write("plain", plain.glb()));
  const kinema::Model b = kinema::load_gltf(write("compressed", compressed.glb()));
  ASSERT_FALSE(a.clips.empty());
  expect_same_model(a, b);
}

TEST(GltfMeshopt, ExportWritesThePlainFile) {
  const std::string source = write("export", meshopt_compressed(read_blob()).glb());
  const kinema::Model model = kinema::load_gltf(source);
  kinema::GltfExportJob job;
  job.model = &model;
  job.source = source;
  job.binary = true;
  for (std::size_t c = 0; c < model.clips.size(); ++c) job.clips.push_back(static_cast<int>(c));
  job.Run();
  EXPECT_EQ(job.bytes.find("EXT_meshopt_compression"), std::string::npos);
  const std::string out = write("export_out", job.bytes, "out.glb");
  const kinema::Model back = kinema::load_gltf(out);
  EXPECT_EQ(back.V, model.V);
  EXPECT_EQ(back.skin.weights, model.skin.weights);
}

TEST(GltfMeshopt, RefusesACorruptStream) {
  MeshoptFile f = meshopt_compressed(read_blob());
  json& meshopt = first_meshopt(f, "ATTRIBUTES");
  f.bin[meshopt["byteOffset"].get<std::size_t>()] = '\x77';  // the header byte meshoptimizer checks
  const std::string error = load_error(write("corrupt", f.glb()));
  EXPECT_NE(error.find("EXT_meshopt_compression: the meshopt ATTRIBUTES stream is malformed"), std::string::npos) << error;
}

TEST(GltfMeshopt, RefusesATruncatedStream) {
  MeshoptFile f = meshopt_compressed(read_blob());
  json& meshopt = first_meshopt(f, "TRIANGLES");
  meshopt["byteLength"] = meshopt["byteLength"].get<std::size_t>() / 2;
  const std::string error = load_error(write("truncated", f.glb()));
  EXPECT_NE(error.find("TRIANGLES stream is malformed"), std::string::npos) << error;
}

TEST(GltfMeshopt, RefusesAnUnknownModeOrFilter) {
  MeshoptFile f = meshopt_compressed(read_blob());
  first_meshopt(f, "ATTRIBUTES")["mode"] = "VERTICES";
  EXPECT_NE(load_error(write("mode", f.glb())).find("\"VERTICES\" is not ATTRIBUTES, TRIANGLES or INDICES"), std::string::npos);
  MeshoptFile g = meshopt_compressed(read_blob());
  first_meshopt(g, "ATTRIBUTES")["filter"] = "WAVELET";
  EXPECT_NE(load_error(write("filter", g.glb())).find("\"WAVELET\" is not NONE, OCTAHEDRAL"), std::string::npos);
}

TEST(GltfMeshopt, RefusesAFilterOnTheWrongStride) {
  MeshoptFile f = meshopt_compressed(read_blob());
  json& meshopt = first_meshopt(f, "ATTRIBUTES");
  ASSERT_NE(meshopt["byteStride"], 8);
  meshopt["filter"] = "QUATERNION";
  const std::string error = load_error(write("quaternion", f.glb()));
  EXPECT_NE(error.find("byteStride: must be 8 for the QUATERNION filter"), std::string::npos) << error;
}

TEST(GltfMeshopt, RefusesMoreElementsThanTheViewHolds) {
  MeshoptFile f = meshopt_compressed(read_blob());
  json& meshopt = first_meshopt(f, "ATTRIBUTES");
  meshopt["count"] = meshopt["count"].get<std::size_t>() + 1;
  const std::string error = load_error(write("count", f.glb()));
  EXPECT_NE(error.find("do not fit the"), std::string::npos) << error;
}

TEST(GltfMeshopt, RefusesAStrideTheCodecCannotTake) {
  MeshoptFile f = meshopt_compressed(read_blob());
  json& meshopt = first_meshopt(f, "ATTRIBUTES");
  meshopt["byteStride"] = 6;
  meshopt["count"] = 1;
  const std::string error = load_error(write("stride", f.glb()));
  EXPECT_NE(error.find("byteStride: must be a multiple of 4 from 4 to 256"), std::string::npos) << error;
}

TEST(GltfMeshopt, RefusesAnUncompressedViewInTheFallbackBuffer) {
  MeshoptFile f = meshopt_compressed(read_blob());
  for (json& view : f.doc["bufferViews"])
    if (view.contains("extensions")) {
      view.erase("extensions");
      break;
    }
  const std::string error = load_error(write("fallback", f.glb()));
  EXPECT_NE(error.find("lies in a meshopt fallback buffer, which holds no data"), std::string::npos) << error;
}

TEST(GltfMeshopt, RefusesAStreamOutsideItsBuffer) {
  MeshoptFile f = meshopt_compressed(read_blob());
  first_meshopt(f, "ATTRIBUTES")["byteOffset"] = f.bin.size();
  const std::string error = load_error(write("outside", f.glb()));
  EXPECT_NE(error.find("EXT_meshopt_compression: lies outside its buffer"), std::string::npos) << error;
}

// `kinema export --compress meshopt`: the file is smaller and loads as
// exactly the plain export, from a glTF source and rebuilt from a course rig.
TEST(GltfMeshopt, CompressedExportLoadsAsExactlyThePlainExport) {
  const std::string dir = kinema_test::scratch_dir("gltf_meshopt_compressed_export");
  for (const std::string& input : {kinema_test::source_path("assets/morph/blob.gltf"),
                                   kinema_test::source_path("assets/default/figure.json")}) {
    SCOPED_TRACE(input);
    const kinema::Model model = kinema::load_model(input);
    std::vector<int> clips;
    for (std::size_t c = 0; c < model.clips.size(); ++c) clips.push_back(static_cast<int>(c));
    const std::string source = kinema::gltf_export_source(model, "");
    for (const char* extension : {".glb", ".gltf"}) {
      const std::string plain = dir + "/plain" + extension, packed = dir + "/packed" + extension;
      kinema::export_gltf(model, clips, 30.0, plain, source);
      kinema::export_gltf(model, clips, 30.0, packed, source, kinema::GltfCompression::Meshopt);
      EXPECT_LT(std::filesystem::file_size(packed), std::filesystem::file_size(plain) / 2);
      EXPECT_NE(read_all(packed).find("EXT_meshopt_compression"), std::string::npos);
      expect_same_model(kinema::load_gltf(plain), kinema::load_gltf(packed));
    }
  }
}

TEST(GltfMeshopt, RefusesAViewFarLargerThanItsStreamCanDecodeTo) {
  MeshoptFile f = meshopt_compressed(read_blob());
  for (json& view : f.doc["bufferViews"])
    if (view.contains("extensions") && view["extensions"]["EXT_meshopt_compression"]["mode"] == "ATTRIBUTES") {
      view["byteLength"] = std::size_t(1) << 30;  // a GiB from a few hundred bytes
      view["byteOffset"] = f.fallback_bytes;
      f.fallback_bytes += std::size_t(1) << 30;
      break;
    }
  const std::string error = load_error(write("ratio", f.glb()));
  EXPECT_NE(error.find("more than meshopt decodes from it"), std::string::npos) << error;
}
