// Files read through Assimp (load_assimp.h), written here by hand:
//   - an OBJ without a skin opens as one rigid part, its corners as written
//   - a BVH plays as the file says: every joint at every frame where forward
//     kinematics of the file's own channels puts it (a reference computed
//     here from the same numbers), within 1e-6 of the size, and the clip
//     keeps the frame time
//   - FBX blend shapes are morph targets and their keys the mesh's weights
//     channel (fuzz/seeds/assimp/blend_shapes.fbx, written by hand): each
//     channel's full shape, its deltas in rest space, and the keyed weights
//     between keys, also for a take that moves no node
//   - a file Assimp cannot read, and an OBJ whose material library lies
//     outside its folder (which is not read), are handled with errors or
//     defaults that name the file
// (FBX files from Blender are checked against Blender's own pose by
// scripts/fbx_blender_check.py; see docs/import.md.)
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "bvh_walk.h"
#include "kinema/document/opened_file.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/morph_targets.h"
#include "kinema/runtime/pose_at.h"
#include "test_assets.h"

using namespace bvh_walk;

namespace {

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Joint positions at frame k by the BVH rules: local = T(offset [+ the root's
// position]) · R(first channel) · R(second) · R(third).
std::vector<Eigen::Vector3d> reference_joints(int k) {
  const std::vector<double> channels = frame_channels(k);
  std::vector<Eigen::Affine3d> global(kJoints.size());
  std::vector<Eigen::Vector3d> out;
  for (std::size_t j = 0; j < kJoints.size(); ++j) {
    Eigen::Affine3d local = Eigen::Affine3d::Identity();
    Eigen::Vector3d t = kJoints[j].offset;
    if (kJoints[j].parent < 0) t += Eigen::Vector3d(channels[0], channels[1], channels[2]);
    local.translate(t);
    for (int a = 0; a < 3; ++a) {
      const char axis = kJoints[j].rotation_order[a];
      const Eigen::Vector3d unit = axis == 'X' ? Eigen::Vector3d::UnitX() : axis == 'Y' ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
      local.rotate(Eigen::AngleAxisd(channels[3 + 3 * j + a] * M_PI / 180.0, unit));
    }
    global[j] = kJoints[j].parent < 0 ? local : global[kJoints[j].parent] * local;
    out.push_back(global[j].translation());
  }
  return out;
}

}  // namespace

TEST(AssimpImport, ObjWithoutASkinOpensAsOneRigidPart) {
  const std::string dir = kinema_test::scratch_dir("assimp_obj");
  const std::string path = write(dir, "box.obj",
                                 "o box\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nv 0 0 3\nv 2 0 3\nv 2 1 3\nv 0 1 3\n"
                                 "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const kinema::Model model = kinema::load_model(path);
  EXPECT_EQ(model.format, "obj");
  ASSERT_EQ(model.skeleton.size(), 1u);
  EXPECT_EQ(model.skeleton[0].name, "box");
  ASSERT_EQ(model.rigid_parts.size(), 1u);
  EXPECT_EQ(model.V.rows(), 8);
  EXPECT_EQ(model.F.rows(), 12);  // each quad in two triangles
  std::set<std::array<double, 3>> corners;
  for (Eigen::Index v = 0; v < model.V.rows(); ++v) corners.insert({model.V(v, 0), model.V(v, 1), model.V(v, 2)});
  const std::set<std::array<double, 3>> written = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0},
                                                   {0, 0, 3}, {2, 0, 3}, {2, 1, 3}, {0, 1, 3}};
  EXPECT_EQ(corners, written);
  EXPECT_FALSE(model.read_notes.empty());
}

TEST(AssimpImport, BvhPlaysAsTheFileSays) {
  const std::string path = write(kinema_test::scratch_dir("assimp_bvh"), "walk.bvh", bvh_text());
  const kinema::Model model = kinema::load_model(path);
  EXPECT_EQ(model.format, "bvh");
  ASSERT_EQ(model.clips.size(), 1u);
  // Key times pass through glTF's single precision.
  EXPECT_NEAR(model.clips[0].end() - model.clips[0].start(), (kFrames - 1) * kFrameTime, 1e-6);
  std::map<std::string, int> bone;
  for (std::size_t b = 0; b < model.skeleton.size(); ++b) bone[model.skeleton[b].name] = static_cast<int>(b);
  for (const BvhJoint& j : kJoints) ASSERT_TRUE(bone.count(j.name)) << j.name;
  double size = 0.0, worst = 0.0;
  for (int k = 0; k < kFrames; ++k) {
    const std::vector<Eigen::Vector3d> expected = reference_joints(k);
    kinema::Skeleton posed;
    kinema::Transforms T;
    kinema::pose_at(model, 0, model.clips[0].start() + k * kFrameTime, posed, T);
    for (std::size_t j = 0; j < kJoints.size(); ++j) {
      const int b = bone[kJoints[j].name];
      const Eigen::Vector3d joint = T[b] * model.skeleton[b].rest_T.translation();
      worst = std::max(worst, (joint - expected[j]).norm());
      size = std::max(size, expected[j].norm());
    }
  }
  std::cout << "BVH joints from the file's forward kinematics: " << worst << " (" << worst / size << " of the size)\n";
  EXPECT_LE(worst, 1e-6 * size);
}

namespace {

// The quad's vertex at (x, y) of its rest plane z = 0.
int vertex_at(const kinema::Model& model, double x, double y) {
  for (Eigen::Index v = 0; v < model.V.rows(); ++v)
    if (model.V(v, 0) == x && model.V(v, 1) == y && model.V(v, 2) == 0) return static_cast<int>(v);
  return -1;
}

// The morphed heights (z) of the quad's corners (0, 1), (1, 0) and (1, 1) at time t of clip 0.
Eigen::Vector3d morphed_heights(const kinema::Model& model, double t) {
  kinema::MorphWeights weights = kinema::default_morph_weights(model.morphs);
  kinema::apply_clip_morphs(model.clips[0], t, weights);
  Eigen::MatrixXd MV, MN;
  kinema::morph_mesh(model.morphs, weights, model.V, model.N, MV, MN);
  return {MV(vertex_at(model, 0, 1), 2), MV(vertex_at(model, 1, 0), 2), MV(vertex_at(model, 1, 1), 2)};
}

std::string blend_shapes_fbx() {
  std::ifstream in(kinema_test::source_path("fuzz/seeds/assimp/blend_shapes.fbx"), std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST(AssimpImport, FbxBlendShapesAreMorphTargetsAndTheirKeysTheWeights) {
  const kinema::Model model = kinema::load_model(kinema_test::source_path("fuzz/seeds/assimp/blend_shapes.fbx"));
  ASSERT_EQ(model.morphs.size(), 1u);
  const kinema::MorphSet& set = model.morphs[0];
  ASSERT_EQ(set.targets.size(), 2u);
  EXPECT_EQ(set.targets[0].name, "smile");
  EXPECT_EQ(set.targets[1].name, "frown");
  // Assimp gives no channel's own weight without in-betweens; "frown" has one, so its 40 % is known.
  EXPECT_EQ(set.default_weights, (std::vector<double>{0.0, 0.4f}));
  ASSERT_EQ(model.V.rows(), 4);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}})
    ASSERT_GE(vertex_at(model, x, y), 0) << x << ", " << y;
  // The frown's full shape (z = 1 at (0, 1)) and not its in-between (0.2); the in-between is named as left out.
  EXPECT_EQ(set.targets[1].vertices, std::vector<int>{vertex_at(model, 0, 1)});
  EXPECT_EQ(set.targets[1].position_deltas, Eigen::RowVector3d(0, 0, 1));
  EXPECT_TRUE(std::any_of(model.unkept.begin(), model.unkept.end(),
                          [](const std::string& line) { return line.find("in-between") != std::string::npos; }));
  // Smile keyed 0, 1, 0.5 at 0, 0.5, 1 s, linear between: 0.5 at 0.25 s and 0.75 at 0.75 s; the frown keeps 0.4.
  ASSERT_EQ(model.clips.size(), 1u);
  EXPECT_EQ(model.clips[0].name, "Take 001");
  const double tolerance = 1e-6;  // weights and times pass through glTF's single precision
  EXPECT_TRUE(morphed_heights(model, 0.0).isApprox(Eigen::Vector3d(0.4, 0, 0), tolerance));
  EXPECT_TRUE(morphed_heights(model, 0.25).isApprox(Eigen::Vector3d(0.4, 0.25, 0.5), tolerance));
  EXPECT_TRUE(morphed_heights(model, 0.75).isApprox(Eigen::Vector3d(0.4, 0.375, 0.75), tolerance));
  EXPECT_TRUE(morphed_heights(model, 1.0).isApprox(Eigen::Vector3d(0.4, 0.25, 0.5), tolerance));
}

// The quad skinned to a bone, its node scaled by 2 and raised by 3: the rest
// mesh and the blend shapes' deltas are in the bind pose's space.
TEST(AssimpImport, BlendShapesOfASkinnedMeshAreInItsRestSpace) {
  std::string text = blend_shapes_fbx();
  const auto replace = [&](const std::string& from, const std::string& to) {
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
  };
  replace("\t\tProperties70:  {\n\t\t}\n", R"(		Properties70:  {
			P: "Lcl Translation", "Lcl Translation", "", "A",0,0,3
			P: "Lcl Scaling", "Lcl Scaling", "", "A",2,2,2
		}
	}
	Model: 2100, "Model::jaw", "LimbNode" {
		Version: 232
		Properties70:  {
			P: "Lcl Translation", "Lcl Translation", "", "A",0,0,3
		}
	}
	Deformer: 4100, "Deformer::skin", "Skin" {
		Version: 101
	}
	Deformer: 4200, "SubDeformer::jaw", "Cluster" {
		Version: 100
		Indexes: *4 {
			a: 0,1,2,3
		}
		Weights: *4 {
			a: 1,1,1,1
		}
		Transform: *16 {
			a: 2,0,0,0,0,2,0,0,0,0,2,0,0,0,3,1
		}
		TransformLink: *16 {
			a: 1,0,0,0,0,1,0,0,0,0,1,0,0,0,3,1
		}
)");
  replace("\tC: \"OO\",2000,0\n", "\tC: \"OO\",2000,0\n\tC: \"OO\",2100,0\n\tC: \"OO\",4100,1000\n\tC: \"OO\",4200,4100\n\tC: \"OO\",2100,4200\n");
  const kinema::Model model = kinema::load_model(write(kinema_test::scratch_dir("assimp_skinned_shapes"), "face.fbx", text));
  ASSERT_EQ(model.skeleton.size(), 1u);
  EXPECT_EQ(model.skeleton[0].name, "jaw");
  EXPECT_TRUE(model.rigid_parts.empty());
  ASSERT_EQ(model.V.rows(), 4);
  ASSERT_EQ(model.morphs.size(), 1u);
  // Corner (x, y) of the quad rests at (2x, 2y, 3); the smile raised (1, 0) by 0.5 and (1, 1) by 1 in the file.
  std::map<std::pair<double, double>, int> corner;
  for (Eigen::Index v = 0; v < model.V.rows(); ++v) {
    EXPECT_NEAR(model.V(v, 2), 3.0, 1e-6);
    corner[{std::round(model.V(v, 0)), std::round(model.V(v, 1))}] = static_cast<int>(v);
  }
  const kinema::MorphTarget& smile = model.morphs[0].targets[0];
  ASSERT_EQ(smile.vertices.size(), 2u);
  for (std::size_t k = 0; k < smile.vertices.size(); ++k) {
    const int v = smile.vertices[k];
    const double expected = v == corner[{2.0, 0.0}] ? 1.0 : v == corner[{2.0, 2.0}] ? 2.0 : -1.0;
    EXPECT_LT((smile.position_deltas.row(k) - Eigen::RowVector3d(0, 0, expected)).norm(), 1e-6) << "vertex " << v;
  }
}

