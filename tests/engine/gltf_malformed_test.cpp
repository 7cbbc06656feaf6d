// Malformed and hostile glTF files: each is refused with a kinema::Error that
// names the file and the problem, without reading outside the file's folder
// or allocating what the file cannot back.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gltf_load_error.h"
#include "gltf_test_file.h"
#include "gltf_textured_quad.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {


std::string write(const std::string& name, const std::string& text, const std::string& file = "rig.gltf") {
  const std::string path = kinema_test::scratch_dir("gltf_malformed_" + name) + "/" + file;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string error_of(const GltfFile& f, const std::string& name) { return load_error(write(name, f.text())); }

json& primitive(GltfFile& f) { return f.doc["meshes"][0]["primitives"][0]; }

}  // namespace

TEST(GltfMalformed, RejectsBadJson) {
  EXPECT_NE(load_error(write("json", "{ \"asset\": { \"version\": \"2.0\" }, ")).find("not valid glTF"), std::string::npos);
}

TEST(GltfMalformed, RejectsAnAccessorRunningPastItsBufferView) {
  GltfFile f = two_joint_rig();
  f.doc["accessors"][primitive(f)["attributes"]["POSITION"].get<int>()]["count"] = 4;
  const std::string error = error_of(f, "bounds");
  EXPECT_NE(error.find("run past the end of buffer view"), std::string::npos) << error;
  EXPECT_NE(error.find("POSITION"), std::string::npos) << error;
}

TEST(GltfMalformed, RejectsABufferViewRunningPastItsBuffer) {
  GltfFile f = two_joint_rig();
  f.doc["bufferViews"][0]["byteLength"] = f.bin.size() + 4;
  EXPECT_NE(error_of(f, "view_bounds").find("bufferViews[0]"), std::string::npos);
}

// tinygltf reads an image's view without checking it (a fuzzed Fox read one
// byte past its buffer): the view is refused before tinygltf sees it.
TEST(GltfMalformed, RejectsAnImageViewRunningPastItsBuffer) {
  GltfFile f = textured_quad();
  const int view = f.doc["images"][0]["bufferView"];
  f.doc["bufferViews"][view]["byteLength"] = f.doc["bufferViews"][view]["byteLength"].get<std::size_t>() + 1;
  for (const bool binary : {false, true}) {
    const std::string path = write(binary ? "image_view_glb" : "image_view", binary ? f.glb() : f.text(),
                                   binary ? "rig.glb" : "rig.gltf");
    const std::string error = load_error(path);
    EXPECT_NE(error.find("bufferViews[" + std::to_string(view) + "]: lies outside its buffer (read as images[0].bufferView)"),
              std::string::npos)
        << error;
  }
}

TEST(GltfMalformed, RejectsAJointIndexBeyondTheSkin) {
  GltfFile f = two_joint_rig();
  primitive(f)["attributes"]["JOINTS_0"] =
      f.add_accessor(bytes_of(std::vector<std::uint8_t>{0, 0, 0, 0, 5, 0, 0, 0, 0, 0, 0, 0}), kUnsignedByte, "VEC4", 3);
  const std::string error = error_of(f, "joint_range");
  EXPECT_NE(error.find("names joint 5"), std::string::npos) << error;
}

TEST(GltfMalformed, RejectsABufferUriLeavingTheFolder) {
  const GltfFile f = two_joint_rig();
  const std::string dir = kinema_test::scratch_dir("gltf_malformed_outside");
  std::filesystem::create_directories(dir + "/inner");
  std::ofstream(dir + "/outside.bin", std::ios::binary) << f.bin;  // exists, and must not be read
  f.write_gltf(dir + "/inner/rig.gltf", "../outside.bin");
  const std::string error = load_error(dir + "/inner/rig.gltf");
  EXPECT_NE(error.find("outside the file's folder"), std::string::npos) << error;
}

