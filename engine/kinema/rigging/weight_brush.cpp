#include "kinema/rigging/weight_brush.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <string>

#include "kinema/runtime/error.h"

namespace kinema {
namespace {

void reject(const std::string& problem) { throw Error("weight brush", "", problem); }

double falloff_at(BrushFalloff falloff, double x) {
  switch (falloff) {
    case BrushFalloff::Smooth: return 1.0 - x * x * (3.0 - 2.0 * x);
    case BrushFalloff::Linear: return 1.0 - x;
    case BrushFalloff::Constant: return 1.0;
  }
  return 0.0;
}

double weight_of(InfluenceSpan row, int bone) {
  double w = 0.0;
  for (const Influence& influence : row)
    if (influence.bone == bone) w += influence.weight;
  return w;
}

}  // namespace

VertexGrid::VertexGrid(const Eigen::MatrixXd& V) {
  if (V.rows() == 0) return;
  lower_ = V.colwise().minCoeff().transpose();
  const Eigen::Vector3d extent = V.colwise().maxCoeff().transpose() - lower_;
  // About four vertices a cell, at most 128 cells a side.
  const double volume = std::max(extent.prod(), 1e-300);
  cell_ = std::max({std::cbrt(volume * 4.0 / static_cast<double>(V.rows())), extent.maxCoeff() / 128.0, 1e-300});
  for (int a = 0; a < 3; ++a) cells_[a] = std::clamp(static_cast<int>(extent[a] / cell_) + 1, 1, 128);
  cell_ = std::max(cell_, extent.maxCoeff() / 128.0);
  auto cell_of = [&](Eigen::Index j) {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>((V(j, a) - lower_[a]) / cell_), 0, cells_[a] - 1);
    return (c.z() * cells_.y() + c.y()) * cells_.x() + c.x();
  };
  offsets_.assign(static_cast<std::size_t>(cells_.prod()) + 1, 0);
  for (Eigen::Index j = 0; j < V.rows(); ++j) ++offsets_[cell_of(j) + 1];
  for (std::size_t c = 1; c < offsets_.size(); ++c) offsets_[c] += offsets_[c - 1];
  vertices_.resize(V.rows());
  std::vector<int> fill(offsets_.begin(), offsets_.end() - 1);
  for (Eigen::Index j = 0; j < V.rows(); ++j) vertices_[fill[cell_of(j)]++] = static_cast<int>(j);
}

void VertexGrid::near(const Eigen::Vector3d& centre, double radius, const std::function<void(int)>& visit) const {
  if (vertices_.empty()) return;
  Eigen::Vector3i from, to;
  for (int a = 0; a < 3; ++a) {
    from[a] = std::clamp(static_cast<int>(std::floor((centre[a] - radius - lower_[a]) / cell_)), 0, cells_[a] - 1);
    to[a] = std::clamp(static_cast<int>(std::floor((centre[a] + radius - lower_[a]) / cell_)), 0, cells_[a] - 1);
    if (centre[a] + radius < lower_[a] || centre[a] - radius > lower_[a] + cell_ * cells_[a]) return;
  }
  for (int z = from.z(); z <= to.z(); ++z)
    for (int y = from.y(); y <= to.y(); ++y)
      for (int x = from.x(); x <= to.x(); ++x) {
        const int c = (z * cells_.y() + y) * cells_.x() + x;
        for (int k = offsets_[c]; k < offsets_[c + 1]; ++k) visit(vertices_[k]);
      }
}

VertexNeighbours vertex_neighbours(const Eigen::MatrixXi& F, int vertex_count) {
  std::vector<std::vector<int>> lists(vertex_count);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (a == b) continue;
      lists[a].push_back(b);
      lists[b].push_back(a);
    }
  VertexNeighbours out;
  out.offsets.reserve(vertex_count + 1);
  out.offsets.push_back(0);
  for (std::vector<int>& list : lists) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    out.indices.insert(out.indices.end(), list.begin(), list.end());
    out.offsets.push_back(static_cast<int>(out.indices.size()));
  }
  return out;
}