// Assimp 5.2 offsets blend shape keys by its start-time sentinel (1e10) when
// the take states no span (LocalStart, LocalStop) and moves no node; the
// import takes it off again.
TEST(AssimpImport, BlendShapeKeysOfATakeThatMovesNoNodeKeepTheirTimes) {
  std::string text = blend_shapes_fbx();
  for (const std::string line : {"\tC: \"OP\",8100,2000, \"Lcl Translation\"\n",
                                 "\t\t\tP: \"LocalStart\", \"KTime\", \"Time\", \"\",0\n",
                                 "\t\t\tP: \"LocalStop\", \"KTime\", \"Time\", \"\",46186158000\n"}) {
    ASSERT_NE(text.find(line), std::string::npos) << line;
    text.erase(text.find(line), line.size());
  }
  const kinema::Model model = kinema::load_model(write(kinema_test::scratch_dir("assimp_shapes_only"), "face.fbx", text));
  ASSERT_EQ(model.clips.size(), 1u);
  EXPECT_NEAR(model.clips[0].start(), 0.0, 1e-5);
  EXPECT_NEAR(model.clips[0].end(), 1.0, 1e-5);
  EXPECT_TRUE(morphed_heights(model, 0.5).isApprox(Eigen::Vector3d(0.4, 0.5, 1.0), 1e-5));
}

