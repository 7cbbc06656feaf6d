// Weight painting: the brush (weight_brush.h) on a tube, the persistent weight
// table (painted_weights.h), the stroke command with its undo, gestures and
// .kinema round trip (commands.h, document_file.h), and a soak of 1,000
// strokes on a 100k-vertex mesh: memory and exact undo.
#include <gtest/gtest.h>

#include <malloc.h>

#include <random>

#include "kinema/document/commands.h"
#include "kinema/document/document_file.h"
#include "kinema/document/document_model.h"
#include "kinema/rigging/bone_heat_job.h"
#include "kinema/rigging/mirror_names.h"
#include "kinema/rigging/weight_brush.h"
#include "kinema/runtime/compact_skin.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/per_vertex_normals.h"
#include "test_assets.h"
#include "tube_rig.h"

#if defined(__SANITIZE_ADDRESS__)
// ASan's allocator statistics (sanitizer/allocator_interface.h, which GCC does not install).
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#endif

namespace {

using kinema::BrushMode;
using kinema::Influence;
using kinema::InfluenceRow;

// A course-style rig: a tube with a chain of bones, weighted by bone heat
// (or, for the soak, where bone heat is not the subject, by a linear blend
// of the two bones nearest along the tube).
std::shared_ptr<const kinema::Model> tube_model(int rings, int sides, int bones, double length = 4.0,
                                                bool bone_heat = true) {
  auto model = std::make_shared<kinema::Model>();
  model->path = "tube.json";
  model->format = "course";
  kinema_test::tube_rig(length, 0.3 * length / 4.0, rings, sides, bones, model->V, model->F, model->skeleton);
  if (bone_heat) {
    kinema::BoneHeatJob job;
    job.V = &model->V;
    job.F = &model->F;
    job.skeleton = &model->skeleton;
    job.Run();
    model->W = job.W;
  } else {
    model->W = Eigen::MatrixXd::Zero(model->V.rows(), bones);
    for (Eigen::Index j = 0; j < model->V.rows(); ++j) {
      const double along = std::clamp(model->V(j, 0) / (length / bones) - 0.5, 0.0, bones - 1.0);
      const int first = std::min(static_cast<int>(along), bones - 2);
      model->W(j, first) = first + 1 - along;
      model->W(j, first + 1) = along - first;
    }
  }
  kinema::per_vertex_normals(model->V, model->F, model->N);
  kinema::build_compact_skin(model->skeleton, model->V, model->W, kinema::kMaxInfluences, model->skin);
  return model;
}

double weight_of(kinema::InfluenceSpan row, int bone) {
  for (const Influence& influence : row)
    if (influence.bone == bone) return influence.weight;
  return 0.0;
}

double weight_of(const InfluenceRow& row, int bone) {
  for (const Influence& influence : row)
    if (influence.bone == bone) return influence.weight;
  return 0.0;
}

TEST(WeightBrush, AnAddDabRaisesTheBoneUnderTheBrushOnlyAndKeepsRowsSummingToOne) {
  const auto model = tube_model(41, 16, 4);
  const auto table = kinema::PaintedWeights::from_rig(model);
  kinema::WeightBrushJob job;
  job.V = &model->V;
  job.row = [&](int j) { return table->row(j); };
  job.bones = 4;
  job.bone = 0;
  job.centre = Eigen::Vector3d(2.5, 0.3, 0);  // on the surface over bone 2
  job.radius = 0.4;
  job.strength = 0.8;
  job.Run();
  ASSERT_FALSE(job.changed.empty());
  for (const auto& [vertex, row] : job.changed) {
    const double distance = (model->V.row(vertex).transpose() - job.centre).norm();
    EXPECT_LE(distance, job.radius) << "vertex " << vertex;
    double sum = 0.0;
    for (const Influence& influence : row) sum += influence.weight;
    EXPECT_NEAR(sum, 1.0, 1e-12) << "vertex " << vertex;
    EXPECT_GT(weight_of(row, 0), weight_of(table->row(vertex), 0)) << "vertex " << vertex;
  }
  // The nearest vertex, at the centre, gets almost all of the strength.
  Eigen::Index nearest;
  (model->V.rowwise() - job.centre.transpose()).rowwise().norm().minCoeff(&nearest);
  const auto found = std::find_if(job.changed.begin(), job.changed.end(), [&](const auto& c) { return c.first == nearest; });
  ASSERT_NE(found, job.changed.end());
  EXPECT_GT(weight_of(found->second, 0), 0.75);
}

TEST(WeightBrush, LockedBonesKeepTheirWeightsAndEachModeDoesWhatItSays) {
  const auto model = tube_model(41, 16, 4);
  const auto table = kinema::PaintedWeights::from_rig(model);
  const kinema::VertexNeighbours neighbours = kinema::vertex_neighbours(model->F, static_cast<int>(model->V.rows()));
  auto dab = [&](BrushMode mode, int bone, std::vector<int> locked, double value = 1.0) {
    kinema::WeightBrushJob job;
    job.V = &model->V;
    job.neighbours = &neighbours;
    job.row = [&](int j) { return table->row(j); };
    job.bones = 4;
    job.bone = bone;
    job.locked = std::move(locked);
    job.mode = mode;
    job.value = value;
    job.centre = Eigen::Vector3d(2.0, 0.3, 0);  // over the joint of bones 1 and 2
    job.radius = 0.5;
    job.strength = 1.0;
    job.falloff = kinema::BrushFalloff::Constant;
    job.Run();
    return job.changed;
  };
  for (const auto& [vertex, row] : dab(BrushMode::Add, 1, {2})) {
    EXPECT_EQ(weight_of(row, 2), weight_of(table->row(vertex), 2)) << "vertex " << vertex;
    EXPECT_NEAR(weight_of(row, 1), 1.0 - weight_of(table->row(vertex), 2), 1e-12) << "vertex " << vertex;
  }
  for (const auto& [vertex, row] : dab(BrushMode::Subtract, 1, {}))
    EXPECT_EQ(weight_of(row, 1), 0.0) << "vertex " << vertex;
  for (const auto& [vertex, row] : dab(BrushMode::Set, 1, {}, 0.25))
    EXPECT_NEAR(weight_of(row, 1), 0.25, 1e-12) << "vertex " << vertex;
  // Smoothing a sharp edge: bone 3 set to 1 on one ring only, then smoothed.
  std::vector<std::pair<int, InfluenceRow>> ring;
  for (int s = 0; s < 16; ++s) ring.push_back({20 * 16 + s, {{3, 1.0}}});
  const auto sharp = table->with_rows(ring);
  kinema::WeightBrushJob smooth;
  smooth.V = &model->V;
  smooth.neighbours = &neighbours;
  smooth.row = [&](int j) { return sharp->row(j); };
  smooth.bones = 4;
  smooth.bone = 3;
  smooth.mode = BrushMode::Smooth;
  smooth.centre = Eigen::Vector3d(2.0, 0.3, 0);
  smooth.radius = 0.5;
  smooth.strength = 1.0;
  smooth.Run();
  const auto on_ring = std::find_if(smooth.changed.begin(), smooth.changed.end(), [](const auto& c) { return c.first == 20 * 16; });
  ASSERT_NE(on_ring, smooth.changed.end());
  const double smoothed = weight_of(on_ring->second, 3);
  // At the centre the row becomes its neighbours' mean: two of its six
  // neighbours are on the ring, so bone 3 keeps a third.
  // (Its neighbours off the ring hold a trace of bone 3 from bone heat.)
  EXPECT_NEAR(smoothed, 1.0 / 3.0, 2e-3);
  double sum = 0.0;
  for (const Influence& influence : on_ring->second) sum += influence.weight;
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(WeightBrush, ValidateRejectsEachRuleByName) {
  const auto model = tube_model(11, 8, 2);
  const auto table = kinema::PaintedWeights::from_rig(model);
  auto rejection = [&](auto change) {
    kinema::WeightBrushJob job;
    job.V = &model->V;
    job.row = [&](int j) { return table->row(j); };
    job.bones = 2;
    job.bone = 0;
    job.radius = 0.2;
    change(job);
    try {
      job.Validate();
    } catch (const kinema::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(rejection([](kinema::WeightBrushJob&) {}), "");
  EXPECT_EQ(rejection([](kinema::WeightBrushJob& j) { j.bone = 2; }), "weight brush: bone 2 is outside [0, 2)");
  EXPECT_EQ(rejection([](kinema::WeightBrushJob& j) { j.locked = {0}; }), "weight brush: bone 0 is locked: unlock it to paint it");
  EXPECT_EQ(rejection([](kinema::WeightBrushJob& j) { j.radius = 0; }), "weight brush: the brush radius must be finite and above 0");
  EXPECT_EQ(rejection([](kinema::WeightBrushJob& j) { j.strength = 1.5; }), "weight brush: the brush strength must lie in [0, 1]");
  EXPECT_EQ(rejection([](kinema::WeightBrushJob& j) { j.centre.x() = NAN; }), "weight brush: the brush centre is not finite");
  EXPECT_EQ(rejection([](kinema::WeightBrushJob& j) { j.mode = BrushMode::Set; j.value = -0.1; }),
            "weight brush: the set value must lie in [0, 1]");
  EXPECT_EQ(rejection([](kinema::WeightBrushJob& j) { j.mode = BrushMode::Smooth; }),
            "weight brush: smoothing needs the mesh's vertex neighbours");
}

TEST(PaintedWeights, AnUnpaintedTableHoldsTheRigsWeightsAndSkinsAsTheRigDoes) {
  const auto model = tube_model(41, 16, 4);
  const auto table = kinema::PaintedWeights::from_rig(model);
  ASSERT_EQ(table->vertex_count(), model->V.rows());
  for (int j = 0; j < table->vertex_count(); ++j)
    for (int c = 0; c < 4; ++c) ASSERT_EQ(weight_of(table->row(j), c), static_cast<float>(model->W(j, c))) << "vertex " << j;
  EXPECT_EQ(table->dense(model->skeleton), model->W);
  const kinema::CompactSkin skin = table->compact_skin(model->skeleton);
  EXPECT_EQ(skin.weights, model->skin.weights);
  EXPECT_EQ(skin.bones(), model->skin.bones());
  // A changed row reads back, and everything else is unchanged.
  const auto changed = table->with_rows({{100, {{1, 0.25}, {3, 0.75}}}});
  EXPECT_FALSE(changed->same_as(*table));
  EXPECT_EQ(weight_of(changed->row(100), 3), 0.75);
  EXPECT_TRUE(changed->painted(100));
  EXPECT_FALSE(changed->painted(101));
  EXPECT_EQ(changed->dense(model->skeleton).row(100), Eigen::RowVector4d(0, 0.25, 0, 0.75));
  EXPECT_EQ(changed->dense(model->skeleton).row(101), model->W.row(101));  // never painted: the rig's doubles
  for (int j = 0; j < table->vertex_count(); ++j)
    if (j != 100) {
      ASSERT_TRUE(std::equal(changed->row(j).begin(), changed->row(j).end(), table->row(j).begin(), table->row(j).end()));
    }
}

kinema::WeightStroke stroke_along(int bone, const Eigen::Vector3d& from, const Eigen::Vector3d& to, int dabs,
                                  double radius) {
  kinema::WeightStroke stroke;
  stroke.bone = bone;
  stroke.radius = radius;
  stroke.strength = 0.5;
  for (int k = 0; k < dabs; ++k) stroke.dabs.push_back(from + (to - from) * (dabs == 1 ? 0.0 : double(k) / (dabs - 1)));
  return stroke;
}

TEST(PaintStroke, AStrokeIsOneUndoStepThatGivesBackTheExactWeightsAndADragMergesIntoIt) {
  const auto model = tube_model(41, 16, 4);
  kinema::Document doc = kinema::make_document(model);
  const auto surface = kinema::paint_surface(model);
  kinema::History history;
  const kinema::DocumentState before = doc.state;
  const kinema::WeightStroke stroke = stroke_along(0, {2.2, 0.3, 0}, {2.8, 0.3, 0}, 6, 0.3);
  // The editor's drag: the stroke so far, once a frame, with one merge key.
  for (int frame = 1; frame <= 6; ++frame) {
    kinema::WeightStroke so_far = stroke;
    so_far.dabs.resize(frame);
    history.execute(doc.state, kinema::paint_weights(surface, so_far, "paint stroke"));
  }
  history.end_gesture();
  EXPECT_EQ(history.undo_depth(), 1u);
  ASSERT_TRUE(doc.state.weights);
  kinema::DocumentState whole = before;
  kinema::History once;
  once.execute(whole, kinema::paint_weights(surface, stroke));
  EXPECT_TRUE(whole == doc.state);
  // Posing uses the painted weights.
  const kinema::Model painted = kinema::document_model(doc);
  EXPECT_NE(painted.W, model->W);
  EXPECT_EQ(painted.W.rows(), model->W.rows());
  for (Eigen::Index j = 0; j < painted.W.rows(); ++j) ASSERT_NEAR(painted.W.row(j).sum(), 1.0, 1e-6);  // float rows
  const kinema::DocumentState after = doc.state;
  ASSERT_TRUE(history.undo(doc.state));
  EXPECT_TRUE(doc.state == before);
  EXPECT_FALSE(doc.state.weights);
  ASSERT_TRUE(history.redo(doc.state));
  EXPECT_TRUE(doc.state == after);
}

TEST(PaintStroke, PaintedWeightsSurviveSavingAndReopeningBitForBit) {
  const std::string dir = kinema_test::scratch_dir("PaintedWeightsSurviveSaving");
  const auto model = tube_model(41, 16, 4);
  kinema::Document doc = kinema::make_document(model);
  kinema::History history;
  history.execute(doc.state, kinema::paint_weights(kinema::paint_surface(model), stroke_along(3, {1, 0.3, 0}, {1.5, 0, 0.3}, 4, 0.35)));
  const std::string text = kinema::document_to_json(doc, dir + "/doc.kinema");
  EXPECT_NE(text.find("\"painted_weights\""), std::string::npos);
  kinema::Document reopened = kinema::make_document(model);
  kinema::document_from_json(text, dir + "/doc.kinema", reopened);
  ASSERT_TRUE(reopened.state.weights);
  EXPECT_TRUE(reopened.state == doc.state);
  // An unpainted document writes no weights, and a damaged row is an error naming its place.
  EXPECT_EQ(kinema::document_to_json(kinema::make_document(model), dir + "/doc.kinema").find("painted_weights"), std::string::npos);
  const std::pair<const char*, const char*> damages[] = {
      {"[99999, [[0, 1.0]]],", "vertex 99999 is not in the rig"},
      {"[5, [[7, 1.0]]],", "no bone 7"},
      {"[5, [[2, 0.5], [1, 0.5]]],", "bones must be listed once each, in increasing order"},
      {"[5, [[1, 0.5], [1, 0.5]]],", "bones must be listed once each, in increasing order"},
      {"[5],", "must be [vertex, [[bone, weight], ...]]"},
      {"[5, [[1]]],", "must be [bone, weight]"},
      {"[5, [[1, \"x\"]]],", "painted_weights[0][1][0][1]"},
  };
  for (const auto& [row, problem] : damages) {
    std::string damaged = text;
    damaged.replace(damaged.find("\"painted_weights\": [") + 20, 0, row);
    kinema::Document target = kinema::make_document(model);
    try {
      kinema::document_from_json(damaged, dir + "/doc.kinema", target);
      ADD_FAILURE() << "accepted " << row;
    } catch (const kinema::Error& e) {
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << row << ": " << e.what();
      EXPECT_FALSE(target.state.weights) << row;  // nothing half read
    }
  }
}

TEST(PaintStroke, ABoneWithoutAWeightColumnCannotBePaintedAndNothingChanges) {
  auto model = std::make_shared<kinema::Model>(*tube_model(11, 8, 2));
  model->skeleton[1].weight_index = -1;
  kinema::Document doc = kinema::make_document(model);
  kinema::History history;
  const kinema::DocumentState before = doc.state;
  EXPECT_THROW(history.execute(doc.state, kinema::paint_weights(kinema::paint_surface(model), stroke_along(1, {1, 0.3, 0}, {1, 0.3, 0}, 1, 0.3))),
               kinema::Error);
  EXPECT_TRUE(doc.state == before);
  EXPECT_EQ(history.undo_depth(), 0u);
}

std::size_t allocated_bytes() {
#if defined(__SANITIZE_ADDRESS__)
  return __sanitizer_get_current_allocated_bytes();
#else
  return mallinfo2().uordblks + mallinfo2().hblkhd;
#endif
}

// The issue's memory target: 1,000 strokes on a 100k-vertex mesh grow the
// editor by less than 100 MB, and undoing all of them gives back the exact weights.
TEST(PaintSoak, AThousandStrokesOnA100kVertexMeshHoldUnder100MBAndUndoExactly) {
  const auto model = tube_model(400, 250, 10, 6.0, false);  // 100,002 vertices, size 6.3
  ASSERT_EQ(model->V.rows(), 100002);
  kinema::Document doc = kinema::make_document(model);
  const auto surface = kinema::paint_surface(model);
  kinema::History history;
  const std::size_t start = allocated_bytes();
  std::mt19937 random(18);
  std::uniform_real_distribution<double> along(0.2, 5.8), around(0, 2 * M_PI), step(-0.06, 0.06);
  std::uniform_int_distribution<int> bone(0, 9), mode(0, 3);
  std::vector<std::shared_ptr<const kinema::PaintedWeights>> every_100;
  long changed = 0;  // vertices whose row a stroke changed, over every tenth stroke after the first
  for (int k = 0; k < 1000; ++k) {
    // Ten dabs along a path of up to 0.5 on the surface, radius 2 % of the size.
    const double x = along(random), angle = around(random), dx = step(random), da = step(random);
    kinema::WeightStroke stroke;
    stroke.bone = bone(random);
    stroke.mode = static_cast<BrushMode>(mode(random));
    stroke.value = 0.5;
    stroke.radius = 0.126;
    stroke.strength = 0.3;
    for (int d = 0; d < 10; ++d)
      stroke.dabs.emplace_back(x + d * dx, 0.3 * 6.0 / 4.0 * std::cos(angle + d * da), 0.3 * 6.0 / 4.0 * std::sin(angle + d * da));
    const auto previous = doc.state.weights;
    history.execute(doc.state, kinema::paint_weights(surface, stroke));
    if (previous && k % 10 == 0)
      for (int j = 0; j < 100002; ++j)
        changed += !std::equal(previous->row(j).begin(), previous->row(j).end(), doc.state.weights->row(j).begin(),
                               doc.state.weights->row(j).end());
    if (k % 100 == 99) every_100.push_back(doc.state.weights);
  }
  const double grown_mb = (static_cast<double>(allocated_bytes()) - static_cast<double>(start)) / 1e6;
  const double per_stroke = changed / 99.0;
  std::cout << "1000 strokes changing " << per_stroke << " vertices each on average grew the heap by " << grown_mb
            << " MB (" << grown_mb * 1e6 / (per_stroke * 1000) << " bytes a changed vertex)\n";
  EXPECT_LT(grown_mb, 100.0);
  for (int k = 999; k >= 0; --k) {
    if (k % 100 == 99) {
      ASSERT_TRUE(doc.state.weights->same_as(*every_100[k / 100])) << "after stroke " << k;
    }
    ASSERT_TRUE(history.undo(doc.state));
  }
  EXPECT_FALSE(doc.state.weights);  // the rig's own weights, exactly
  EXPECT_FALSE(history.undo(doc.state));
}

}  // namespace

namespace {

TEST(MirrorNames, SidesSwapAsBlenderPairsThemAndCentreBonesKeepTheirNames) {
  EXPECT_EQ(kinema::mirrored_name("arm.L"), "arm.R");
  EXPECT_EQ(kinema::mirrored_name("arm_r"), "arm_l");
  EXPECT_EQ(kinema::mirrored_name("forearm-R"), "forearm-L");
  EXPECT_EQ(kinema::mirrored_name("L_hand"), "R_hand");
  EXPECT_EQ(kinema::mirrored_name("LeftArm"), "RightArm");
  EXPECT_EQ(kinema::mirrored_name("b_Right_Leg"), "b_Left_Leg");
  EXPECT_EQ(kinema::mirrored_name("RIGHT_FOOT"), "LEFT_FOOT");
  EXPECT_EQ(kinema::mirrored_name("hand.L.001"), "hand.R.001");  // a copy's number stays at the end
  EXPECT_EQ(kinema::mirrored_name("hand_l.002"), "hand_r.002");
  EXPECT_EQ(kinema::mirrored_name("spine.001"), "spine.001");
  EXPECT_EQ(kinema::mirrored_name("spine"), "spine");
  EXPECT_EQ(kinema::side_of("arm.L"), kinema::Side::Left);
  EXPECT_EQ(kinema::side_of("R_hand"), kinema::Side::Right);
  EXPECT_EQ(kinema::side_of("b_Right_Leg"), kinema::Side::Right);
  EXPECT_EQ(kinema::side_of("LeftArm.001"), kinema::Side::Left);
  EXPECT_EQ(kinema::side_of("spine"), kinema::Side::None);
  EXPECT_EQ(kinema::mirrored_name("Ball"), "Ball");  // no separator before the L: not a side
}

TEST(PaintStroke, AMirroredStrokePaintsTheOtherSidesBoneAtTheMirroredPlace) {
  // Two tubes mirrored across x = 0, each with its own bone: arm.L on +x, arm.R on -x.
  auto model = std::make_shared<kinema::Model>();
  model->path = "pair.json";
  kinema::Skeleton chain;
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  kinema_test::tube_rig(2.0, 0.3, 21, 16, 1, V, F, chain);
  model->V.resize(2 * V.rows(), 3);
  model->V.topRows(V.rows()) = V;
  model->V.topRows(V.rows()).col(0).array() += 0.5;
  model->V.bottomRows(V.rows()) = model->V.topRows(V.rows());
  model->V.bottomRows(V.rows()).col(0) *= -1.0;
  model->F.resize(2 * F.rows(), 3);
  model->F.topRows(F.rows()) = F;
  model->F.bottomRows(F.rows()) = F.array() + static_cast<int>(V.rows());
  for (const char* name : {"arm.L", "arm.R"}) {
    kinema::Bone bone;
    bone.name = name;
    bone.weight_index = static_cast<int>(model->skeleton.size());
    bone.length = 2.0;
    model->skeleton.push_back(bone);
  }
  model->skeleton[0].rest_T = Eigen::Translation3d(0.5, 0, 0) * Eigen::Affine3d::Identity();
  model->skeleton[1].rest_T = Eigen::Translation3d(-0.5, 0, 0) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ());
  model->W = Eigen::MatrixXd::Zero(model->V.rows(), 2);
  model->W.topRows(V.rows()).col(0).setOnes();
  model->W.bottomRows(V.rows()).col(1).setOnes();
  kinema::build_compact_skin(model->skeleton, model->V, model->W, 4, model->skin);
  kinema::Document doc = kinema::make_document(model);
  kinema::History history;
  kinema::WeightStroke stroke = stroke_along(1, {1.5, 0.3, 0}, {1.5, 0.3, 0}, 1, 0.25);
  stroke.mode = BrushMode::Add;
  stroke.strength = 1.0;
  stroke.falloff = kinema::BrushFalloff::Constant;
  stroke.mirror = true;
  history.execute(doc.state, kinema::paint_weights(kinema::paint_surface(model), stroke));
  ASSERT_TRUE(doc.state.weights);
  // Bone arm.R painted at (1.5, 0.3, 0) on the +x tube, and its mirror arm.L at (-1.5, 0.3, 0) on the -x tube.
  int plus = 0, minus = 0;
  for (int j = 0; j < model->V.rows(); ++j) {
    if (!doc.state.weights->painted(j)) continue;
    const bool on_plus = model->V(j, 0) > 0;
    EXPECT_EQ(weight_of(doc.state.weights->row(j), on_plus ? 1 : 0), 1.0f) << "vertex " << j;
    (on_plus ? plus : minus) += 1;
  }
  EXPECT_GT(plus, 3);
  EXPECT_EQ(plus, minus);
}

}  // namespace
