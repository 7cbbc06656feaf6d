// `kinema pose doc.kinema --time T` of a document with morph keys shows the
// keyed weights: the same mesh as posing the rig at that time with
// --morph MESH:TARGET=W, W worked out by hand from the keys. The rig is
// gltf_morph_rigs.h's morph_chain_rig (mesh "face", targets "smile" and
// "blink", a 2 s clip).
#include <gtest/gtest.h>

#include <memory>

#include "cli_run.h"
#include "engine/gltf_morph_rigs.h"
#include "kinema/document/document_file.h"
#include "kinema/offline/load_gltf.h"
#include "obj_file.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_kinema;

namespace {

Eigen::MatrixXd pose(const std::string& file, const std::string& options, const std::string& out) {
  const auto result = run_kinema("pose " + quoted(file) + " " + options + " --out " + quoted(out));
  EXPECT_EQ(result.status, 0) << result.output;
  return kinema_test::obj_vertices(out);
}

}  // namespace

TEST(MorphDocumentCli, PoseOfADocumentShowsItsMorphKeys) {
  const std::string dir = kinema_test::scratch_dir("morph_document_cli");
  const std::string rig = dir + "/face.gltf", document = dir + "/doc.kinema";
  gltf_test::morph_chain_rig().write_gltf(rig);
  kinema::Document doc = kinema::make_document(std::make_shared<const kinema::Model>(kinema::load_gltf(rig)));
  kinema::MorphTrack blink;
  blink.set = 0;
  blink.target = 1;
  blink.interpolation = kinema::Interpolation::Linear;
  blink.keys = {{0.0, 0.2}, {2.0, 1.0}};
  doc.state.clip().morph_tracks = {blink};
  kinema::save_document(doc, document);

  // Linear from 0.2 at 0 s to 1.0 at 2 s: 0.4 at 0.5 s, 0.8 at 1.5 s.
  for (const auto& [t, w] : {std::pair<double, const char*>{0.5, "0.4"}, {1.5, "0.8"}}) {
    const std::string time = "--time " + std::to_string(t);
    const Eigen::MatrixXd keyed = pose(document, time, dir + "/keyed.obj");
    const Eigen::MatrixXd expected = pose(rig, time + " --morph face:blink=" + w, dir + "/expected.obj");
    const Eigen::MatrixXd channel = pose(rig, time, dir + "/channel.obj");
    ASSERT_EQ(keyed.rows(), expected.rows());
    EXPECT_LT((keyed - expected).cwiseAbs().maxCoeff(), 1e-6) << "t = " << t;
    EXPECT_GT((keyed - channel).cwiseAbs().maxCoeff(), 0.01) << "the keys must move the mesh off the channel's pose";
  }
}
