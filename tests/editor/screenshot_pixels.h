#pragma once
// Reading the editor's screenshots (--screenshot, the script's `screenshot`)
// back for tests: the RGBA pixels of a PNG, and how many pixels inside the
// 3D view differ between two of them.
#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kinema/offline/decode_image.h"
#include "kinema/offline/file_io.h"

namespace kinema_test {

inline std::vector<std::uint8_t> screenshot_pixels(const std::string& png, int& width, int& height) {
  const std::string bytes = kinema::read_file(png);
  std::vector<std::uint8_t> rgba;
  kinema::decode_image(png, "screenshot", std::vector<unsigned char>(bytes.begin(), bytes.end()), 1u << 24, width,
                       height, rgba);
  return rgba;
}

// Pixels inside the 3D view (the state dump's view_rect: x0 y0 x1 y1) whose
// colour differs between two screenshots; -1 when their sizes differ.
inline int differing_in_view(const std::string& a, const std::string& b, const nlohmann::json& view) {
  int wa = 0, ha = 0, wb = 0, hb = 0;
  const std::vector<std::uint8_t> pa = screenshot_pixels(a, wa, ha), pb = screenshot_pixels(b, wb, hb);
  if (wa != wb || ha != hb) return -1;
  int count = 0;
  for (int y = std::max(0, view[1].get<int>()); y < std::min(ha, view[3].get<int>()); ++y)
    for (int x = std::max(0, view[0].get<int>()); x < std::min(wa, view[2].get<int>()); ++x) {
      const std::size_t p = (std::size_t(y) * wa + x) * 4;
      count += pa[p] != pb[p] || pa[p + 1] != pb[p + 1] || pa[p + 2] != pb[p + 2];
    }
  return count;
}

}  // namespace kinema_test
