#include "kinema/runtime/clip.h"

#include <algorithm>
#include <limits>

namespace kinema {

double Clip::start() const {
  if (transforms) return transforms->start;
  double t = std::numeric_limits<double>::infinity();
  for (const Track& track : tracks)
    if (!track.keys.empty()) t = std::min(t, track.keys.front().first);
  return t == std::numeric_limits<double>::infinity() ? 0.0 : t;
}

double Clip::end() const {
  if (transforms) return transforms->end;
  double t = -std::numeric_limits<double>::infinity();
  for (const Track& track : tracks)
    if (!track.keys.empty()) t = std::max(t, track.keys.back().first);
  return t == -std::numeric_limits<double>::infinity() ? 0.0 : t;
}

}  // namespace kinema
