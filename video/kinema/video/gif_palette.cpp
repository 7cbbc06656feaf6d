#include "kinema/video/gif_palette.h"

#include <algorithm>
#include <unordered_map>

namespace kinema::video {
namespace {

constexpr int kBins = 32 * 32 * 32;
int bin_of(int r, int g, int b) { return (r >> 3) << 10 | (g >> 3) << 5 | (b >> 3); }

// A box of 5-bit colours for median cut: the bins it holds, with their counts.
struct Box {
  std::vector<int> bins;
  long long pixels = 0;
  int widest_channel(int& extent) const {
    int lo[3] = {31, 31, 31}, hi[3] = {0, 0, 0};
    for (int bin : bins)
      for (int c = 0; c < 3; ++c) {
        const int v = (bin >> (10 - 5 * c)) & 31;
        lo[c] = std::min(lo[c], v);
        hi[c] = std::max(hi[c], v);
      }
    int best = 0;
    for (int c = 1; c < 3; ++c)
      if (hi[c] - lo[c] > hi[best] - lo[best]) best = c;
    extent = hi[best] - lo[best];
    return best;
  }
};

}  // namespace

GifPalette::GifPalette(const std::uint8_t* rgba, int width, int height) {
  const long long n = static_cast<long long>(width) * height;
  std::unordered_map<std::uint32_t, long long> counts;
  for (long long i = 0; i < n; ++i) {
    const std::uint8_t* p = rgba + 4 * i;
    ++counts[std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2]];
  }
  // Exact colours first, most common first (at most 16 of them).
  std::vector<std::pair<long long, std::uint32_t>> common;
  for (const auto& [colour, count] : counts)
    if (count * 100 >= n) common.push_back({count, colour});
  std::sort(common.begin(), common.end(), std::greater<>());
  if (common.size() > 16) common.resize(16);
  for (const auto& entry : common) exact_.push_back(entry.second);

  std::vector<long long> histogram(kBins, 0);
  for (const auto& [colour, count] : counts)
    if (std::find(exact_.begin(), exact_.end(), colour) == exact_.end())
      histogram[bin_of(colour >> 16, (colour >> 8) & 255, colour & 255)] += count;

  // Median cut: split the box with the most pixels (that can still split)
  // at the pixel median of its widest channel.
  const int free_entries = kTransparent - static_cast<int>(exact_.size());
  std::vector<Box> boxes(1);
  for (int bin = 0; bin < kBins; ++bin)
    if (histogram[bin] > 0) {
      boxes[0].bins.push_back(bin);
      boxes[0].pixels += histogram[bin];
    }
  if (boxes[0].bins.empty()) boxes.clear();
  while (static_cast<int>(boxes.size()) < free_entries) {
    int chosen = -1, channel = 0;
    for (int k = 0; k < static_cast<int>(boxes.size()); ++k) {
      int extent = 0;
      const int c = boxes[k].widest_channel(extent);
      if (extent > 0 && (chosen < 0 || boxes[k].pixels > boxes[chosen].pixels)) chosen = k, channel = c;
    }
    if (chosen < 0) break;
    Box& box = boxes[chosen];
    const int shift = 10 - 5 * channel;
    std::sort(box.bins.begin(), box.bins.end(), [&](int a, int b) { return ((a >> shift) & 31) < ((b >> shift) & 31); });
    long long below = 0;
    std::size_t cut = 0;
    while (cut + 1 < box.bins.size() && 2 * (below + histogram[box.bins[cut]]) <= box.pixels) below += histogram[box.bins[cut++]];
    cut = std::max<std::size_t>(cut, 1);
    // Never cut between bins of equal value on the channel: move to the next change.
    while (cut < box.bins.size() && ((box.bins[cut] >> shift) & 31) == ((box.bins[cut - 1] >> shift) & 31)) ++cut;
    if (cut == box.bins.size()) {
      cut = 1;
      while (((box.bins[cut] >> shift) & 31) == ((box.bins[0] >> shift) & 31)) ++cut;
    }
    Box upper;
    upper.bins.assign(box.bins.begin() + static_cast<long>(cut), box.bins.end());
    box.bins.resize(cut);
    box.pixels = 0;
    for (int bin : box.bins) box.pixels += histogram[bin];
    for (int bin : upper.bins) upper.pixels += histogram[bin];
    boxes.push_back(std::move(upper));
  }

  std::vector<std::array<int, 3>> colours;
  for (std::uint32_t colour : exact_) colours.push_back({int(colour >> 16), int((colour >> 8) & 255), int(colour & 255)});
  for (const Box& box : boxes) {
    double sum[3] = {0, 0, 0};
    for (int bin : box.bins)
      for (int c = 0; c < 3; ++c) sum[c] += histogram[bin] * ((((bin >> (10 - 5 * c)) & 31) << 3) + 4);
    std::array<int, 3> mean;
    for (int c = 0; c < 3; ++c) mean[c] = std::clamp(int(sum[c] / box.pixels + 0.5), 0, 255);
    colours.push_back(mean);
  }
  if (colours.empty()) colours.push_back({0, 0, 0});  // an empty image
  for (std::size_t k = 0; k < colours.size(); ++k)
    argb_[k] = 0xFF000000u | std::uint32_t(colours[k][0]) << 16 | std::uint32_t(colours[k][1]) << 8 | colours[k][2];
  for (std::size_t k = colours.size(); k < argb_.size(); ++k) argb_[k] = argb_[0];
  argb_[kTransparent] = 0;

  nearest_.resize(kBins);
  for (int bin = 0; bin < kBins; ++bin) {
    const int r = ((bin >> 10) << 3) + 4, g = (((bin >> 5) & 31) << 3) + 4, b = ((bin & 31) << 3) + 4;
    int best = 0, best_distance = 1 << 30;
    for (std::size_t k = 0; k < colours.size(); ++k) {
      const int dr = colours[k][0] - r, dg = colours[k][1] - g, db = colours[k][2] - b;
      const int distance = 2 * dr * dr + 4 * dg * dg + 3 * db * db;  // the eye weighs green most
      if (distance < best_distance) best_distance = distance, best = static_cast<int>(k);
    }
    nearest_[bin] = static_cast<std::uint8_t>(best);
  }
}

void GifPalette::map(const std::uint8_t* rgba, int width, int height, std::uint8_t* indices, int stride) const {
  // Bayer 4×4 thresholds, centred on zero, spanning about one 5-bit step.
  static const int kBayer[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = rgba + static_cast<std::size_t>(y) * width * 4;
    std::uint8_t* out = indices + static_cast<std::size_t>(y) * stride;
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = row + 4 * x;
      const std::uint32_t colour = std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2];
      const auto exact = std::find(exact_.begin(), exact_.end(), colour);
      if (exact != exact_.end()) {
        out[x] = static_cast<std::uint8_t>(exact - exact_.begin());
        continue;
      }
      const int d = kBayer[y & 3][x & 3] - 8;  // -8 .. 7
      const int r = std::clamp(p[0] + d, 0, 255), g = std::clamp(p[1] + d, 0, 255), b = std::clamp(p[2] + d, 0, 255);
      out[x] = nearest_[bin_of(r, g, b)];
    }
  }
}

}  // namespace kinema::video
