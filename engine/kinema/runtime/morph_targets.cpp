#include "kinema/runtime/morph_targets.h"

#include <algorithm>
#include <cmath>

#include "kinema/runtime/error.h"

namespace kinema {

MorphWeights default_morph_weights(const std::vector<MorphSet>& sets) {
  MorphWeights weights;
  weights.reserve(sets.size());
  for (const MorphSet& set : sets) weights.push_back(set.default_weights);
  return weights;
}

void sample_morph_channel(const MorphChannel& channel, double t, double* weights) {
  const int width = channel.targets;
  const std::vector<double>& times = channel.times;
  const std::size_t n = times.size();
  const bool cubic = channel.sampler == TransformChannel::Sampler::CubicSpline;
  auto value = [&](std::size_t k) { return channel.values.data() + (cubic ? 3 * k + 1 : k) * width; };
  auto copy = [&](const double* v) { std::copy(v, v + width, weights); };
  if (n == 1 || t <= times.front()) return copy(value(0));
  if (t >= times.back()) return copy(value(n - 1));
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const double h = times[k + 1] - times[k];
  const double s = (t - times[k]) / h;
  const double* a = value(k);
  const double* b = value(k + 1);
  switch (channel.sampler) {
    case TransformChannel::Sampler::Step:
      return copy(a);
    case TransformChannel::Sampler::Linear:
      for (int c = 0; c < width; ++c) weights[c] = a[c] + s * (b[c] - a[c]);
      return;
    case TransformChannel::Sampler::CubicSpline:
      return cubic_spline_between(a, b, width, h, s, weights);
  }
}

void validate_morphs(const std::string& source, const std::vector<MorphSet>& sets, Eigen::Index vertex_count,
                     const MorphWeights* weights) {
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const MorphSet& set = sets[s];
    const std::string place = "morph set " + std::to_string(s) + " (" + set.name + ")";
    if (set.first_vertex < 0 || set.vertex_count < 0 || set.first_vertex + Eigen::Index(set.vertex_count) > vertex_count)
      throw Error(source, place, "covers vertices outside the mesh's " + std::to_string(vertex_count));
    if (set.default_weights.size() != set.targets.size())
      throw Error(source, place, std::to_string(set.default_weights.size()) + " default weights for " +
                                     std::to_string(set.targets.size()) + " targets");
    for (const double w : set.default_weights)
      if (!std::isfinite(w)) throw Error(source, place, "a default weight is not finite");
    for (std::size_t t = 0; t < set.targets.size(); ++t) {
      const MorphTarget& target = set.targets[t];
      const std::string tplace = place + ", target " + std::to_string(t) + " (" + target.name + ")";
      const Eigen::Index rows = static_cast<Eigen::Index>(target.vertices.size());
      for (std::size_t k = 0; k < target.vertices.size(); ++k) {
        const int v = target.vertices[k];
        if (v < set.first_vertex || v >= set.first_vertex + set.vertex_count || (k > 0 && v <= target.vertices[k - 1]))
          throw Error(source, tplace, "vertex " + std::to_string(v) + " is outside its mesh or out of order");
      }
      if (target.position_deltas.rows() != rows || target.position_deltas.cols() != 3)
        throw Error(source, tplace, "position deltas are not one row of 3 per vertex");
      if (target.normal_deltas.rows() != 0 && (target.normal_deltas.rows() != rows || target.normal_deltas.cols() != 3))
        throw Error(source, tplace, "normal deltas are not one row of 3 per vertex");
      if (!target.position_deltas.allFinite() || !target.normal_deltas.allFinite())
        throw Error(source, tplace, "a delta is not finite");
    }
  }
  if (!weights) return;
  if (weights->size() != sets.size())
    throw Error(source, "morph weights", std::to_string(weights->size()) + " lists for " + std::to_string(sets.size()) + " sets");
  for (std::size_t s = 0; s < sets.size(); ++s) {
    if ((*weights)[s].size() != sets[s].targets.size())
      throw Error(source, "morph weights of " + sets[s].name,
                  std::to_string((*weights)[s].size()) + " weights for " + std::to_string(sets[s].targets.size()) + " targets");
    for (const double w : (*weights)[s])
      if (!std::isfinite(w)) throw Error(source, "morph weights of " + sets[s].name, "a weight is not finite");
  }
}

void morph_mesh(const std::vector<MorphSet>& sets, const MorphWeights& weights, const Eigen::MatrixXd& V,
                const Eigen::MatrixXd& N, Eigen::MatrixXd& MV, Eigen::MatrixXd& MN) {
  MV = V;
  MN = N;
  std::vector<char> normal_moved(N.rows(), 0);
  for (std::size_t s = 0; s < sets.size(); ++s)
    for (std::size_t t = 0; t < sets[s].targets.size(); ++t) {
      const double w = weights[s][t];
      if (w == 0.0) continue;
      const MorphTarget& target = sets[s].targets[t];
      for (std::size_t k = 0; k < target.vertices.size(); ++k) {
        const int v = target.vertices[k];
        MV.row(v) += w * target.position_deltas.row(k);
        if (N.rows() && target.normal_deltas.rows()) {
          MN.row(v) += w * target.normal_deltas.row(k);
          normal_moved[v] = 1;
        }
      }
    }
  for (Eigen::Index v = 0; v < MN.rows(); ++v)
    if (normal_moved[v] && MN.row(v).norm() > 0.0) MN.row(v).normalize();
}

double largest_delta(const MorphTarget& target) {
  return target.position_deltas.rows() ? target.position_deltas.rowwise().norm().maxCoeff() : 0.0;
}

}  // namespace kinema
