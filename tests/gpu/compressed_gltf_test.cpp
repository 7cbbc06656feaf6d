// Compressed glTF from another encoder: gltf-transform's Draco and meshopt
// versions (its default settings, which quantize) of every shared glTF rig
// and of the project's morph rig pose as the originals, on the CPU and in the
// compute shader, within the codecs' quantization:
//   - Draco: positions on 14 bits, weights and other attributes on 12
//     (a step of 2^-14 of the extent is 6e-5; measured at most 4.8e-5 of the
//     size): 1e-4 of the size
//   - meshopt: positions on 14 bits, weights on 8, rotations on 16-bit
//     quaternions (measured at most 6.4e-4 of the size): 1e-3 of the size
// Draco may merge and reorder vertices, so each compressed vertex is matched
// to the original vertex nearest to it in position and texture coordinate at
// the first pose, and compared with it at 20 times of every clip. The GPU
// pose of the compressed file is compared with its CPU pose (1e-6 of the
// size, SPEC §4). Every compressed file exports as plain glTF that the
// Khronos validator passes; a corrupt Draco stream is refused by name. And
// Kinema's own `export --compress meshopt`, decoded by gltf-transform, holds
// exactly the plain export's mesh and skin.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <map>

#include "gltf_transform.h"
#include "gltf_validator.h"
#include "kinema/document/opened_file.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/error.h"
#include "test_assets.h"
#include "validated_gpu_test.h"

namespace {

struct Rig {
  const char* name;
  std::string path;  // empty: a shared asset that is missing
};

std::vector<Rig> rigs() {
  std::vector<Rig> out = {{"blob", kinema_test::source_path("assets/morph/blob.gltf")}};
  for (const char* shared : {"gltf/Fox/Fox.glb", "gltf/RiggedFigure/RiggedFigure.gltf",
                             "gltf/RiggedSimple/RiggedSimple.gltf", "gltf/SimpleSkin/SimpleSkin.gltf"}) {
    const std::string path = kinema_test::shared_asset(shared);
    out.push_back({shared, std::filesystem::exists(path) ? path : ""});
  }
  return out;
}

// The compressed files, made once for the whole suite: codec -> rig -> file.
std::map<std::string, std::map<std::string, std::string>>& compressed_files() {
  static std::map<std::string, std::map<std::string, std::string>> files;
  return files;
}

void pose(const kinema::Model& m, int clip, double t, Eigen::MatrixXd& U) {
  kinema::posed_mesh(m, clip < 0 ? kinema::model_pose_at(m, -1, 0.0) : kinema::model_pose_at(m, clip, t),
                     kinema::SkinningMethod::Lbs, U, nullptr);
}

// For each vertex of b, the vertex of a nearest to it in (position, uv·size).
std::vector<int> match(const Eigen::MatrixXd& A, const Eigen::MatrixXd& uv_a, const Eigen::MatrixXd& B,
                       const Eigen::MatrixXd& uv_b, double size) {
  std::vector<int> nearest(B.rows(), -1);
  for (Eigen::Index j = 0; j < B.rows(); ++j) {
    double best = INFINITY;
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      double d = (A.row(i) - B.row(j)).squaredNorm();
      if (uv_a.rows() && uv_b.rows()) d += (uv_a.row(i) - uv_b.row(j)).squaredNorm() * size * size;
      if (d < best) best = d, nearest[j] = static_cast<int>(i);
    }
  }
  return nearest;
}

class CompressedGltf : public kinema_test::ValidatedGpuTest {
 protected:
  static void SetUpTestSuite() {
    if (!kinema_test::gltf_transform_present()) return;
    // ctest runs each test in its own process, two at a time: the files are
    // made once per build folder (under a temporary name, then renamed, so a
    // process never reads one half written) and reused after.
    const std::filesystem::path dir = std::filesystem::path(KINEMA_BINARY_DIR) / "test-scratch" / "compressed_gltf_files";
    std::filesystem::create_directories(dir);
    for (const char* codec : {"draco", "meshopt"})
      for (const Rig& rig : rigs()) {
        if (rig.path.empty()) continue;
        const std::string stem = std::filesystem::path(rig.path).stem().string() + "." + codec;
        const std::string out = (dir / (stem + ".glb")).string();
        if (!std::filesystem::exists(out)) {
          const std::string part = (dir / (stem + ".part" + std::to_string(getpid()) + ".glb")).string();
          const kinema_test::CliResult made = kinema_test::gltf_transform(codec, rig.path, part);
          if (made.status != 0) {
            std::cerr << "gltf-transform " << codec << " " << rig.path << " failed:\n" << made.output << "\n";
            continue;
          }
          std::filesystem::rename(part, out);
        }
        compressed_files()[codec][rig.name] = out;
      }
  }

