// Mip-mapped textures for the rasterizer — seed 004 "Texture mapping" (perspective-correct
// texture coordinates; filtering by bilinear interpolation and mipmaps: a pyramid of images
// each half the size of the one before, the level chosen from the pixel's footprint in the
// texture).
//
// Levels: level 0 is the image converted to RGBA8; level k + 1 is level k halved (⌊w/2⌋ × ⌊h/2⌋,
// at least 1) by averaging each 2×2 block (the last row/column of an odd size folds into its
// neighbour's block), down to 1×1. Addressing repeats (u, v wrap); v = 0 is the image's top row,
// as glTF and OBJ-with-flipped-v exporters give it.
//
// Sampling: bilinear within a level (texel centres at (i + ½)/w), trilinear between the two
// levels around lod = log2(footprint in level-0 texels), lod clamped to [0, levels − 1].
// Straight-line float arithmetic, so the same inputs give the same bits on every path.
#pragma once

#include <vector>

#include "tessera/core/image.h"
#include "tessera/core/vec.h"

namespace tessera {

class Texture {
 public:
  Texture() = default;
  // Any channel count (grey, grey+alpha, RGB, RGBA); an empty image gives a 1×1 white texture.
  static Texture fromImage(const Image& image);

  int levels() const { return int(levels_.size()); }
  const Image& level(int k) const { return levels_[size_t(k)]; }
  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }

  // RGBA in [0, 1].
  Vec4f sampleBilinear(int level, float u, float v) const;
  Vec4f sample(float u, float v, float lod) const;

 private:
  std::vector<Image> levels_;
};

}  // namespace tessera