TEST(GltfMalformed, RejectsAnAbsoluteBufferUri) {
  const GltfFile f = two_joint_rig();
  const std::string dir = kinema_test::scratch_dir("gltf_malformed_absolute");
  std::ofstream(dir + "/rig.bin", std::ios::binary) << f.bin;
  f.write_gltf(dir + "/rig.gltf", std::filesystem::absolute(dir + "/rig.bin").string());
  const std::string error = load_error(dir + "/rig.gltf");
  EXPECT_NE(error.find("absolute path"), std::string::npos) << error;
}

TEST(GltfMalformed, RejectsAMissingExternalBuffer) {
  const GltfFile f = two_joint_rig();
  const std::string dir = kinema_test::scratch_dir("gltf_malformed_missing");
  f.write_gltf(dir + "/rig.gltf", "missing.bin");
  const std::string error = load_error(dir + "/rig.gltf");
  EXPECT_NE(error.find("missing.bin"), std::string::npos) << error;
}

TEST(GltfMalformed, RejectsAnAbsurdAccessorCountBeforeAllocating) {
  GltfFile f = two_joint_rig();
  f.doc["accessors"][primitive(f)["attributes"]["POSITION"].get<int>()]["count"] = 4000000000ull;
  EXPECT_NE(error_of(f, "absurd_count").find("count 4000000000"), std::string::npos);
}

TEST(GltfMalformed, RejectsAnAbsurdCountWithoutABufferView) {
  GltfFile f = two_joint_rig();
  f.doc["accessors"][primitive(f)["attributes"]["POSITION"].get<int>()].erase("bufferView");
  f.doc["accessors"][primitive(f)["attributes"]["POSITION"].get<int>()]["count"] = 4000000000ull;
  EXPECT_NE(error_of(f, "absurd_zeros").find("no buffer view"), std::string::npos);
}

TEST(GltfMalformed, RejectsNanInAnInverseBindMatrix) {
  GltfFile f = two_joint_rig();
  std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1};
  ibm[28] = std::numeric_limits<float>::quiet_NaN();
  f.doc["skins"][0]["inverseBindMatrices"] = f.floats(ibm, "MAT4", 16);
  const std::string error = error_of(f, "nan_ibm");
  EXPECT_NE(error.find("not finite"), std::string::npos) << error;
  EXPECT_NE(error.find("inverseBindMatrices"), std::string::npos) << error;
}

TEST(GltfMalformed, RejectsASingularInverseBindMatrix) {
  GltfFile f = two_joint_rig();
  std::vector<float> ibm(32, 0.0f);
  ibm[15] = ibm[31] = 1.0f;  // affine, with a zero linear part
  f.doc["skins"][0]["inverseBindMatrices"] = f.floats(ibm, "MAT4", 16);
  EXPECT_NE(error_of(f, "singular_ibm").find("is singular"), std::string::npos);
}

TEST(GltfMalformed, RejectsANodeParentCycle) {
  GltfFile f = two_joint_rig();
  f.doc["nodes"][1]["children"] = {0};
  const std::string error = error_of(f, "cycle");
  EXPECT_NE(error.find("parent cycle"), std::string::npos) << error;
}

TEST(GltfMalformed, RejectsANodeWithTwoParents) {
  GltfFile f = two_joint_rig();
  f.doc["nodes"][2]["children"] = {1};
  EXPECT_NE(error_of(f, "two_parents").find("more than one parent"), std::string::npos);
}

TEST(GltfMalformed, RejectsNonIncreasingAnimationTimes) {
  GltfFile f = two_joint_rig();
  add_channel(f, 0, "translation", "LINEAR", {0, 1, 1}, {0, 0, 0, 1, 0, 0, 2, 0, 0});
  const std::string error = error_of(f, "times");
  EXPECT_NE(error.find("strictly increasing"), std::string::npos) << error;
}

TEST(GltfMalformed, RejectsNanInAKeyframe) {
  GltfFile f = two_joint_rig();
  add_channel(f, 0, "translation", "LINEAR", {0, 1}, {0, 0, 0, std::numeric_limits<float>::infinity(), 0, 0});
  EXPECT_NE(error_of(f, "nan_key").find("not finite"), std::string::npos);
}