// Assimp 5.2 skips a Collada mesh under a morph controller ("Unable to find
// geometry for ID ..."), and then draws the nodes as a mesh of its own: the
// stand-in is not taken for the file's mesh, and with nothing else to show
// the error says what Assimp skipped.
TEST(AssimpImport, AColladaMeshAssimpSkipsIsNamedAndNotReplacedByItsStandIn) {
  const std::string source = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<library_geometries>
<geometry id="base" name="base"><mesh>
<source id="base-pos"><float_array id="base-pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#base-pos-array" count="3" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
<vertices id="base-verts"><input semantic="POSITION" source="#base-pos"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="#base-verts" offset="0"/><p>0 1 2</p></triangles>
</mesh></geometry>
</library_geometries>
<library_controllers>
<controller id="face-morph"><morph source="#base" method="NORMALIZED">
<source id="face-morph-targets"><IDREF_array id="face-morph-targets-array" count="1">base</IDREF_array>
<technique_common><accessor source="#face-morph-targets-array" count="1" stride="1"><param name="IDREF" type="IDREF"/></accessor></technique_common></source>
<source id="face-morph-weights"><float_array id="face-morph-weights-array" count="1">0.5</float_array>
<technique_common><accessor source="#face-morph-weights-array" count="1" stride="1"><param name="MORPH_WEIGHT" type="float"/></accessor></technique_common></source>
<targets><input semantic="MORPH_TARGET" source="#face-morph-targets"/><input semantic="MORPH_WEIGHT" source="#face-morph-weights"/></targets>
</morph></controller>
</library_controllers>
<library_visual_scenes><visual_scene id="Scene"><node id="face" name="face"><instance_controller url="#face-morph"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)";
  const std::string path = write(kinema_test::scratch_dir("assimp_collada_morph"), "face.dae", source);
  try {
    const kinema::Model model = kinema::load_model(path);
    EXPECT_FALSE(model.morphs.empty()) << "read as a mesh of " << model.V.rows() << " vertices without its morph";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("Assimp skipped: Collada: Unable to find geometry for ID \"face-morph\""),
              std::string::npos) << e.what();
  }
}