void WeightBrushJob::Validate() const {
  if (!V || V->rows() == 0 || !row) reject("the brush needs the rest positions and the rows of weights");
  if (bone < 0 || bone >= bones) reject("bone " + std::to_string(bone) + " is outside [0, " + std::to_string(bones) + ")");
  if (std::find(locked.begin(), locked.end(), bone) != locked.end())
    reject("bone " + std::to_string(bone) + " is locked: unlock it to paint it");
  if (!centre.allFinite()) reject("the brush centre is not finite");
  if (!(std::isfinite(radius) && radius > 0.0)) reject("the brush radius must be finite and above 0");
  if (!(strength >= 0.0 && strength <= 1.0)) reject("the brush strength must lie in [0, 1]");
  if (mode == BrushMode::Set && !(value >= 0.0 && value <= 1.0)) reject("the set value must lie in [0, 1]");
  if (mode == BrushMode::Smooth && (!neighbours || neighbours->offsets.size() != static_cast<size_t>(V->rows()) + 1))
    reject("smoothing needs the mesh's vertex neighbours");
}

void WeightBrushJob::Run() {
  Validate();
  changed.clear();
  const std::set<int> locked_bones(locked.begin(), locked.end());
  std::vector<int> candidates;
  if (grid) {
    grid->near(centre, radius, [&](int j) { candidates.push_back(j); });
    std::sort(candidates.begin(), candidates.end());
  } else {
    candidates.resize(V->rows());
    std::iota(candidates.begin(), candidates.end(), 0);
  }
  for (const int j : candidates) {
    const double distance = (V->row(j).transpose() - centre).norm();
    if (distance > radius) continue;
    const double s = strength * falloff_at(falloff, distance / radius);
    if (s <= 0.0) continue;
    const InfluenceSpan current = row(j);
    InfluenceRow next;
    if (mode == BrushMode::Smooth) {
      // The whole row towards its neighbours' mean, locked bones kept and the
      // others rescaled to what they leave.
      const int first = neighbours->offsets[j], last = neighbours->offsets[j + 1];
      if (first == last) continue;
      std::map<int, double> blend;
      for (const Influence& influence : current) blend[influence.bone] += (1.0 - s) * influence.weight;
      for (int k = first; k < last; ++k)
        for (const Influence& influence : row(neighbours->indices[k]))
          blend[influence.bone] += s * influence.weight / (last - first);
      double locked_sum = 0.0, unlocked = 0.0;
      for (const Influence& influence : current)
        if (locked_bones.count(influence.bone)) locked_sum += influence.weight;
      for (auto& [b, weight] : blend)
        if (locked_bones.count(b)) weight = weight_of(current, b);
        else unlocked += weight;
      const double scale = unlocked > 0.0 ? std::max(0.0, 1.0 - locked_sum) / unlocked : 1.0;
      for (const auto& [b, weight] : blend) {
        const double kept = locked_bones.count(b) ? weight : weight * scale;
        if (kept != 0.0) next.push_back({b, kept});
      }
    } else {
      const double w = weight_of(current, bone);
      double target = mode == BrushMode::Add        ? w + s * (1.0 - w)
                      : mode == BrushMode::Subtract ? w - s * w
                                                    : w + s * (value - w);
      // Renormalise: locked bones keep theirs, the others share what is left.
      double locked_sum = 0.0, others = 0.0;
      for (const Influence& influence : current) {
        if (influence.bone == bone) continue;
        (locked_bones.count(influence.bone) ? locked_sum : others) += influence.weight;
      }
      const double room = std::max(0.0, 1.0 - locked_sum);
      target = std::clamp(target, 0.0, room);
      if (others <= 0.0) target = room;  // nothing else to take the rest
      const double scale = others > 0.0 ? (room - target) / others : 0.0;
      for (const Influence& influence : current) {
        if (influence.bone == bone) continue;
        const double weight = locked_bones.count(influence.bone) ? influence.weight : influence.weight * scale;
        if (weight != 0.0) next.push_back({influence.bone, weight});
      }
      if (target != 0.0) next.push_back({bone, target});
    }
    std::sort(next.begin(), next.end(), [](const Influence& a, const Influence& b) { return a.bone < b.bone; });
    if (!std::equal(next.begin(), next.end(), current.begin(), current.end()))
      changed.emplace_back(j, std::move(next));
  }
}

}  // namespace kinema
