// GPU compute skinning against the double-precision CPU reference
// (skin_reference), on synthetic rigs and every real rig, with the Khronos
// validation layer on: a test passes only if the layer reported nothing,
// destruction included.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>

#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/per_vertex_normals.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

namespace {

using kinema::CompactSkin;
using kinema::SkinningMethod;
using kinema::Transforms;
using kinema::gpu::Context;
using kinema::gpu::ContextOptions;
using kinema::gpu::GpuSkinner;

class GpuSkinnerTest : public ::testing::Test {
 protected:
  void SetUp() override { make_context(false); }
  void TearDown() override {
    context.reset();
    EXPECT_EQ(*counter, 0) << "the validation layer reported problems (see stderr)";
  }
  void make_context(bool force_staging) {
    context.reset();
    ContextOptions options;
    options.validation = true;
    options.force_staging = force_staging;
    context = std::make_unique<Context>(options);
    counter = context->validation_counter();
    ASSERT_TRUE(context->validation_enabled()) << "VK_LAYER_KHRONOS_validation is not installed";
  }
  std::unique_ptr<Context> context;
  std::shared_ptr<const std::atomic<int>> counter;
};

// A tube along +x from 0 to 4, rings of 12 vertices, every vertex weighted on
// up to 8 of 8 bones by a Gaussian falloff along x; vertex 0 has no weights.
struct Tube {
  Eigen::MatrixXd V, N;
  Eigen::MatrixXi F;
  CompactSkin skin;
  int bones = 8;
};

Tube make_tube(int influences) {
  Tube tube;
  const int rings = 33, around = 12;
  tube.V.resize(rings * around, 3);
  for (int r = 0; r < rings; ++r)
    for (int a = 0; a < around; ++a) {
      const double angle = 2.0 * M_PI * a / around;
      tube.V.row(r * around + a) << 4.0 * r / (rings - 1), 0.3 * std::cos(angle), 0.3 * std::sin(angle);
    }
  tube.F.resize((rings - 1) * around * 2, 3);
  int f = 0;
  for (int r = 0; r + 1 < rings; ++r)
    for (int a = 0; a < around; ++a) {
      const int i = r * around + a, j = r * around + (a + 1) % around;
      tube.F.row(f++) << i, j, j + around;
      tube.F.row(f++) << i, j + around, i + around;
    }
  kinema::per_vertex_normals(tube.V, tube.F, tube.N);
  std::vector<std::vector<int>> bones(tube.V.rows());
  std::vector<std::vector<double>> weights(tube.V.rows());
  for (Eigen::Index j = 1; j < tube.V.rows(); ++j)
    for (int b = 0; b < tube.bones; ++b) {
      const double centre = 0.25 + 0.5 * b, d = (tube.V(j, 0) - centre) / 0.6;
      bones[j].push_back(b);
      weights[j].push_back(std::exp(-d * d));
    }
  kinema::build_compact_skin(kinema::Skeleton(tube.bones), tube.V, bones, weights, influences, tube.skin);
  return tube;
}

// Rigid transforms with large rotations, so that neighbouring bones' quaternions
// often lie in opposite hemispheres (DQS must flip them).
Transforms random_rigid(int bones, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), offset(-1.0, 1.0);
  Transforms T;
  for (int b = 0; b < bones; ++b) {
    Eigen::Affine3d M = Eigen::Affine3d::Identity();
    M.rotate(Eigen::AngleAxisd(angle(random), Eigen::Vector3d(offset(random), offset(random), 1.0).normalized()));
    M.pretranslate(Eigen::Vector3d(offset(random), offset(random), offset(random)));
    T.push_back(M);
  }
  return T;
}

