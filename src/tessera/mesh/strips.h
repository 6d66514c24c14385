// Triangle strips and fans — seed 000 "File Formats", "Triangle Strips" (regular strips: 2 + n
// vertices for n triangles; generalized strips; primitive restart) and "Triangle Fans"
// (expected length 6, greedy fans fragment); seed 004 "Triangle stripping" (v0 v1 v2; v2 v1
// v3; v2 v3 v4; … — after the first triangle one vertex per triangle, every other triangle
// flips the order of the previous two to keep the orientation).
//
// Decoding convention (OpenGL GL_TRIANGLE_STRIP / GL_TRIANGLE_FAN):
//   strip s: triangle k is (s[k], s[k+1], s[k+2]) for even k and (s[k+1], s[k], s[k+2]) for odd k
//   fan f:   triangle k is (f[0], f[k+1], f[k+2])
// A triangle with a repeated index is degenerate and draws nothing; `restart` ends one strip or
// fan and starts the next (primitive restart). Every input triangle is emitted exactly once with
// its own orientation (a cyclic rotation of its input corners); input triangles that are already
// degenerate are dropped, since no strip could draw them.
//
// The stripifier is greedy over edge adjacency in the spirit of SGI's tomesh / STRIPE: start at
// an unused triangle with the fewest unused neighbours (boundaries and corners first, so strips
// do not strand single triangles), step to the neighbour across the edge the strip's parity
// allows, and when that neighbour is used but the triangle's third edge leads on, pay one
// repeated index for a "swap" (the generalized strip's swap bit, spelled with a degenerate
// triangle). When the forward end dies, the strip is reversed and grown from its start.
// Cost O(T · valence) time, O(T + V) memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace tessera {

inline constexpr uint32_t kPrimitiveRestart = 0xFFFFFFFFu;

// Largest output of stripify / stripifyGeneralized / buildFans for `index_count` input indices.
size_t stripifyBound(size_t index_count);

// Strips separated by `restart`; returns the number of indices written to `destination`
// (which must hold stripifyBound(indices.size())). Indices ≥ vertex_count are allowed: the
// adjacency grows to the largest index.
size_t stripifyInto(std::span<uint32_t> destination, std::span<const uint32_t> indices,
                    size_t vertex_count, uint32_t restart = kPrimitiveRestart);
std::vector<uint32_t> stripify(std::span<const uint32_t> indices, size_t vertex_count,
                               uint32_t restart = kPrimitiveRestart);

// One generalized strip for the whole mesh: the same strips, joined by repeating the last index
// of one and the first of the next (plus one more when needed to keep the parity), so every
// join triangle is degenerate. Drawable without primitive restart.
size_t stripifyGeneralizedInto(std::span<uint32_t> destination, std::span<const uint32_t> indices,
                               size_t vertex_count);
std::vector<uint32_t> stripifyGeneralized(std::span<const uint32_t> indices, size_t vertex_count);

// Greedy fans: repeatedly take the vertex with the most unused triangles around it and emit
// each maximal run of consecutive unused triangles around it as one fan; fans are separated by
// `restart`. A closed fan around an interior vertex of valence n costs n + 2 indices.
std::vector<uint32_t> buildFans(std::span<const uint32_t> indices, size_t vertex_count,
                                uint32_t restart = kPrimitiveRestart);

// Triangle lists (3 indices per triangle) a strip or fan sequence draws, degenerate ones left
// out — the reference the tests compare against the input.
std::vector<uint32_t> decodeStrip(std::span<const uint32_t> strip,
                                  uint32_t restart = kPrimitiveRestart);
std::vector<uint32_t> decodeFans(std::span<const uint32_t> fans,
                                 uint32_t restart = kPrimitiveRestart);

struct PrimitiveStats {
  size_t indices = 0;     // every entry, restart markers included
  size_t restarts = 0;    // restart markers
  size_t primitives = 0;  // strips or fans (non-empty runs between restarts)
  size_t triangles = 0;   // non-degenerate triangles drawn
  size_t degenerate = 0;  // degenerate triangles (joins and swaps)
  // Vertices sent per triangle: (indices − restarts) / triangles. A triangle list sends 3; an
  // ideal strip tends to 1; a fan of the expected length 6 sends 8/6.
  double vertices_per_triangle = 0;
  // The same counting restart markers as sent indices (what meshopt_stripify's length measures).
  double indices_per_triangle = 0;
};
PrimitiveStats stripStats(std::span<const uint32_t> strip, uint32_t restart = kPrimitiveRestart);
PrimitiveStats fanStats(std::span<const uint32_t> fans, uint32_t restart = kPrimitiveRestart);

}  // namespace tessera