  // Every rig's compressed file poses as the original, CPU and GPU.
  void expect_poses_as_original(const std::string& codec, double tolerance) {
    for (const Rig& rig : rigs()) {
      if (rig.path.empty()) {
        if (kinema_test::in_ci()) ADD_FAILURE() << "missing third-party test asset " << rig.name;
        continue;
      }
      SCOPED_TRACE(std::string(rig.name) + " through " + codec);
      ASSERT_TRUE(compressed_files()[codec].count(rig.name)) << "gltf-transform made no file (see stderr)";
      const std::string path = compressed_files()[codec][rig.name];
      const kinema::Model original = kinema::load_gltf(rig.path);
      const kinema::Model model = kinema::load_gltf(path);
      ASSERT_EQ(model.skeleton.size(), original.skeleton.size());
      ASSERT_EQ(model.clips.size(), original.clips.size());
      ASSERT_EQ(model.morphs.size(), original.morphs.size());
      const double size = original.skin.size;
      Eigen::MatrixXd A, B;
      pose(original, original.clips.empty() ? -1 : 0, 0.0, A);
      pose(model, model.clips.empty() ? -1 : 0, 0.0, B);
      const std::vector<int> nearest = match(A, original.UV, B, model.UV, size);

      kinema::gpu::GpuSkinner skinner(*context);
      skinner.upload_model(model);
      double cpu_worst = 0.0, gpu_worst = 0.0;
      const int clips = static_cast<int>(std::max<std::size_t>(1, original.clips.size()));
      for (int c = 0; c < clips; ++c) {
        const bool animated = !original.clips.empty();
        const double start = animated ? original.clips[c].start() : 0.0, end = animated ? original.clips[c].end() : 0.0;
        for (int k = 0; k < 20; ++k) {
          const double t = start + (end - start) * k / 19.0;
          pose(original, animated ? c : -1, t, A);
          pose(model, animated ? c : -1, t, B);
          for (Eigen::Index j = 0; j < B.rows(); ++j) cpu_worst = std::max(cpu_worst, (A.row(nearest[j]) - B.row(j)).norm());
          const kinema::ModelPose posed = animated ? kinema::model_pose_at(model, c, t) : kinema::model_pose_at(model, -1, 0.0);
          skinner.update_morph_weights(posed.morphs);
          skinner.skin(posed.T);
          std::vector<float> positions, normals;
          skinner.read_back(positions, normals);
          for (Eigen::Index j = 0; j < B.rows(); ++j)
            gpu_worst = std::max(gpu_worst, (Eigen::Vector3d(positions[3 * j], positions[3 * j + 1], positions[3 * j + 2]) -
                                             B.row(j).transpose()).norm());
        }
      }
      std::cout << rig.name << " " << codec << ": " << B.rows() << " of " << A.rows() << " vertices, from the original "
                << cpu_worst / size << " of the size, GPU from CPU " << gpu_worst / size << "\n";
      EXPECT_LE(cpu_worst, tolerance * size);
      EXPECT_LE(gpu_worst, 1e-6 * size);
    }
  }
};

}  // namespace

TEST_F(CompressedGltf, DracoPosesAsTheOriginal) {
  REQUIRE_GLTF_TRANSFORM();
  expect_poses_as_original("draco", 1e-4);
}

TEST_F(CompressedGltf, MeshoptPosesAsTheOriginal) {
  REQUIRE_GLTF_TRANSFORM();
  expect_poses_as_original("meshopt", 1e-3);
}