double diagonal(const Eigen::MatrixXd& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

struct Difference {
  double position = 0.0, normal = 0.0;
};

Difference compare_with_reference(GpuSkinner& skinner, SkinningMethod method, const CompactSkin& skin,
                                  const Eigen::MatrixXd& V, const Eigen::MatrixXd& N, const Transforms& T) {
  skinner.set_method(method);
  skinner.skin(T);
  std::vector<float> positions, normals;
  skinner.read_back(positions, normals);
  Eigen::MatrixXd U, NU;
  kinema::skin_reference(method, skin, V, N, T, U, NU);
  Difference d;
  for (Eigen::Index j = 0; j < V.rows(); ++j)
    for (int c = 0; c < 3; ++c) {
      d.position = std::max(d.position, std::abs(positions[j * 3 + c] - U(j, c)));
      d.normal = std::max(d.normal, std::abs(normals[j * 3 + c] - NU(j, c)));
    }
  return d;
}

TEST_F(GpuSkinnerTest, LbsMatchesTheReferenceWithEightInfluences) {
  const Tube tube = make_tube(8);
  ASSERT_EQ(tube.skin.influences, 8);
  GpuSkinner skinner(*context);
  skinner.upload(tube.skin, tube.V, tube.N, tube.bones);
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Difference d =
        compare_with_reference(skinner, SkinningMethod::Lbs, tube.skin, tube.V, tube.N, random_rigid(tube.bones, seed));
    EXPECT_LE(d.position, 1e-5 * diagonal(tube.V)) << "seed " << seed;
    EXPECT_LE(d.normal, 1e-4) << "seed " << seed;
  }
}

TEST_F(GpuSkinnerTest, DqsMatchesTheReferenceAcrossAntipodalRotations) {
  const Tube tube = make_tube(8);
  GpuSkinner skinner(*context);
  skinner.upload(tube.skin, tube.V, tube.N, tube.bones);
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Difference d =
        compare_with_reference(skinner, SkinningMethod::Dqs, tube.skin, tube.V, tube.N, random_rigid(tube.bones, seed));
    EXPECT_LE(d.position, 1e-5 * diagonal(tube.V)) << "seed " << seed;
    EXPECT_LE(d.normal, 1e-4) << "seed " << seed;
  }
}

