// Hostile sizes (issue 9, item 4): a file claiming 10^12 vertices, a glTF
// accessor past its buffer, a 1 GB line, JSON nesting 10^6 deep, a .kinema
// with 10^7 keys. Each must end in a kinema::Error, not a bad_alloc, a crash
// or a stack overflow, and quickly: the bound of one second is far above the
// milliseconds these take, so it only catches a reader that reads or builds
// what the file claims. The 1 GB files are sparse (no disk is written).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "kinema/document/document_file.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/offline/read_dmat.h"
#include "kinema/offline/read_ply.h"
#include "kinema/runtime/error.h"
#include "test_assets.h"

namespace {

using kinema::Error;
namespace fs = std::filesystem;

// Runs f, which must throw a kinema::Error within a second; returns its message.
template <class F>
std::string clean_error_within_a_second(F f) {
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    message = e.what();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 1.0) << message;
  return message;
}

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A file that starts with `head` and runs on as zeros to `size` bytes, sparse.
std::string sparse_file(const std::string& path, const std::string& head, std::uintmax_t size) {
  write(path, head);
  fs::resize_file(path, size);
  return path;
}

constexpr std::uintmax_t kGiB = std::uintmax_t(1) << 30;

std::string nested_arrays(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

std::shared_ptr<const kinema::Model> default_rig() {
  static const auto rig =
      std::make_shared<const kinema::Model>(kinema::load_course_rig(kinema_test::source_path("assets/default/figure.json")));
  return rig;
}

nlohmann::json seed_gltf() {
  std::ifstream in(kinema_test::source_path("fuzz/seeds/gltf/triangle.gltf"));
  return nlohmann::json::parse(in);
}

TEST(InputLimits, APlyClaimingATrillionVerticesFailsWithoutAllocatingThem) {
  const std::string message = clean_error_within_a_second([] {
    Eigen::MatrixXd V;
    Eigen::MatrixXi F;
    kinema::parse_ply("huge.ply",
                      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n" + std::string(12, '\0'),
                      V, F);
  });
  EXPECT_NE(message.find("huge.ply"), std::string::npos) << message;
}

TEST(InputLimits, ADmatClaimingATrillionWeightsFailsWithoutAllocatingThem) {
  const std::string message = clean_error_within_a_second([] {
    Eigen::MatrixXd W;
    kinema::parse_dmat("huge.dmat", "1000000 1000000\n0.5\n", W);
  });
  EXPECT_NE(message.find("huge.dmat"), std::string::npos) << message;
}

TEST(InputLimits, AGltfAccessorClaimingATrillionElementsOrRunningPastItsBufferFails) {
  const std::string dir = kinema_test::scratch_dir("input_limits_gltf_accessor");
  for (const double count : {1e12, 4.0}) {  // the buffer view holds 3 positions
    nlohmann::json gltf = seed_gltf();
    gltf["accessors"][0]["count"] = count;
    const std::string path = write(dir + "/accessor.gltf", gltf.dump());
    const std::string message = clean_error_within_a_second([&] { kinema::load_gltf(path); });
    EXPECT_NE(message.find("accessor.gltf"), std::string::npos) << message;
  }
}

TEST(InputLimits, APlyWhoseHeaderIsOneGigabyteLineFailsBeforeReadingIt) {
  const std::string path = sparse_file(kinema_test::scratch_dir("input_limits_ply_line") + "/line.ply",
                                       "ply\nformat ascii 1.0\ncomment ", kGiB);
  const std::string message = clean_error_within_a_second([&] {
    Eigen::MatrixXd V;
    Eigen::MatrixXi F;
    kinema::read_ply(path, V, F);
  });
  EXPECT_NE(message.find("without an end_header"), std::string::npos) << message;
}

TEST(InputLimits, JsonFilesOfOneGigabyteLineFailBeforeReadingThem) {
  const std::string dir = kinema_test::scratch_dir("input_limits_json_line");
  const std::string rig = sparse_file(dir + "/rig.json", "{\"bones\": \"", kGiB);
  const std::string gltf = sparse_file(dir + "/big.gltf", "{\"asset\": \"", kGiB);
  const std::string doc = sparse_file(dir + "/big.kinema", "{\"format\": \"", kGiB);
  for (const auto& message : {clean_error_within_a_second([&] { kinema::load_course_rig(rig); }),
                              clean_error_within_a_second([&] { kinema::load_gltf(gltf); }),
                              clean_error_within_a_second([&] { kinema::open_document(doc); })})
    EXPECT_NE(message.find("more than the limit"), std::string::npos) << message;
}

TEST(InputLimits, ReadersOfBinaryFilesRefuseFilesPastTheInputLimitBeforeReadingThem) {
  const std::string dir = kinema_test::scratch_dir("input_limits_binary_size");
  const std::string glb = sparse_file(dir + "/big.glb", "glTF", 2 * kGiB + 1);
  const std::string dmat = sparse_file(dir + "/big.dmat", "1 1\n", 2 * kGiB + 1);
  for (const auto& message : {clean_error_within_a_second([&] { kinema::load_gltf(glb); }),
                              clean_error_within_a_second([&] {
                                Eigen::MatrixXd W;
                                kinema::read_dmat(dmat, W);
                              })})
    EXPECT_NE(message.find("more than the limit"), std::string::npos) << message;
}

TEST(InputLimits, JsonNestedAMillionDeepFailsInEveryJsonReader) {
  const std::string dir = kinema_test::scratch_dir("input_limits_nesting");
  const std::string deep = nested_arrays(1000000);
  const std::string rig = write(dir + "/rig.json", "{\"bones\": " + deep + "}");
  nlohmann::json gltf = seed_gltf();
  gltf["extras"] = "DEEP";
  std::string gltf_text = gltf.dump();
  gltf_text.replace(gltf_text.find("\"DEEP\""), 6, deep);
  const std::string gltf_path = write(dir + "/deep.gltf", gltf_text);
  const auto doc_rig = default_rig();
  for (const auto& message : {
           clean_error_within_a_second([&] { kinema::load_course_rig(rig); }),
           clean_error_within_a_second([&] { kinema::load_gltf(gltf_path); }),
           clean_error_within_a_second([&] {
             kinema::Document doc = kinema::make_document(doc_rig);
             kinema::document_from_json("{\"format\": \"kinema-document\", \"extra\": " + deep + "}", "deep.kinema", doc);
           })})
    EXPECT_NE(message.find("nests deeper than"), std::string::npos) << message;
}

TEST(InputLimits, AKinemaDocumentWithTenMillionKeysFailsWithoutParsingThem) {
  std::string thousand_keys;
  for (int k = 0; k < 1000; ++k) thousand_keys += "{\"t\":0,\"xzx\":[0,0,0]},";
  std::string keys;
  keys.reserve(thousand_keys.size() * 10000);
  for (int k = 0; k < 10000; ++k) keys += thousand_keys;
  keys.pop_back();
  const auto rig = default_rig();
  const std::string text = "{\"format\": \"kinema-document\", \"version\": 2, \"clips\": [{\"name\": \"c\", \"length\": 1, "
                           "\"source\": null, \"tracks\": [{\"bone\": 0, \"interpolation\": \"linear\", \"keys\": [" +
                           keys + "]}]}]}";
  const std::string message = clean_error_within_a_second([&] {
    kinema::Document doc = kinema::make_document(rig);
    kinema::document_from_json(text, "keys.kinema", doc);
  });
  EXPECT_NE(message.find("more than"), std::string::npos) << message;
}

}  // namespace