TEST_F(CompressedGltf, ExportsAsPlainGltfTheValidatorPasses) {
  REQUIRE_GLTF_TRANSFORM();
  REQUIRE_VALIDATOR();
  std::vector<std::string> outputs;
  for (const auto& [codec, files] : compressed_files())
    for (const auto& [rig, path] : files) {
      const kinema::Model model = kinema::load_gltf(path);
      kinema::GltfExportJob job;
      job.model = &model;
      job.source = path;
      job.binary = true;
      for (std::size_t c = 0; c < model.clips.size(); ++c) job.clips.push_back(static_cast<int>(c));
      job.Run();
      EXPECT_EQ(job.bytes.find("KHR_draco_mesh_compression"), std::string::npos) << path;
      EXPECT_EQ(job.bytes.find("EXT_meshopt_compression"), std::string::npos) << path;
      const std::string out = kinema_test::scratch_dir("compressed_gltf_export_" + codec + "_" +
                                                       std::filesystem::path(path).stem().string()) + "/plain.glb";
      std::ofstream(out, std::ios::binary) << job.bytes;
      outputs.push_back(out);
    }
  ASSERT_FALSE(outputs.empty());
  const kinema_test::CliResult report = kinema_test::validate(outputs);
  for (const std::string& out : outputs) EXPECT_EQ(kinema_test::validator_counts(report, out).first, 0) << report.output;
}

TEST_F(CompressedGltf, RefusesACorruptDracoStream) {
  REQUIRE_GLTF_TRANSFORM();
  ASSERT_TRUE(compressed_files()["draco"].count("blob"));
  std::string bytes = kinema_test::file_text(compressed_files()["draco"]["blob"]);
  // Draco streams start with "DRACO"; a wrong major version is refused before any decoding.
  const std::size_t stream = bytes.find("DRACO");
  ASSERT_NE(stream, std::string::npos);
  bytes[stream + 5] = 9;
  const std::string path = kinema_test::scratch_dir("compressed_gltf_corrupt") + "/blob.glb";
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    kinema::load_gltf(path);
    ADD_FAILURE() << "a corrupt Draco stream loaded";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("KHR_draco_mesh_compression: the Draco stream is malformed"), std::string::npos)
        << e.what();
  }
}

// `kinema export --compress meshopt` read by another decoder: gltf-transform
// copies the file out decoded, and that loads with exactly the plain export's
// mesh and weights.
TEST_F(CompressedGltf, MeshoptExportDecodesExactlyInGltfTransform) {
  REQUIRE_GLTF_TRANSFORM();
  std::vector<std::string> inputs = {kinema_test::source_path("assets/morph/blob.gltf"),
                                     kinema_test::source_path("assets/default/figure.json")};
  for (const Rig& rig : rigs())
    if (!rig.path.empty() && std::string(rig.name) != "blob") inputs.push_back(rig.path);
  for (const std::string& input : inputs) {
    SCOPED_TRACE(input);
    const std::string dir = kinema_test::scratch_dir("compressed_gltf_meshopt_export_" + std::filesystem::path(input).stem().string());
    const kinema::Model model = kinema::load_model(input);
    std::vector<int> clips;
    for (std::size_t c = 0; c < model.clips.size(); ++c) clips.push_back(static_cast<int>(c));
    const std::string source = kinema::gltf_export_source(model, "");
    kinema::export_gltf(model, clips, 30.0, dir + "/plain.glb", source);
    kinema::export_gltf(model, clips, 30.0, dir + "/packed.glb", source, kinema::GltfCompression::Meshopt);
    const kinema_test::CliResult copied = kinema_test::gltf_transform("copy", dir + "/packed.glb", dir + "/decoded.glb");
    ASSERT_EQ(copied.status, 0) << copied.output;
    ASSERT_EQ(kinema_test::file_text(dir + "/decoded.glb").find("EXT_meshopt_compression"), std::string::npos);
    const kinema::Model a = kinema::load_gltf(dir + "/plain.glb"), b = kinema::load_gltf(dir + "/decoded.glb");
    EXPECT_EQ(a.V, b.V);
    EXPECT_EQ(a.F, b.F);
    EXPECT_EQ(a.skin.weights, b.skin.weights);
    EXPECT_EQ(a.skin.bones(), b.skin.bones());
    ASSERT_EQ(a.clips.size(), b.clips.size());
    for (std::size_t c = 0; c < a.clips.size(); ++c) {
      Eigen::MatrixXd ua, ub;
      pose(a, static_cast<int>(c), 0.5 * (a.clips[c].start() + a.clips[c].end()), ua);
      pose(b, static_cast<int>(c), 0.5 * (b.clips[c].start() + b.clips[c].end()), ub);
      // gltf-transform writes a node's matrix as the TRS it equals, in
      // single precision, so poses agree to rounding, the mesh to the bit.
      EXPECT_LE((ua - ub).rowwise().norm().maxCoeff(), 1e-6 * a.skin.size) << "clip " << c;
    }
  }
}
