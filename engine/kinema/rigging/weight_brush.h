#pragma once
// One dab of a weight-painting brush on the selected bone: what a stroke in
// the editor (or kinema.Document.paint) applies at each point it passes.
//
// Every vertex within `radius` of `centre` (rest space) is changed by
// s = strength · falloff(x), x = distance / radius, with falloff
// 1 − 3x² + 2x³ (smooth), 1 − x (linear) or 1 (constant):
//   add       w ← w + s·(1 − w)
//   subtract  w ← w − s·w
//   set       w ← w + s·(value − w)
// where w is the bone's weight at the vertex. The row is then renormalised:
// locked bones keep their weights, w is clamped to [0, 1 − locked], and the
// other unlocked bones are scaled so that the row sums to 1. When they hold
// nothing to scale, the bone cannot give weight away: w stays 1 − locked.
//   smooth    the whole row r ← (1 − s)·r + s·(mean of the neighbours' rows),
//             then locked bones put back and the others scaled to 1 − locked
//             (the bone only decides nothing: smoothing blurs every weight)
// A vertex whose row did not change is not in the output.
//
// Inputs:
//   V           #V×3 rest positions
//   neighbours  (smooth only) vertex_neighbours(F), adjacency by edges
//   grid        optional, VertexGrid(V): the same result, faster
//   row         the influences (bone, weight) of vertex j, summing to 1 (or
//               none: a vertex with no weight, which the brush gives w)
//   bone, locked  the painted bone; bones whose weights never change
//   centre, radius, strength, value, mode, falloff  the dab
// Outputs:
//   changed     (vertex, new row) for each vertex the dab changed, in vertex order
//
// Validate() rejects, with a kinema::Error naming the rule: no positions or
// row accessor, a bone outside [0, bones),
// a locked painted bone, a centre or radius that is not finite, a radius ≤ 0,
// a strength or a set value outside [0, 1], and smooth without neighbours.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iterator>
#include <utility>
#include <vector>

namespace kinema {

struct Influence {
  int bone = 0;
  double weight = 0.0;
  bool operator==(const Influence& o) const { return bone == o.bone && weight == o.weight; }
};
using InfluenceRow = std::vector<Influence>;

// An influence as a table stores it: 6 bytes, the weight in float as
// skinning uses weights (the Influence struct takes 16).
struct StoredInfluence {
  std::uint16_t bone;
  float weight;
} __attribute__((packed));

// A row as a table stores it, read as Influence values.
struct InfluenceSpan {
  const StoredInfluence* first = nullptr;
  std::size_t count = 0;

  struct iterator {
    using iterator_category = std::forward_iterator_tag;
    using value_type = Influence;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = Influence;
    const StoredInfluence* at;
    Influence operator*() const { return {at->bone, at->weight}; }
    iterator& operator++() {
      ++at;
      return *this;
    }
    bool operator==(const iterator& o) const { return at == o.at; }
    bool operator!=(const iterator& o) const { return at != o.at; }
  };
  iterator begin() const { return {first}; }
  iterator end() const { return {first + count}; }
  std::size_t size() const { return count; }
};

// Vertices binned by position, so that a dab visits only those near it.
class VertexGrid {
 public:
  explicit VertexGrid(const Eigen::MatrixXd& V);
  // Calls visit(j) for every vertex j within `radius` of `centre` (and some
  // beyond it: the caller measures).
  void near(const Eigen::Vector3d& centre, double radius, const std::function<void(int)>& visit) const;

 private:
  Eigen::Vector3d lower_ = Eigen::Vector3d::Zero();
  double cell_ = 1.0;
  Eigen::Vector3i cells_ = Eigen::Vector3i::Ones();
  std::vector<int> offsets_, vertices_;  // CSR by cell, x fastest
};

enum class BrushMode { Add, Subtract, Set, Smooth };
enum class BrushFalloff { Smooth, Linear, Constant };

// Each vertex's neighbours by the edges of F (CSR: neighbours of j are
// indices[offsets[j] .. offsets[j + 1])).
struct VertexNeighbours {
  std::vector<int> offsets, indices;
};
VertexNeighbours vertex_neighbours(const Eigen::MatrixXi& F, int vertex_count);

struct WeightBrushJob {
  // Inputs
  const Eigen::MatrixXd* V = nullptr;
  const VertexNeighbours* neighbours = nullptr;
  const VertexGrid* grid = nullptr;  // optional: without it every vertex is measured
  std::function<InfluenceSpan(int vertex)> row;
  int bones = 0;
  int bone = -1;
  std::vector<int> locked;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0, strength = 0.5, value = 1.0;
  BrushMode mode = BrushMode::Add;
  BrushFalloff falloff = BrushFalloff::Smooth;

  // Outputs
  std::vector<std::pair<int, InfluenceRow>> changed;

  void Validate() const;
  void Run();
};

}  // namespace kinema