TEST(GltfMalformed, RejectsAnOutputCountNotMatchingTheTimes) {
  GltfFile f = two_joint_rig();
  add_channel(f, 0, "translation", "CUBICSPLINE", {0, 1}, {0, 0, 0, 1, 0, 0});
  EXPECT_NE(error_of(f, "cubic_count").find("CUBICSPLINE needs 3 per key"), std::string::npos);
}

TEST(GltfMalformed, RejectsAnUnknownInterpolation) {
  GltfFile f = two_joint_rig();
  add_channel(f, 0, "translation", "BEZIER", {0, 1}, {0, 0, 0, 1, 0, 0});
  EXPECT_NE(error_of(f, "interpolation").find("BEZIER"), std::string::npos);
}

TEST(GltfMalformed, RejectsAWeightsAccessorOfTheWrongType) {
  GltfFile f = two_joint_rig();
  primitive(f)["attributes"]["WEIGHTS_0"] = f.floats({1, 0, 0, 1, 0, 0, 1, 0, 0}, "VEC3", 3);
  EXPECT_NE(error_of(f, "weights_type").find("type is VEC3, expected VEC4"), std::string::npos);
}

TEST(GltfMalformed, RejectsUnnormalizedByteWeights) {
  GltfFile f = two_joint_rig();
  primitive(f)["attributes"]["WEIGHTS_0"] = f.add_accessor(std::string(12, '\1'), kUnsignedByte, "VEC4", 3);
  EXPECT_NE(error_of(f, "weights_normalized").find("must be normalized"), std::string::npos);
}

TEST(GltfMalformed, RejectsAnInfluenceSetWithoutItsPartner) {
  GltfFile f = two_joint_rig();
  primitive(f)["attributes"]["WEIGHTS_1"] = primitive(f)["attributes"]["WEIGHTS_0"];
  EXPECT_NE(error_of(f, "unpaired").find("WEIGHTS_1"), std::string::npos);
}

TEST(GltfMalformed, RejectsLinePrimitives) {
  GltfFile f = two_joint_rig();
  primitive(f)["mode"] = 1;
  EXPECT_NE(error_of(f, "lines").find("triangle meshes only"), std::string::npos);
}

TEST(GltfMalformed, RejectsAFileWithNoMesh) {
  GltfFile f = two_joint_rig();
  f.doc["nodes"][2].erase("mesh");
  EXPECT_NE(error_of(f, "no_mesh").find("no mesh"), std::string::npos);
}

// Draco and meshopt decode (gltf_meshopt_test, compressed_gltf_test); an
// extension that changes what the meshes are and that Kinema cannot honour is
// refused by name.
TEST(GltfMalformed, RejectsARequiredGeometryExtensionItCannotHonour) {
  GltfFile f = two_joint_rig();
  f.doc["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  f.doc["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
  const std::string error = error_of(f, "instancing");
  EXPECT_NE(error.find("extensionsRequired[0]: requires extension EXT_mesh_gpu_instancing, which Kinema does not support"),
            std::string::npos)
      << error;
}

TEST(GltfMalformed, RejectsATruncatedGlb) {
  const std::string glb = two_joint_rig().glb();
  const std::string error = load_error(write("truncated", glb.substr(0, glb.size() - 10), "rig.glb"));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
}

TEST(GltfMalformed, RejectsAGlbWhoseBinChunkOverrunsTheFile) {
  std::string glb = two_joint_rig().glb();
  std::uint32_t json_length;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const std::uint32_t too_long = static_cast<std::uint32_t>(glb.size());  // claims more than the file holds
  std::memcpy(&glb[20 + json_length], &too_long, 4);
  EXPECT_NE(load_error(write("bin_overrun", glb, "rig.glb")).find("BIN chunk runs past"), std::string::npos);
}
