#pragma once
// 8-bit colour for GIF frames: a palette chosen from one RGBA image, and the
// mapping of images to indices into it.
//
// The palette holds, first, the exact colours that cover at least 1% of the
// image (the background, flat-lit faces: these stay clean), then a median cut
// of the remaining colours (5 bits a channel) into the entries left, the last
// entry being transparent for the encoder's unchanged-pixel optimisation.
// map() gives exact colours their own entry and dithers the rest with a 4×4
// Bayer pattern: ordered dithering is the same in every frame where the
// picture is, so still parts of an animation stay identical (and compress).
//
// Inputs:   rgba  width·height·4 bytes, rows top to bottom; alpha ignored
// Outputs:  argb() 256 entries as FFmpeg's PAL8 wants them (0xAARRGGBB);
//           map() one index in [0, 254] per pixel, rows `stride` bytes apart
#include <array>
#include <cstdint>
#include <vector>

namespace kinema::video {

class GifPalette {
 public:
  static constexpr int kTransparent = 255;
  GifPalette(const std::uint8_t* rgba, int width, int height);
  void map(const std::uint8_t* rgba, int width, int height, std::uint8_t* indices, int stride) const;
  const std::array<std::uint32_t, 256>& argb() const { return argb_; }

 private:
  std::array<std::uint32_t, 256> argb_{};
  std::vector<std::uint32_t> exact_;       // 0xRRGGBB, each with the entry of its position
  std::vector<std::uint8_t> nearest_;      // 32768 entries: 5-bit RGB -> nearest palette entry
};

}  // namespace kinema::video
