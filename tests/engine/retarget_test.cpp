// Retargeting (retargeting/retarget_job.h, document/retarget_clip.h): names
// paired across naming schemes; a clip retargeted onto the same skeleton with
// other names is the same motion; onto a copy with 20 % longer legs and its
// arms in an A-pose, planted feet stay planted and every bone points as the
// source's does; a BVH's motion drives the default figure; and the rules of
// Validate() and of a bone map file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "bvh_walk.h"
#include "kinema/document/commands.h"
#include "kinema/document/document_file.h"
#include "kinema/document/retarget_clip.h"
#include "kinema/offline/load_model.h"
#include "kinema/retargeting/bone_map.h"
#include "kinema/retargeting/retarget_job.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/euler_angles_to_transform.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/xzx_angles_near.h"
#include "test_assets.h"

namespace {

using kinema::Bone;
using kinema::Skeleton;
using kinema::Transforms;

int bone(const Skeleton& skeleton, const std::string& name) {
  for (std::size_t b = 0; b < skeleton.size(); ++b)
    if (skeleton[b].name == name) return static_cast<int>(b);
  ADD_FAILURE() << "no bone " << name;
  return 0;
}

kinema::Model figure() { return kinema::load_model(kinema_test::source_path("assets/default/figure.json")); }

// The figure's bones as Mixamo names them.
const std::vector<std::pair<std::string, std::string>> kMixamoNames = {
    {"pelvis", "mixamorig:Hips"},        {"spine", "mixamorig:Spine"},         {"neck", "mixamorig:Neck"},
    {"head", "mixamorig:Head"},          {"clavicle_l", "mixamorig:LeftShoulder"}, {"upper_arm_l", "mixamorig:LeftArm"},
    {"forearm_l", "mixamorig:LeftForeArm"}, {"hand_l", "mixamorig:LeftHand"}, {"clavicle_r", "mixamorig:RightShoulder"},
    {"upper_arm_r", "mixamorig:RightArm"}, {"forearm_r", "mixamorig:RightForeArm"}, {"hand_r", "mixamorig:RightHand"},
    {"thigh_l", "mixamorig:LeftUpLeg"},  {"shin_l", "mixamorig:LeftLeg"},     {"thigh_r", "mixamorig:RightUpLeg"},
    {"shin_r", "mixamorig:RightLeg"}};

Skeleton renamed(Skeleton skeleton) {
  for (const auto& [from, to] : kMixamoNames) skeleton[bone(skeleton, from)].name = to;
  return skeleton;
}

// Turns bone b and everything below it about b's joint.
void turn_at_rest(Skeleton& skeleton, int b, const Eigen::AngleAxisd& turn) {
  const Eigen::Vector3d pivot = skeleton[b].rest_T.translation();
  const Eigen::Affine3d about = Eigen::Translation3d(pivot) * turn * Eigen::Translation3d(-pivot);
  for (std::size_t c = 0; c < skeleton.size(); ++c)
    for (int p = static_cast<int>(c); p >= 0; p = skeleton[p].parent)
      if (p == b) {
        skeleton[c].rest_T = about * skeleton[c].rest_T;
        break;
      }
}

// Makes bone b `factor` times longer, moving the bones below it along.
void lengthen(Skeleton& skeleton, int b, double factor) {
  const Eigen::Vector3d shift = (factor - 1.0) * skeleton[b].length * skeleton[b].rest_T.linear().col(0);
  skeleton[b].length *= factor;
  for (std::size_t c = 0; c < skeleton.size(); ++c)
    for (int p = skeleton[c].parent; p >= 0; p = skeleton[p].parent)
      if (p == b) {
        skeleton[c].rest_T.pretranslate(shift);
        break;
      }
}

Eigen::Vector3d tip(const Bone& bone, const Eigen::Affine3d& T) {
  return T * (bone.rest_T * Eigen::Vector3d(bone.length, 0, 0));
}
Eigen::Vector3d joint(const Bone& bone, const Eigen::Affine3d& T) { return T * bone.rest_T.translation(); }

// A document on a rig made of a skeleton alone.
kinema::Document document_on(const Skeleton& skeleton) {
  auto rig = std::make_shared<kinema::Model>();
  rig->path = "retarget-target.json";
  rig->format = "course";
  rig->skeleton = skeleton;
  return kinema::make_document(rig);
}

// The pose a document shows at time t of its current clip.
Transforms document_pose(const kinema::Document& doc, double t) {
  const kinema::Clip clip = kinema::engine_clip(doc, doc.state.current);
  Skeleton posed;
  kinema::animate_skeleton_at(doc, clip, t, posed);
  Transforms T;
  kinema::forward_kinematics(posed, T);
  return T;
}

// The figure sways and squats with both feet planted: the pelvis moves on a
// translation track and each leg bends in the plane of its hip, its ankle and
// the way the figure faces (+z), its ankle kept where it stands at rest.
kinema::Clip planted_sway(const Skeleton& skeleton) {
  kinema::Clip clip;
  clip.name = "sway";
  clip.length = 2.0;
  const int pelvis = bone(skeleton, "pelvis");
  kinema::Track offsets{pelvis, kinema::Interpolation::Linear, {}};
  std::vector<kinema::Track> legs;
  for (const char* name : {"thigh_l", "shin_l", "thigh_r", "shin_r"})
    legs.push_back({bone(skeleton, name), kinema::Interpolation::Linear, {}});
  for (int k = 0; k <= 60; ++k) {
    const double t = k / 30.0, phase = M_PI * t;
    const Eigen::Vector3d d(0.05 * std::sin(phase), -0.12 * std::sin(0.5 * phase), 0.08 * std::sin(2 * phase));
    offsets.keys.push_back({t, d});
    for (int side = 0; side < 2; ++side) {
      const Bone& thigh = skeleton[legs[2 * side].bone];
      const Bone& shin = skeleton[legs[2 * side + 1].bone];
      const Eigen::Vector3d hip = thigh.rest_T.translation() + d;
      const Eigen::Vector3d ankle = shin.rest_T * Eigen::Vector3d(shin.length, 0, 0);
      const Eigen::Vector3d reach = ankle - hip;
      const double a = thigh.length, b = shin.length, c = reach.norm();
      const double along = (a * a - b * b + c * c) / (2 * c);
      const Eigen::Vector3d forward = (Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(reach / c) * reach / c).normalized();
      const Eigen::Vector3d knee = hip + along * reach / c + std::sqrt(a * a - along * along) * forward;
      // World turns of thigh and shin from their rest directions, then their angles.
      const Eigen::Matrix3d thigh_turn =
          Eigen::Quaterniond::FromTwoVectors(thigh.rest_T.linear().col(0), knee - hip).toRotationMatrix();
      const Eigen::Matrix3d shin_turn = Eigen::Quaterniond::FromTwoVectors(
                                            thigh_turn * shin.rest_T.linear().col(0), ankle - knee).toRotationMatrix() *
                                        thigh_turn;
      const Eigen::Matrix3d thigh_local = thigh.rest_T.linear().transpose() * thigh_turn * thigh.rest_T.linear();
      const Eigen::Matrix3d shin_local =
          shin.rest_T.linear().transpose() * thigh_turn.transpose() * shin_turn * shin.rest_T.linear();
      legs[2 * side].keys.push_back({t, kinema::xzx_angles_near(thigh_local, Eigen::Vector3d::Zero())});
      legs[2 * side + 1].keys.push_back({t, kinema::xzx_angles_near(shin_local, Eigen::Vector3d::Zero())});
    }
  }
  clip.translation_tracks.push_back(offsets);
  clip.tracks = legs;
  std::sort(clip.tracks.begin(), clip.tracks.end(), [](const kinema::Track& x, const kinema::Track& y) { return x.bone < y.bone; });
  return clip;
}

TEST(BoneMap, NamesReadTheSameAcrossNamingSchemes) {
  using kinema::read_bone_name;
  const auto reads = [](const std::string& name, char side, const std::string& part) {
    const kinema::BoneNameParts parts = read_bone_name(name);
    EXPECT_EQ(parts.side, side) << name;
    EXPECT_EQ(parts.part, part) << name;
  };
  reads("mixamorig:LeftUpLeg", 'L', "thigh");
  reads("thigh.L", 'L', "thigh");
  reads("thigh_l", 'L', "thigh");
  reads("rfemur", 'R', "thigh");
  reads("RightLeg", 'R', "shin");
  reads("shin.R", 'R', "shin");
  reads("LeftForeArm", 'L', "forearm");
  reads("lowerarm_l", 'L', "forearm");
  reads("upper_arm_r", 'R', "upperarm");
  reads("mixamorig:RightArm", 'R', "upperarm");
  reads("lhumerus", 'L', "upperarm");
  reads("clavicle_l", 'L', "shoulder");
  reads("LeftShoulder", 'L', "shoulder");
  reads("Bip01 L Thigh", 'L', "thigh");
  reads("Armature|pelvis", 0, "hips");
  reads("Hips", 0, "hips");
  reads("LHipJoint", 'L', "hipjoint");  // CMU's hip joint is no thigh
  reads("LeftToeBase", 'L', "toe");
  reads("Spine1", 0, "spine1");
}

TEST(BoneMap, PairsEveryBoneOfTheFigureWithItsMixamoName) {
  const Skeleton source = figure().skeleton, target = renamed(source);
  const std::vector<int> map = kinema::find_bone_map(target, source);
  for (std::size_t b = 0; b < map.size(); ++b) EXPECT_EQ(map[b], static_cast<int>(b)) << target[b].name;
  EXPECT_NEAR(kinema::leg_length(source), 0.453125 + 0.421875, 1e-15);
}

TEST(BoneMap, SameNamesWinOverPartsAndEachSourceBoneDrivesOneTarget) {
  Skeleton source(3), target(2);
  source[0].name = "Spine";
  source[1].name = "Spine1";
  source[1].parent = 0;
  source[2].name = "Spine2";
  source[2].parent = 1;
  target[0].name = "spine1";
  target[1].name = "SPINE";
  target[1].parent = 0;
  EXPECT_EQ(kinema::find_bone_map(target, source), (std::vector<int>{1, 0}));
  Skeleton twins(2);
  twins[0].name = "thigh.L";
  twins[1].name = "LeftUpLeg";
  Skeleton one(1);
  one[0].name = "mixamorig:LeftUpLeg";
  EXPECT_EQ(kinema::find_bone_map(twins, one), (std::vector<int>{-1, 0}));  // the same name first
}

// The done-when's first half: onto the same skeleton with other names, the same motion (1e-9).
TEST(Retarget, OntoTheSameSkeletonWithOtherNamesTheMotionIsTheSame) {
  kinema::Model source = figure();
  kinema::Clip sway = planted_sway(source.skeleton);
  for (const kinema::Track& track : source.clips.at(0).tracks)  // the arms wave and the head nods as well
    if (std::none_of(sway.tracks.begin(), sway.tracks.end(), [&](const kinema::Track& t) { return t.bone == track.bone; }))
      sway.tracks.push_back(track);
  std::sort(sway.tracks.begin(), sway.tracks.end(), [](const kinema::Track& x, const kinema::Track& y) { return x.bone < y.bone; });
  source.clips.push_back(sway);
  const int clip = static_cast<int>(source.clips.size()) - 1;

  kinema::Document target = document_on(renamed(source.skeleton));
  const std::vector<int> map = kinema::find_bone_map(target.rig->skeleton, source.skeleton);
  const kinema::RetargetedClip out = kinema::retarget_clip(source, clip, target, map, "sway");
  EXPECT_DOUBLE_EQ(out.root_scale, 1.0);
  ASSERT_EQ(out.clip.tracks.size(), source.skeleton.size());
  ASSERT_EQ(out.clip.translation_tracks.size(), 1u);
  EXPECT_EQ(out.clip.translation_tracks[0].bone, bone(target.rig->skeleton, "mixamorig:Hips"));
  kinema::History history;
  history.execute(target.state, kinema::add_keyed_clip(out.clip));

  // The size: the sum of the bone lengths.
  double size = 0;
  for (const Bone& b : source.skeleton) size += b.length;
  double worst = 0;
  std::size_t samples = 0;
  for (const kinema::Keyframe& key : out.clip.tracks[0].keys) {
    Skeleton posed;
    Transforms S;
    kinema::pose_at(source, clip, key.first, posed, S);
    const Transforms T = document_pose(target, key.first);
    for (std::size_t b = 0; b < S.size(); ++b)
      worst = std::max({worst, (T[b].linear() - S[b].linear()).cwiseAbs().maxCoeff(),
                        (T[b].translation() - S[b].translation()).cwiseAbs().maxCoeff() / size});
    ++samples;
  }
  EXPECT_GE(samples, 61u);  // the 30 fps grid (the sway's keys) and the wave's keys
  EXPECT_LT(worst, 1e-9);
  std::printf("same skeleton, other names: worst %.3g at %zu samples\n", worst, samples);
}

// The done-when's second half: 20 % longer legs and an A-pose rest.
TEST(Retarget, OntoLongerLegsAndAnAPoseFeetStayPlantedAndBonesPointTheSameWay) {
  kinema::Model source = figure();
  source.clips = {planted_sway(source.skeleton)};
  Skeleton longer = renamed(source.skeleton);
  for (const char* leg : {"mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:RightUpLeg", "mixamorig:RightLeg"})
    lengthen(longer, bone(longer, leg), 1.2);
  turn_at_rest(longer, bone(longer, "mixamorig:LeftArm"), Eigen::AngleAxisd(-40 * M_PI / 180, Eigen::Vector3d::UnitZ()));
  turn_at_rest(longer, bone(longer, "mixamorig:RightArm"), Eigen::AngleAxisd(40 * M_PI / 180, Eigen::Vector3d::UnitZ()));
  kinema::Document target = document_on(longer);
  const std::vector<int> map = kinema::find_bone_map(target.rig->skeleton, source.skeleton);
  const kinema::RetargetedClip out = kinema::retarget_clip(source, 0, target, map, "sway");
  EXPECT_NEAR(out.root_scale, 1.2, 1e-12);
  kinema::History history;
  history.execute(target.state, kinema::add_keyed_clip(out.clip));

  const double leg = kinema::leg_length(longer);
  const std::vector<std::pair<int, int>> feet = {{bone(longer, "mixamorig:LeftLeg"), bone(source.skeleton, "shin_l")},
                                                 {bone(longer, "mixamorig:RightLeg"), bone(source.skeleton, "shin_r")}};
  const Transforms rest = document_pose(target, 0.0);
  double slide_at_keys = 0, slide_between = 0, worst_angle = 0, source_slide = 0;
  for (int k = 0; k <= 120; ++k) {
    const double t = k / 60.0;  // the keys and the midpoints between them
    const Transforms T = document_pose(target, t);
    Skeleton posed;
    Transforms S, S0;
    kinema::pose_at(source, 0, t, posed, S);
    kinema::pose_at(source, 0, 0.0, posed, S0);
    for (const auto& [foot, source_foot] : feet) {
      const double slide = (tip(longer[foot], T[foot]) - tip(longer[foot], rest[foot])).norm() / leg;
      (k % 2 ? slide_between : slide_at_keys) = std::max(k % 2 ? slide_between : slide_at_keys, slide);
      const Bone& f = source.skeleton[source_foot];
      if (k % 2 == 0) source_slide = std::max(source_slide, (tip(f, S[source_foot]) - tip(f, S0[source_foot])).norm());
    }
    // Every bone points as its source bone does (to its tip; the A-pose arms too).
    for (std::size_t b = 0; b < longer.size(); ++b) {
      const Bone& s = source.skeleton[map[b]];
      const Eigen::Vector3d mine = tip(longer[b], T[b]) - joint(longer[b], T[b]);
      const Eigen::Vector3d theirs = tip(s, S[map[b]]) - joint(s, S[map[b]]);
      if (mine.norm() > 0 && theirs.norm() > 0)
        worst_angle = std::max(worst_angle, std::acos(std::clamp(mine.normalized().dot(theirs.normalized()), -1.0, 1.0)) * 180 / M_PI);
    }
  }
  EXPECT_LT(source_slide, 1e-12);  // the source's feet are planted at its keys (its own interpolation slides between)
  EXPECT_LT(slide_at_keys, 1e-9);
  EXPECT_LT(slide_between, 0.01);  // the issue's bound, per step between two keys
  EXPECT_LT(worst_angle, 2.0);
  // Without the rest alignment the A-pose arms would point 40° off: the test can tell.
  const Transforms T = document_pose(target, 0.0);
  const int arm = bone(longer, "mixamorig:LeftArm");
  const Eigen::Vector3d arm_dir = (tip(longer[arm], T[arm]) - joint(longer[arm], T[arm])).normalized();
  EXPECT_NEAR(arm_dir.x(), 1.0, 1e-9);  // at the source's T-pose, along +x
  std::printf("longer legs, A-pose: slide %.3g at keys, %.3g between (of the leg), bones within %.3g deg\n",
              slide_at_keys, slide_between, worst_angle);
}

TEST(Retarget, ABvhWalkDrivesTheDefaultFigure) {
  const std::string dir = kinema_test::scratch_dir("retarget_bvh");
  const std::string path = dir + "/walk.bvh";
  std::ofstream(path, std::ios::binary) << bvh_walk::bvh_text();
  const kinema::Model source = kinema::load_model(path);
  ASSERT_FALSE(source.clips.empty());
  kinema::Document target = document_on(figure().skeleton);
  const std::vector<int> map = kinema::find_bone_map(target.rig->skeleton, source.skeleton);
  const Skeleton& fig = target.rig->skeleton;
  EXPECT_EQ(map[bone(fig, "pelvis")], bone(source.skeleton, "Hips"));
  EXPECT_EQ(map[bone(fig, "thigh_l")], bone(source.skeleton, "LeftUpLeg"));
  EXPECT_EQ(map[bone(fig, "shin_l")], bone(source.skeleton, "LeftLeg"));
  EXPECT_EQ(map[bone(fig, "neck")], bone(source.skeleton, "Neck"));
  EXPECT_EQ(map[bone(fig, "thigh_r")], -1);  // the walk has one leg
  const kinema::RetargetedClip out = kinema::retarget_clip(source, 0, target, map, "walk");
  EXPECT_FALSE(out.notes.empty());  // the right leg and the arms keep their angles, and it says so
  kinema::History history;
  history.execute(target.state, kinema::add_keyed_clip(out.clip));
  // The thigh points from the hip to the knee as the BVH's LeftUpLeg does, at every frame.
  const int thigh = bone(fig, "thigh_l"), up_leg = bone(source.skeleton, "LeftUpLeg");
  const int knee = bone(source.skeleton, "LeftLeg");
  double worst = 0;
  for (const kinema::Keyframe& key : out.clip.tracks[0].keys) {
    const Transforms T = document_pose(target, key.first);
    Skeleton posed;
    Transforms S;
    kinema::pose_at(source, 0, key.first, posed, S);
    const Eigen::Vector3d mine = (tip(fig[thigh], T[thigh]) - joint(fig[thigh], T[thigh])).normalized();
    const Eigen::Vector3d theirs =
        (joint(source.skeleton[knee], S[knee]) - joint(source.skeleton[up_leg], S[up_leg])).normalized();
    worst = std::max(worst, (mine - theirs).norm());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(Retarget, ValidateNamesEachRule) {
  const Skeleton skeleton = figure().skeleton;
  const auto job = [&] {
    kinema::RetargetJob j;
    j.source = &skeleton;
    j.target = &skeleton;
    j.map.resize(skeleton.size());
    for (std::size_t b = 0; b < skeleton.size(); ++b) j.map[b] = static_cast<int>(b);
    j.times = {0.0, 0.5};
    j.source_pose = [&](double, Transforms& T) { kinema::forward_kinematics(skeleton, T); };
    return j;
  };
  const auto rejects = [](kinema::RetargetJob j, const std::string& words) {
    try {
      j.Run();
      ADD_FAILURE() << "accepted; expected: " << words;
    } catch (const kinema::Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  kinema::RetargetJob ok = job();
  ok.Run();
  EXPECT_EQ(ok.tracks.size(), skeleton.size());
  for (const kinema::Track& track : ok.tracks)
    for (const kinema::Keyframe& key : track.keys) EXPECT_LT(key.second.norm(), 1e-9);  // rest onto rest
  auto j = job();
  j.target = nullptr;
  rejects(j, "a source and a target skeleton are needed");
  j = job();
  j.map.pop_back();
  rejects(j, "entries for 16 target bones");
  j = job();
  j.map[3] = 99;
  rejects(j, "does not exist");
  j = job();
  j.map[3] = 2;
  rejects(j, "already drives");
  j = job();
  std::fill(j.map.begin(), j.map.end(), -1);
  rejects(j, "no target bone is mapped");
  j = job();
  j.times = {};
  rejects(j, "no sample times");
  j = job();
  j.times = {0.5, 0.5};
  rejects(j, "strictly increasing");
  j = job();
  j.times = {-1.0};
  rejects(j, "non-negative");
  j = job();
  j.root_scale = std::nan("");
  rejects(j, "finite positive");
  j = job();
  j.source_pose = [](double, Transforms& T) { T.assign(2, Eigen::Affine3d::Identity()); };
  rejects(j, "2 transforms");
  j = job();
  j.source_pose = [&](double, Transforms& T) {
    kinema::forward_kinematics(skeleton, T);
    T[4].matrix()(0, 0) = std::nan("");
  };
  rejects(j, "not finite");
}

TEST(Retarget, ABoneMapFileOverridesTheNamesAndNamesItsMistakes) {
  const Skeleton source = figure().skeleton, target = renamed(source);
  const std::string dir = kinema_test::scratch_dir("retarget_map");
  const auto map_from = [&](const std::string& text) {
    std::ofstream(dir + "/map.json", std::ios::binary) << text;
    std::vector<int> map = kinema::find_bone_map(target, source);
    kinema::read_bone_map_file(dir + "/map.json", target, source, map);
    return map;
  };
  const std::vector<int> swapped = map_from(R"({"bones": {"mixamorig:LeftArm": "upper_arm_r", "mixamorig:Head": null}})");
  EXPECT_EQ(swapped[bone(target, "mixamorig:LeftArm")], bone(source, "upper_arm_r"));
  EXPECT_EQ(swapped[bone(target, "mixamorig:RightArm")], -1);  // its source bone went to the left arm
  EXPECT_EQ(swapped[bone(target, "mixamorig:Head")], -1);
  const auto fails = [&](const std::string& text, const std::string& words) {
    try {
      map_from(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const kinema::Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("map.json"), std::string::npos) << e.what();
    }
  };
  fails(R"({"bones": {"tail": "head"}})", "the target has no bone named \"tail\"");
  fails(R"({"bones": {"mixamorig:Head": "skull"}})", "the source has no bone named \"skull\"");
  fails(R"({"bones": {"mixamorig:Head": 3}})", "must be a source bone's name or null");
  fails(R"([1, 2])", "expected {\"bones\"");
  fails("{", "not valid JSON");
}

// Root motion is saved with the clip and read back bit for bit; its keys move and go with the angle keys.
TEST(Retarget, TranslationTracksSurviveTheDocumentFileAndKeyEdits) {
  kinema::Model source = figure();
  source.clips = {planted_sway(source.skeleton)};
  kinema::Document target = document_on(renamed(source.skeleton));
  const std::string dir = kinema_test::scratch_dir("retarget_document");
  const std::string rig_path = dir + "/figure.json";
  {
    // The document needs a rig file to name: the figure's, copied with its mesh and weights.
    const std::string from = kinema_test::source_path("assets/default/figure");
    for (const char* ext : {".json", ".ply", ".dmat"})
      std::filesystem::copy_file(from + ext, dir + "/figure" + ext, std::filesystem::copy_options::overwrite_existing);
  }
  kinema::Document doc = kinema::open_document(rig_path);
  const kinema::RetargetedClip out =
      kinema::retarget_clip(source, 0, doc, kinema::find_bone_map(doc.rig->skeleton, source.skeleton), "sway");
  kinema::History history;
  history.execute(doc.state, kinema::add_keyed_clip(out.clip));
  ASSERT_EQ(doc.state.clip().translation_tracks.size(), 1u);
  kinema::save_document(doc, dir + "/sway.kinema");
  const kinema::Document back = kinema::open_document(dir + "/sway.kinema");
  EXPECT_TRUE(back.state == doc.state);

  const int pelvis = doc.state.clip().translation_tracks[0].bone;
  const double first = doc.state.clip().translation_tracks[0].keys[1].first;
  history.execute(doc.state, kinema::move_keys({{pelvis, first}}, 0.01));
  EXPECT_EQ(doc.state.clip().translation_tracks[0].keys[1].first, first + 0.01);
  history.execute(doc.state, kinema::delete_keys({{pelvis, first + 0.01}}));
  EXPECT_EQ(doc.state.clip().translation_tracks[0].keys.size(), out.clip.translation_tracks[0].keys.size() - 1);
  EXPECT_THROW(history.execute(doc.state, kinema::set_clip_length(1.0)), kinema::Error);
  history.undo(doc.state);
  history.undo(doc.state);
  EXPECT_TRUE(back.state == doc.state);

  kinema::DocumentClip bad = out.clip;
  bad.name = "bad";
  bad.translation_tracks[0].keys[3].second.x() = std::nan("");
  EXPECT_THROW(history.execute(doc.state, kinema::add_keyed_clip(bad)), kinema::Error);
  bad = out.clip;
  EXPECT_THROW(history.execute(doc.state, kinema::add_keyed_clip(bad)), kinema::Error);  // the name is taken
}

}  // namespace