TEST(AssimpImport, AFileAssimpCannotReadIsAnErrorNamingIt) {
  const std::string path = write(kinema_test::scratch_dir("assimp_garbage"), "rig.fbx", std::string(4096, '\x5a'));
  try {
    kinema::load_model(path);
    FAIL() << "garbage loaded";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("Assimp cannot read it"), std::string::npos) << e.what();
  }
}

TEST(AssimpImport, AMaterialLibraryOutsideTheFolderIsNotRead) {
  const std::string root = kinema_test::scratch_dir("assimp_outside");
  std::filesystem::create_directories(root + "/rig");
  write(root, "outside.mtl", "newmtl paint\nKd 1 0 0\n");
  write(root + "/rig", "inside.mtl", "newmtl paint\nKd 0 1 0\n");
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl paint\nf 1 2 3\n";
  const kinema::Model inside = kinema::load_model(write(root + "/rig", "inside.obj", "mtllib inside.mtl\n" + triangle));
  // The triangle's material (an OBJ's materials start with Assimp's default one).
  auto colour = [](const kinema::Model& m) -> Eigen::Vector3d {
    return m.face_material.empty() || m.face_material[0] < 0 ? Eigen::Vector3d(-1, -1, -1)
                                                            : Eigen::Vector3d(m.materials[m.face_material[0]].base_colour.head<3>());
  };
  EXPECT_EQ(colour(inside), Eigen::Vector3d(0, 1, 0));
  const kinema::Model outside = kinema::load_model(write(root + "/rig", "outside.obj", "mtllib ../outside.mtl\n" + triangle));
  EXPECT_NE(colour(outside), Eigen::Vector3d(1, 0, 0)) << "read ../outside.mtl";
}
