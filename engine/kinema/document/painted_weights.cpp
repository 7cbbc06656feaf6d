#include "kinema/document/painted_weights.h"

#include <algorithm>
#include <functional>
#include <map>

#include "kinema/runtime/compact_skin.h"
#include "kinema/runtime/error.h"

namespace kinema {
namespace {

constexpr int kGroupVertices = kWeightChunk * kWeightFanout;
constexpr int kSectionVertices = kGroupVertices * kWeightFanout;

// A chunk's offsets are bytes: up to 255 influences for its 8 vertices, 31
// each, more than any skin keeps once renormalised by bind or the brush.
constexpr std::size_t kMaxChunkInfluences = 255;

void append_row(std::vector<StoredInfluence>& to, InfluenceSpan row) { to.insert(to.end(), row.first, row.first + row.count); }

}  // namespace

void PaintedWeights::rig_row(int vertex, std::vector<int>& bones, std::vector<double>& weights) const {
  bones.clear();
  weights.clear();
  const Model& rig = *rig_;
  std::map<int, double> sum;  // by document bone, so that two rig bones one bone took sum
  if (rig.W.rows() == rig.V.rows() && rig.W.cols() > 0) {
    for (Eigen::Index c = 0; c < rig.W.cols(); ++c)
      if (rig.W(vertex, c) != 0.0 && column_bone_[c] >= 0 && document_bone_[column_bone_[c]] >= 0)
        sum[document_bone_[column_bone_[c]]] += rig.W(vertex, c);
  } else if (rig.skin.influences > 0) {
    const int count = static_cast<int>(rig.skeleton.size());
    for (int k = 0; k < rig.skin.influences; ++k) {
      const std::size_t slot = static_cast<std::size_t>(vertex) * rig.skin.influences + k;
      const int bone = rig.skin.bones()[slot];
      if (bone < count && rig.skin.weights[slot] != 0.0f && document_bone_[bone] >= 0)
        sum[document_bone_[bone]] += rig.skin.weights[slot];
    }
  }
  for (const auto& [bone, weight] : sum) {
    bones.push_back(bone);
    weights.push_back(weight);
  }
}

std::shared_ptr<const PaintedWeights> PaintedWeights::from_rig(std::shared_ptr<const Model> rig,
                                                               const std::vector<int>& document_bone) {
  auto table = std::make_shared<PaintedWeights>();
  table->vertices_ = static_cast<int>(rig->V.rows());
  table->document_bone_ = document_bone;
  if (document_bone.empty())
    for (std::size_t i = 0; i < rig->skeleton.size(); ++i) table->document_bone_.push_back(static_cast<int>(i));
  if (table->document_bone_.size() != rig->skeleton.size())
    throw Error(rig->path, "weights", std::to_string(document_bone.size()) + " document bones for the rig's " +
                                          std::to_string(rig->skeleton.size()));
  table->column_bone_.assign(std::max<Eigen::Index>(rig->W.cols(), 0), -1);
  for (size_t i = 0; i < rig->skeleton.size(); ++i)
    if (rig->skeleton[i].weight_index >= 0 && rig->skeleton[i].weight_index < rig->W.cols())
      table->column_bone_[rig->skeleton[i].weight_index] = static_cast<int>(i);
  table->rig_ = std::move(rig);
  table->fill([&](int vertex, std::vector<int>& bones, std::vector<double>& weights) {
    table->rig_row(vertex, bones, weights);
    return false;
  });
  return table;
}

void PaintedWeights::fill(const std::function<bool(int, std::vector<int>&, std::vector<double>&)>& row_of) {
  sections_.clear();
  std::vector<int> bones;
  std::vector<double> weights;
  for (int section_start = 0; section_start < vertices_; section_start += kSectionVertices) {
    auto section = std::make_shared<Section>();
    for (int g = 0; g < kWeightFanout && section_start + g * kGroupVertices < vertices_; ++g) {
      auto group = std::make_shared<Group>();
      for (int c = 0; c < kWeightFanout; ++c) {
        const int chunk_start = section_start + g * kGroupVertices + c * kWeightChunk;
        if (chunk_start >= vertices_) break;
        auto chunk = std::make_shared<Chunk>();
        for (int k = 0; k < kWeightChunk; ++k) {
          chunk->offsets[k] = static_cast<std::uint8_t>(chunk->influences.size());
          if (chunk_start + k >= vertices_) continue;
          if (row_of(chunk_start + k, bones, weights)) chunk->painted |= static_cast<std::uint8_t>(1u << k);
          if (chunk->influences.size() + bones.size() > kMaxChunkInfluences)
            throw Error(rig_->path, "weights", "vertex " + std::to_string(chunk_start + k) + " has too many weights to paint (" +
                                                   std::to_string(bones.size()) + ")");
          for (size_t i = 0; i < bones.size(); ++i)
            chunk->influences.push_back({static_cast<std::uint16_t>(bones[i]), static_cast<float>(weights[i])});
        }
        chunk->offsets[kWeightChunk] = static_cast<std::uint8_t>(chunk->influences.size());
        chunk->influences.shrink_to_fit();
        group->chunks[c] = std::move(chunk);
      }
      section->groups[g] = std::move(group);
    }
    sections_.push_back(std::move(section));
  }
}

const PaintedWeights::Chunk& PaintedWeights::chunk_of(int vertex) const {
  const Section& section = *sections_[vertex / kSectionVertices];
  const Group& group = *section.groups[(vertex % kSectionVertices) / kGroupVertices];
  return *group.chunks[(vertex % kGroupVertices) / kWeightChunk];
}

InfluenceSpan PaintedWeights::row(int vertex) const {
  const Chunk& chunk = chunk_of(vertex);
  const int k = vertex % kWeightChunk;
  return {chunk.influences.data() + chunk.offsets[k], static_cast<std::size_t>(chunk.offsets[k + 1] - chunk.offsets[k])};
}

bool PaintedWeights::painted(int vertex) const { return chunk_of(vertex).painted >> (vertex % kWeightChunk) & 1; }

std::shared_ptr<const PaintedWeights> PaintedWeights::with_rows(
    const std::vector<std::pair<int, InfluenceRow>>& rows) const {
  auto table = std::make_shared<PaintedWeights>(*this);
  std::map<int, std::map<int, const InfluenceRow*>> by_chunk;  // chunk index -> vertex in it -> row
  for (const auto& [vertex, row] : rows) {
    if (vertex < 0 || vertex >= vertices_) throw Error("weights", "", "vertex " + std::to_string(vertex) + " is not in the mesh");
    by_chunk[vertex / kWeightChunk][vertex % kWeightChunk] = &row;
  }
  std::map<int, std::shared_ptr<Section>> sections;
  std::map<int, std::shared_ptr<Group>> groups;
  std::vector<StoredInfluence> stored;
  for (const auto& [chunk_index, changed] : by_chunk) {
    const int vertex0 = chunk_index * kWeightChunk;
    const int section_index = vertex0 / kSectionVertices, group_index = vertex0 / kGroupVertices;
    auto& section = sections[section_index];
    if (!section) section = std::make_shared<Section>(*sections_[section_index]);
    auto& group = groups[group_index];
    if (!group) group = std::make_shared<Group>(*section->groups[group_index % kWeightFanout]);
    const Chunk& old = *group->chunks[chunk_index % kWeightFanout];
    auto chunk = std::make_shared<Chunk>();
    chunk->painted = old.painted;
    for (int k = 0; k < kWeightChunk; ++k) {
      chunk->offsets[k] = static_cast<std::uint8_t>(chunk->influences.size());
      InfluenceSpan span{old.influences.data() + old.offsets[k], static_cast<std::size_t>(old.offsets[k + 1] - old.offsets[k])};
      const auto found = changed.find(k);
      if (found != changed.end()) {
        stored.clear();
        for (const Influence& influence : *found->second) {
          if (influence.bone < 0 || influence.bone > 65535)
            throw Error("weights", "", "vertex " + std::to_string(vertex0 + k) + " names bone " + std::to_string(influence.bone));
          stored.push_back({static_cast<std::uint16_t>(influence.bone), static_cast<float>(influence.weight)});
        }
        span = {stored.data(), stored.size()};
        chunk->painted |= static_cast<std::uint8_t>(1u << k);
      }
      if (chunk->influences.size() + span.size() > kMaxChunkInfluences)
        throw Error("weights", "", "vertex " + std::to_string(vertex0 + k) + " has too many weights (" + std::to_string(span.size()) + ")");
      append_row(chunk->influences, span);
    }
    chunk->offsets[kWeightChunk] = static_cast<std::uint8_t>(chunk->influences.size());
    chunk->influences.shrink_to_fit();
    group->chunks[chunk_index % kWeightFanout] = std::move(chunk);
  }
  for (auto& [group_index, group] : groups)
    sections[group_index * kGroupVertices / kSectionVertices]->groups[group_index % kWeightFanout] = std::move(group);
  for (auto& [section_index, section] : sections) table->sections_[section_index] = std::move(section);
  return table;
}

std::shared_ptr<const PaintedWeights> PaintedWeights::with_bone_deleted(int bone, int heir) const {
  const auto moved = [&](int b) {
    if (b == bone) b = heir;
    return b > bone ? b - 1 : b;
  };
  auto table = std::make_shared<PaintedWeights>(*this);
  for (int& d : table->document_bone_) d = d < 0 ? d : moved(d);
  // Every row is made again, since a row never painted stores the rig's
  // under the old bone numbers: a painted one and one the bone weighted get
  // their bones moved (and painted), the others the rig's through the new map.
  table->fill([&](int j, std::vector<int>& bones, std::vector<double>& weights) {
    bones.clear();
    weights.clear();
    const bool was_painted = painted(j);
    if (was_painted) {
      for (const Influence& influence : row(j)) {
        bones.push_back(influence.bone);
        weights.push_back(influence.weight);
      }
    } else {
      rig_row(j, bones, weights);
      if (std::find(bones.begin(), bones.end(), bone) == bones.end()) {
        table->rig_row(j, bones, weights);
        return false;
      }
    }
    std::map<int, double> sum;
    for (std::size_t k = 0; k < bones.size(); ++k) {
      if (bones[k] == bone && heir < 0 && weights[k] != 0.0)
        throw Error("weights", "", "vertex " + std::to_string(j) + " is weighted to the bone, which has neither parent nor child to take its weights");
      if (moved(bones[k]) >= 0) sum[moved(bones[k])] += weights[k];
    }
    bones.clear();
    weights.clear();
    for (const auto& [b, w] : sum) {
      bones.push_back(b);
      weights.push_back(w);
    }
    return true;
  });
  return table;
}

CompactSkin PaintedWeights::compact_skin(const Skeleton& skeleton) const {
  std::vector<std::vector<int>> bones(vertices_);
  std::vector<std::vector<double>> weights(vertices_);
  for (int j = 0; j < vertices_; ++j) {
    if (!painted(j)) {
      rig_row(j, bones[j], weights[j]);
      continue;
    }
    for (const Influence& influence : row(j)) {
      bones[j].push_back(influence.bone);
      weights[j].push_back(influence.weight);
    }
  }
  CompactSkin skin;
  build_compact_skin(skeleton, rig_->V, bones, weights, kMaxInfluences, skin);
  return skin;
}

Eigen::MatrixXd PaintedWeights::dense(const Skeleton& skeleton) const {
  Eigen::MatrixXd W = rig_->W;
  for (int j = 0; j < vertices_; ++j) {
    if (!painted(j)) continue;
    W.row(j).setZero();
    for (const Influence& influence : row(j)) {
      const int column = skeleton[influence.bone].weight_index;
      if (column >= 0 && column < W.cols()) W(j, column) += influence.weight;
    }
  }
  return W;
}

bool PaintedWeights::same_as(const PaintedWeights& other) const {
  if (vertices_ != other.vertices_ || rig_ != other.rig_ || document_bone_ != other.document_bone_) return false;
  for (size_t s = 0; s < sections_.size(); ++s) {
    if (sections_[s] == other.sections_[s]) continue;
    for (int g = 0; g < kWeightFanout; ++g) {
      const auto& ga = sections_[s]->groups[g];
      const auto& gb = other.sections_[s]->groups[g];
      if (ga == gb) continue;
      if (!ga || !gb) return false;
      for (int c = 0; c < kWeightFanout; ++c) {
        const auto& a = ga->chunks[c];
        const auto& b = gb->chunks[c];
        if (a == b) continue;
        if (!a || !b || a->painted != b->painted || a->offsets != b->offsets ||
            a->influences.size() != b->influences.size() ||
            !std::equal(InfluenceSpan{a->influences.data(), a->influences.size()}.begin(),
                        InfluenceSpan{a->influences.data(), a->influences.size()}.end(),
                        InfluenceSpan{b->influences.data(), b->influences.size()}.begin()))
          return false;
      }
    }
  }
  return true;
}

}  // namespace kinema