TEST_F(GpuSkinnerTest, DqsBlendsTwoRotationsInOppositeHemispheresAlongTheShortArc) {
  // One vertex at (1,0,0), half on a bone turned +170° about z and half on one
  // turned −170°: their quaternions have a negative dot product. Blended along
  // the short arc (through 180°) the vertex lands at (−1, 0, 0); without the
  // sign flip the real parts nearly cancel and it would swing through 0°.
  CompactSkin skin;
  skin.influences = 2;
  skin.set_bones({0, 1});
  skin.weights = {0.5f, 0.5f};
  Eigen::MatrixXd V(1, 3), N(1, 3);
  V << 1, 0, 0;
  N << 1, 0, 0;
  Transforms T(2, Eigen::Affine3d::Identity());
  T[0].rotate(Eigen::AngleAxisd(170.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  T[1].rotate(Eigen::AngleAxisd(-170.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  GpuSkinner skinner(*context);
  skinner.upload(skin, V, N, 2);
  skinner.set_method(SkinningMethod::Dqs);
  skinner.skin(T);
  std::vector<float> positions, normals;
  skinner.read_back(positions, normals);
  EXPECT_NEAR(positions[0], -1.0, 1e-5);
  EXPECT_NEAR(positions[1], 0.0, 1e-5);
  EXPECT_NEAR(normals[0], -1.0, 1e-5);
}

TEST_F(GpuSkinnerTest, LbsTransformsNormalsByTheInverseTransposeOfTheBlend) {
  // A single bone scaling y by 2: a normal (0,1,1)/√2 maps by diag(1, ½, 1),
  // renormalised: (0, 1, 2)/√5.
  CompactSkin skin;
  skin.influences = 1;
  skin.set_bones({0});
  skin.weights = {1.0f};
  Eigen::MatrixXd V(1, 3), N(1, 3);
  V << 0, 1, 0;
  N << 0, 1 / std::sqrt(2.0), 1 / std::sqrt(2.0);
  Transforms T(1, Eigen::Affine3d::Identity());
  T[0].scale(Eigen::Vector3d(1, 2, 1));
  GpuSkinner skinner(*context);
  skinner.upload(skin, V, N, 1);
  skinner.skin(T);
  std::vector<float> positions, normals;
  skinner.read_back(positions, normals);
  EXPECT_NEAR(positions[1], 2.0, 1e-6);
  EXPECT_NEAR(normals[0], 0.0, 1e-6);
  EXPECT_NEAR(normals[1], 1 / std::sqrt(5.0), 1e-6);
  EXPECT_NEAR(normals[2], 2 / std::sqrt(5.0), 1e-6);
}

TEST_F(GpuSkinnerTest, UnweightedVertexStaysAtRest) {
  const Tube tube = make_tube(4);
  ASSERT_EQ(tube.skin.bones()[0], tube.bones) << "vertex 0 should sit on the identity entry";
  GpuSkinner skinner(*context);
  skinner.upload(tube.skin, tube.V, tube.N, tube.bones);
  skinner.skin(random_rigid(tube.bones, 7));
  std::vector<float> positions, normals;
  skinner.read_back(positions, normals);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(positions[c], tube.V(0, c), 1e-6);
}

TEST_F(GpuSkinnerTest, StagedDeviceLocalBuffersGiveTheSameResult) {
  make_context(true);
  ASSERT_FALSE(context->unified_memory());
  const Tube tube = make_tube(8);
  GpuSkinner skinner(*context);
  skinner.upload(tube.skin, tube.V, tube.N, tube.bones);
  const Difference d =
      compare_with_reference(skinner, SkinningMethod::Dqs, tube.skin, tube.V, tube.N, random_rigid(tube.bones, 3));
  EXPECT_LE(d.position, 1e-5 * diagonal(tube.V));
  EXPECT_LE(d.normal, 1e-4);
}

TEST_F(GpuSkinnerTest, TimestampsMeasureTheDispatch) {
  const Tube tube = make_tube(8);
  GpuSkinner skinner(*context);
  skinner.upload(tube.skin, tube.V, tube.N, tube.bones);
  EXPECT_LT(skinner.last_dispatch_ms(), 0.0) << "nothing dispatched yet";
  skinner.skin(random_rigid(tube.bones, 1));
  EXPECT_GE(skinner.last_dispatch_ms(), 0.0);
}

// Every real rig, both methods, several times of every clip.
void check_model(GpuSkinnerTest& test, Context& context, const std::string& path) {
  const kinema::Model model = kinema::load_model(path);
  GpuSkinner skinner(context);
  skinner.upload(model.skin, model.V, model.N, model.skeleton.size());
  const double tolerance = 1e-5 * diagonal(model.V);
  std::vector<std::pair<int, double>> samples = {{-1, 0.0}};
  for (int c = 0; c < int(model.clips.size()); ++c)
    for (int k = 0; k <= 4; ++k)
      samples.push_back({c, model.clips[c].start() + model.clips[c].duration() * k / 4.0});
  for (const auto& [clip, t] : samples) {
    kinema::Skeleton posed;
    Transforms T;
    kinema::pose_at(model, clip, t, posed, T);
    for (SkinningMethod method : {SkinningMethod::Lbs, SkinningMethod::Dqs}) {
      const Difference d = compare_with_reference(skinner, method, model.skin, model.V, model.N, T);
      EXPECT_LE(d.position, tolerance) << path << " clip " << clip << " t " << t << " " << skinning_method_name(method);
      EXPECT_LE(d.normal, 1e-4) << path << " clip " << clip << " t " << t << " " << skinning_method_name(method);
    }
  }
  (void)test;
}

TEST_F(GpuSkinnerTest, MatchesTheReferenceOnTheRobotArm) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  check_model(*this, *context, path);
}

TEST_F(GpuSkinnerTest, MatchesTheReferenceOnTheIkeaLamp) {
  REQUIRE_SHARED_ASSET(path, "course/ikea-lamp.json");
  check_model(*this, *context, path);
}

TEST_F(GpuSkinnerTest, MatchesTheReferenceOnSimpleSkin) {
  REQUIRE_SHARED_ASSET(path, "gltf/SimpleSkin/SimpleSkin.gltf");
  check_model(*this, *context, path);
}

TEST_F(GpuSkinnerTest, MatchesTheReferenceOnRiggedSimple) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedSimple/RiggedSimple.gltf");
  check_model(*this, *context, path);
}

TEST_F(GpuSkinnerTest, MatchesTheReferenceOnRiggedFigure) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedFigure/RiggedFigure.gltf");
  check_model(*this, *context, path);
}

TEST_F(GpuSkinnerTest, MatchesTheReferenceOnTheFox) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  check_model(*this, *context, path);
}

