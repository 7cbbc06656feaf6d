#include "kinema/rigging/bone_heat_job.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "kinema/rigging/triangle_bvh.h"
#include "kinema/runtime/bounding_box_diagonal.h"
#include "kinema/runtime/compact_skin.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/thread_pool.h"

namespace kinema {
namespace {

void reject(const std::string& problem) { throw Error("bone heat", "", problem); }

struct Segment {
  Eigen::Vector3d a, b;
  int column = -1;
  int bone = -1;
};

std::vector<Segment> heat_sources(const Skeleton& skeleton) {
  const bool any_column = std::any_of(skeleton.begin(), skeleton.end(), [](const Bone& b) { return b.weight_index >= 0; });
  std::vector<Segment> sources;
  for (size_t i = 0; i < skeleton.size(); ++i) {
    const Bone& bone = skeleton[i];
    const int column = any_column ? bone.weight_index : static_cast<int>(i);
    if (column < 0) continue;
    sources.push_back({bone.rest_T.translation(), bone.rest_T * Eigen::Vector3d(bone.length, 0, 0), column,
                       static_cast<int>(i)});
  }
  return sources;
}

// The point of the segment nearest to p; behind is set when p lies behind the
// segment's joint (its projection before a), where a bone that ends or sits
// at the same joint is as near and owns it.
Eigen::Vector3d closest_on_segment(const Segment& s, const Eigen::Vector3d& p, bool* behind = nullptr) {
  const Eigen::Vector3d d = s.b - s.a;
  const double squared = d.squaredNorm();
  const double along = squared == 0.0 ? 0.0 : (p - s.a).dot(d) / squared;
  if (behind) *behind = along < -1e-9;
  return s.a + std::clamp(along, 0.0, 1.0) * d;
}

// One index per distinct position: seams split vertices that the solve must join.
std::vector<int> weld_by_position(const Eigen::MatrixXd& V, int& welded_count) {
  std::vector<int> order(V.rows());
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int x, int y) {
    for (int c = 0; c < 3; ++c)
      if (V(x, c) != V(y, c)) return V(x, c) < V(y, c);
    return false;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> welded(V.rows());
  welded_count = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || less(order[k - 1], order[k])) ++welded_count;
    welded[order[k]] = welded_count - 1;
  }
  return welded;
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

void BoneHeatJob::Validate() const {
  if (!V || !F || !skeleton) reject("the job needs V, F and a skeleton");
  if (V->rows() == 0 || V->cols() != 3) reject("the mesh has no vertices");
  if (F->rows() == 0 || F->cols() != 3) reject("the mesh has no triangles");
  if (!V->allFinite()) {
    for (Eigen::Index j = 0; j < V->rows(); ++j)
      if (!V->row(j).allFinite()) reject("vertex " + std::to_string(j) + " is not finite");
  }
  for (Eigen::Index f = 0; f < F->rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if ((*F)(f, c) < 0 || (*F)(f, c) >= V->rows())
        reject("triangle " + std::to_string(f) + " names vertex " + std::to_string((*F)(f, c)) + ", outside [0, " +
               std::to_string(V->rows()) + ")");
  if (skeleton->empty()) reject("the skeleton has no bones");
  if (max_influences < 1 || max_influences > kMaxInfluences)
    reject("max influences must be in [1, " + std::to_string(kMaxInfluences) + "], got " + std::to_string(max_influences));
  const std::vector<Segment> sources = heat_sources(*skeleton);
  std::map<int, int> column_bone;
  for (const Segment& s : sources) {
    if (!s.a.allFinite() || !s.b.allFinite())
      reject("bone " + (*skeleton)[s.bone].name + " has a segment that is not finite");
    const auto [place, inserted] = column_bone.emplace(s.column, s.bone);
    if (!inserted)
      reject("bones " + (*skeleton)[place->second].name + " and " + (*skeleton)[s.bone].name +
             " share weight column " + std::to_string(s.column));
  }
  const double size = bounding_box_diagonal(*V);
  double nearest = INFINITY;
  for (Eigen::Index j = 0; j < V->rows() && nearest > size; ++j) {
    const Eigen::Vector3d p = V->row(j).transpose();
    for (const Segment& s : sources) nearest = std::min(nearest, (closest_on_segment(s, p) - p).norm());
  }
  if (nearest > size)
    reject("every bone lies farther from the mesh than its size (" + std::to_string(size) +
           "; nearest " + std::to_string(nearest) + "): the skeleton and the mesh are not in the same place or units");
}

void BoneHeatJob::Run() {
  Validate();
  notes.clear();
  const Skeleton& bones = *skeleton;
  const std::vector<Segment> sources = heat_sources(bones);
  int columns = 0;
  for (const Segment& s : sources) columns = std::max(columns, s.column + 1);
  const double size = bounding_box_diagonal(*V);

  int count = 0;
  const std::vector<int> welded = weld_by_position(*V, count);
  Eigen::MatrixXd P(count, 3);
  for (Eigen::Index j = 0; j < V->rows(); ++j) P.row(welded[j]) = V->row(j);
  Eigen::MatrixXi T(F->rows(), 3);
  for (Eigen::Index f = 0; f < F->rows(); ++f)
    for (int c = 0; c < 3; ++c) T(f, c) = welded[(*F)(f, c)];

  // Cotangent stiffness K, barycentric mass M, and the parts the kept triangles join.
  std::vector<Eigen::Triplet<double>> stiffness;
  stiffness.reserve(T.rows() * 9);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(count);
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(count, 3);  // area-weighted
  std::vector<int> part(count);
  std::iota(part.begin(), part.end(), 0);
  int degenerate = 0;
  for (Eigen::Index f = 0; f < T.rows(); ++f) {
    const int corner[3] = {T(f, 0), T(f, 1), T(f, 2)};
    const Eigen::Vector3d p[3] = {P.row(corner[0]).transpose(), P.row(corner[1]).transpose(),
                                  P.row(corner[2]).transpose()};
    const Eigen::Vector3d area_normal = (p[1] - p[0]).cross(p[2] - p[0]);
    const double twice_area = area_normal.norm();
    const double longest = std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[1]).squaredNorm(), (p[0] - p[2]).squaredNorm()});
    if (!(twice_area > 1e-12 * longest)) {
      ++degenerate;
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      const int i = corner[(c + 1) % 3], j = corner[(c + 2) % 3];
      const Eigen::Vector3d u = p[(c + 1) % 3] - p[c], v = p[(c + 2) % 3] - p[c];
      const double half_cot = 0.5 * u.dot(v) / twice_area;  // the angle at corner c faces edge (i, j)
      stiffness.emplace_back(i, j, -half_cot);
      stiffness.emplace_back(j, i, -half_cot);
      stiffness.emplace_back(i, i, half_cot);
      stiffness.emplace_back(j, j, half_cot);
      mass[corner[c]] += twice_area / 2.0;
      normal.row(corner[c]) += area_normal.transpose();
    }
    part[find_root(part, corner[1])] = find_root(part, corner[0]);
    part[find_root(part, corner[2])] = find_root(part, corner[0]);
  }
  if (degenerate)
    notes.push_back(std::to_string(degenerate) + " degenerate triangle" + (degenerate == 1 ? " (zero area)" : "s (zero area)") +
                    " left out of the heat solve");

  // Heat from the nearest bones, those of them the vertex sees. Distances are
  // Blender's: longer where the surface does not face away from the bone.
  const TriangleBvh bvh(P, T);
  const int source_count = static_cast<int>(sources.size());
  Eigen::VectorXd heat = Eigen::VectorXd::Zero(count);
  Eigen::MatrixXd share = Eigen::MatrixXd::Zero(count, source_count);  // p_i, on vertices with heat
  std::vector<int> nearest_source(count, 0);
  std::vector<double> nearest_distance(count, INFINITY);
  ThreadPool::shared().run(static_cast<size_t>(count + 255) / 256, [&](size_t chunk) {
    std::vector<std::pair<double, int>> by_distance(source_count);
    std::vector<Eigen::Vector3d> closest(source_count);
    std::vector<char> behind(source_count);
    std::vector<int> tied;
    const int end = std::min<int>(count, static_cast<int>(chunk + 1) * 256);
    for (int j = static_cast<int>(chunk) * 256; j < end; ++j) {
      const Eigen::Vector3d p = P.row(j).transpose();
      const Eigen::Vector3d outward = normal.row(j).transpose().normalized();
      for (int s = 0; s < source_count; ++s) {
        bool is_behind = false;
        closest[s] = closest_on_segment(sources[s], p, &is_behind);
        behind[s] = is_behind;
        const double distance = (p - closest[s]).norm();
        if (distance < nearest_distance[j]) {
          nearest_distance[j] = distance;
          nearest_source[j] = s;
        }
        const double facing = distance > 0.0 ? (p - closest[s]).dot(outward) / distance : 1.0;
        by_distance[s] = {distance / (0.5 * (facing + 1.001)), s};
      }
      std::sort(by_distance.begin(), by_distance.end());
      if (mass[j] == 0.0) continue;  // in no kept triangle: it follows its nearest bone
      const double nearest = by_distance[0].first;
      tied.clear();
      for (const auto& [distance, s] : by_distance) {
        if (distance > nearest * (1.0 + 1e-4)) break;
        if (!bvh.segment_crosses(p, closest[s], j)) tied.push_back(s);
      }
      if (std::any_of(tied.begin(), tied.end(), [&](int s) { return !behind[s]; }))
        tied.erase(std::remove_if(tied.begin(), tied.end(), [&](int s) { return behind[s]; }), tied.end());
      const int sharing = static_cast<int>(tied.size());
      if (!sharing) continue;
      for (int s : tied) share(j, s) = 1.0 / sharing;
      const double d = std::max(nearest, 1e-4 * size);
      heat[j] = sharing / (d * d);
    }
  });

  // Parts that no bone sees, and vertices in no kept triangle, follow their nearest bone.
  for (int j = 0; j < count; ++j) part[j] = find_root(part, j);
  std::vector<char> part_seen(count, 0);
  for (int j = 0; j < count; ++j)
    if (heat[j] > 0.0) part_seen[part[j]] = 1;
  std::map<int, std::pair<double, int>> unseen_part_bone;  // part root -> (distance, nearest source)
  int unseen_vertices = 0;
  for (int j = 0; j < count; ++j) {
    if (part_seen[part[j]]) continue;
    ++unseen_vertices;
    const auto [place, inserted] = unseen_part_bone.emplace(part[j], std::make_pair(nearest_distance[j], nearest_source[j]));
    if (!inserted && nearest_distance[j] < place->second.first) place->second = {nearest_distance[j], nearest_source[j]};
  }
  if (!unseen_part_bone.empty())
    notes.push_back(std::to_string(unseen_part_bone.size()) + " part" + (unseen_part_bone.size() == 1 ? "" : "s") + " (" +
                    std::to_string(unseen_vertices) + " vertices) that no bone sees from inside follow" +
                    (unseen_part_bone.size() == 1 ? "s" : "") + " the nearest bone rigidly");

  // Solve on the seen parts, every bone at once on one factorisation.
  std::vector<int> unknown(count, -1);
  int unknowns = 0;
  for (int j = 0; j < count; ++j)
    if (part_seen[part[j]]) unknown[j] = unknowns++;
  Eigen::MatrixXd solved(unknowns, source_count);
  if (unknowns > 0) {
    std::vector<Eigen::Triplet<double>> system;
    system.reserve(stiffness.size() + unknowns);
    for (const auto& t : stiffness)
      if (unknown[t.row()] >= 0) system.emplace_back(unknown[t.row()], unknown[t.col()], t.value());
    Eigen::MatrixXd rhs(unknowns, source_count);
    for (int j = 0; j < count; ++j) {
      if (unknown[j] < 0) continue;
      system.emplace_back(unknown[j], unknown[j], mass[j] * heat[j]);
      rhs.row(unknown[j]) = mass[j] * heat[j] * share.row(j);
    }
    Eigen::SparseMatrix<double> A(unknowns, unknowns);
    A.setFromTriplets(system.begin(), system.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> cholesky(A);
    if (cholesky.info() != Eigen::Success) reject("the heat system could not be factorised");
    ThreadPool::shared().run(static_cast<size_t>(source_count),
                             [&](size_t s) { solved.col(s) = cholesky.solve(rhs.col(s)); });
  }

  // Clamp, keep the largest, renormalise; unweld.
  Eigen::MatrixXd welded_weights = Eigen::MatrixXd::Zero(count, columns);
  std::vector<std::pair<double, int>> row(source_count);
  for (int j = 0; j < count; ++j) {
    if (unknown[j] < 0) {
      welded_weights(j, sources[unseen_part_bone.at(part[j]).second].column) = 1.0;
      continue;
    }
    for (int s = 0; s < source_count; ++s) row[s] = {std::clamp(solved(unknown[j], s), 0.0, 1.0), s};
    const int kept = std::min(max_influences, source_count);
    std::partial_sort(row.begin(), row.begin() + kept, row.end(), std::greater<>());
    double total = 0.0;
    for (int k = 0; k < kept && row[k].first >= kMinBoneHeat; ++k) total += row[k].first;
    if (!(total > 0.0)) {
      welded_weights(j, sources[row[0].second].column) = 1.0;
      continue;
    }
    for (int k = 0; k < kept && row[k].first >= kMinBoneHeat; ++k)
      welded_weights(j, sources[row[k].second].column) = row[k].first / total;
  }
  W.resize(V->rows(), columns);
  for (Eigen::Index j = 0; j < V->rows(); ++j) W.row(j) = welded_weights.row(welded[j]);

  for (int s = 0; s < source_count; ++s) {
    if ((W.col(sources[s].column).array() > 0.0).any()) continue;
    const bool heated = unknowns > 0 && solved.col(s).maxCoeff() >= kMinBoneHeat;
    notes.push_back("bone " + bones[sources[s].bone].name + " gets no weight: " +
                    (heated ? "it is never among a vertex's " + std::to_string(max_influences) +
                                  " largest weights (more influences would keep it)"
                            : std::string("no vertex sees it before another bone")));
  }
}

}  // namespace kinema
