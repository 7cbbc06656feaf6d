#pragma once
// The skin weights of a document once the user paints them: every vertex's
// influences (bone, weight), in a persistent table, so that each undo step of
// a stroke holds what the stroke changed and not a copy of every weight.
//
// Vertices are stored in chunks of kWeightChunk, chunks in groups of
// kWeightFanout and groups in sections of kWeightFanout; a table is a list of
// sections. Tables are immutable and share what they have in common:
// with_rows() copies only the chunks (and their groups and sections) that
// hold a changed vertex, so that the states before and after a stroke share
// all the rest. A stroke over 1,500 vertices of a 100k-vertex mesh costs
// about 60 KB (tests/engine/weight_painting_test.cpp). A DocumentState holds a table only once its
// weights were painted; until then the rig's own weights are the weights.
//
// Rows are kept in float, as the compact skin and the GPU use weights; a
// vertex never painted keeps the rig's own weights exactly (double in a
// course rig's W), since compact_skin() and dense() take those from the rig.
//
// from_rig      the rig's weights as rows: a course rig's dense W through each
//               bone's weight column, a glTF rig's compact skin (a vertex with
//               no weight has no influences); zero weights are left out. With
//               document_bone (#rig bones, RigBones::document_bone), rig bone
//               r's weights are document bone document_bone[r]'s (none for -1)
// with_bone_deleted  a new table without document bone `bone`: `heir` takes
//               its weights (no bone for -1, refused where it held any) and
//               the bones after it shift down by one; the vertices it weighted
//               are painted with their new rows, the others keep theirs exactly
//               (a new table, shared with none: deleting is rare)
// row(j)        vertex j's influences, sorted by bone
// painted(j)    whether vertex j's row was set by with_rows
// with_rows     a new table with the given rows replaced (and painted)
// compact_skin  the influences for skinning (build_compact_skin)
// dense         #V×#columns weights for a course rig's bones (weight_index)
#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "kinema/rigging/weight_brush.h"
#include "kinema/runtime/model.h"

namespace kinema {

constexpr int kWeightChunk = 8;
constexpr int kWeightFanout = 16;

class PaintedWeights {
 public:
  static std::shared_ptr<const PaintedWeights> from_rig(std::shared_ptr<const Model> rig,
                                                        const std::vector<int>& document_bone = {});

  int vertex_count() const { return vertices_; }
  InfluenceSpan row(int vertex) const;
  bool painted(int vertex) const;
  std::shared_ptr<const PaintedWeights> with_rows(const std::vector<std::pair<int, InfluenceRow>>& rows) const;
  std::shared_ptr<const PaintedWeights> with_bone_deleted(int bone, int heir) const;

  CompactSkin compact_skin(const Skeleton& skeleton) const;
  Eigen::MatrixXd dense(const Skeleton& skeleton) const;

  // Exact comparison, cheap where the tables share chunks.
  bool same_as(const PaintedWeights& other) const;

 private:
  struct Chunk {
    std::array<std::uint8_t, kWeightChunk + 1> offsets{};
    std::uint8_t painted = 0;  // bit k: vertex k of the chunk was painted
    std::vector<StoredInfluence> influences;
  };
  struct Group {
    std::array<std::shared_ptr<const Chunk>, kWeightFanout> chunks;
  };
  struct Section {
    std::array<std::shared_ptr<const Group>, kWeightFanout> groups;
  };
  const Chunk& chunk_of(int vertex) const;
  // Builds every chunk from row_of(vertex, bones, weights), which returns whether the row is painted.
  void fill(const std::function<bool(int, std::vector<int>&, std::vector<double>&)>& row_of);
  // The rig's own row of a vertex, in double (its W, or its compact skin), by document bone.
  void rig_row(int vertex, std::vector<int>& bones, std::vector<double>& weights) const;

  std::shared_ptr<const Model> rig_;
  std::vector<int> column_bone_;    // rig W column -> rig bone
  std::vector<int> document_bone_;  // rig bone -> document bone, -1 for none
  int vertices_ = 0;
  std::vector<std::shared_ptr<const Section>> sections_;
};

}  // namespace kinema