TEST_F(GpuSkinnerTest, MatchesTheReferenceOnTheDefaultFigure) {
  const std::string path = kinema_test::source_path("assets/default/figure.json");
  if (!std::filesystem::exists(path)) {
    if (kinema_test::in_ci()) FAIL() << "missing " << path;
    GTEST_SKIP() << path << " is not generated yet";
  }
  check_model(*this, *context, path);
}

// Input validation: each rule of validate_gpu_skin.

void expect_rejected(const std::function<void()>& call, const std::string& words) {
  try {
    call();
    ADD_FAILURE() << "no kinema::Error; expected one mentioning \"" << words << "\"";
  } catch (const kinema::Error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST_F(GpuSkinnerTest, RejectsZeroVertices) {
  GpuSkinner skinner(*context);
  CompactSkin skin;
  skin.influences = 1;
  expect_rejected([&] { skinner.upload(skin, Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 3), 1); }, "zero vertices");
}

TEST_F(GpuSkinnerTest, RejectsNineInfluences) {
  GpuSkinner skinner(*context);
  CompactSkin skin;
  skin.influences = 9;
  skin.set_bones(std::vector<std::uint16_t>(9, 0));
  skin.weights.assign(9, 1.0f / 9);
  expect_rejected([&] { skinner.upload(skin, Eigen::MatrixXd::Zero(1, 3), Eigen::MatrixXd::Zero(1, 3), 1); },
                  "9 influences");
}

TEST_F(GpuSkinnerTest, RejectsABoneIndexBeyondThePalette) {
  GpuSkinner skinner(*context);
  CompactSkin skin;
  skin.influences = 1;
  skin.set_bones({3});  // two bones: entries 0, 1 and the identity at 2
  skin.weights = {1.0f};
  expect_rejected([&] { skinner.upload(skin, Eigen::MatrixXd::Zero(1, 3), Eigen::MatrixXd::Zero(1, 3), 2); },
                  "bone index 3 is beyond the palette");
}

TEST_F(GpuSkinnerTest, RejectsAPaletteLargerThanTheDeviceAllows) {
  CompactSkin skin;
  skin.influences = 1;
  skin.set_bones({0});
  skin.weights = {1.0f};
  VkPhysicalDeviceLimits limits = context->properties().limits;
  limits.maxStorageBufferRange = 47 * 12;  // 12 floats a bone: room for 11 bones
  expect_rejected(
      [&] { kinema::gpu::validate_gpu_skin(skin, Eigen::MatrixXd::Zero(1, 3), Eigen::MatrixXd::Zero(1, 3), 11, limits); },
      "palette of 12 bones");
}

TEST_F(GpuSkinnerTest, RejectsMoreVerticesThanTheDeviceCanDispatch) {
  const Tube tube = make_tube(1);
  VkPhysicalDeviceLimits limits = context->properties().limits;
  limits.maxComputeWorkGroupCount[0] = 2;
  limits.maxComputeWorkGroupCount[1] = 2;  // 4 groups of 64: 256 vertices at most
  ASSERT_GT(tube.V.rows(), 256);
  expect_rejected([&] { kinema::gpu::validate_gpu_skin(tube.skin, tube.V, tube.N, tube.bones, limits); },
                  "more workgroups");
}

TEST_F(GpuSkinnerTest, RejectsAPaletteOfTheWrongBoneCount) {
  const Tube tube = make_tube(2);
  GpuSkinner skinner(*context);
  skinner.upload(tube.skin, tube.V, tube.N, tube.bones);
  expect_rejected([&] { skinner.update_palette(Transforms(3, Eigen::Affine3d::Identity())); },
                  "3 transforms for a skin of 8 bones");
}

}  // namespace

