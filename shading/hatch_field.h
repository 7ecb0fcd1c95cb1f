#pragma once
// Hatching that follows the form (Hertzmann and Zorin 2000, "Illustrating smooth surfaces"):
// strokes run along a smoothed field of principal directions (the direction of largest
// curvature, around a tube), cross-hatching along the second direction in darker tones.
//
// The strokes are found in image space, once per image, as a "rank map": seeds on a jittered
// grid, each with a random rank in [0, 1), grow into streamlines of the projected direction
// field (line integral convolution, Cabral and Leedom 1993, of a sparse dot pattern); a pixel
// covered by a stroke keeps the smallest rank among those covering it. A tone then draws every
// stroke whose rank is below its density, so darker tones hold every stroke of lighter ones
// (nested, as in a tonal art map) and strokes never blend into grey: they bend with the field.
//
// The directions come from the mesh's Curvature, computed once per mesh by the caller
// (apps/pipeline.cpp), never from lines/.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/curvature.h"
#include "geometry/mesh.h"
#include "geometry/topology.h"
#include "shading/gbuffer.h"

namespace lw {

// Per-vertex stroke directions (#V, unit tangents, sign arbitrary: a line field).
struct HatchDirections {
  std::vector<glm::vec3> primary;  // largest principal curvature's direction, smoothed
  std::vector<glm::vec3> normals;  // the curvature's vertex normals
  bool empty() const { return primary.empty(); }
};

// Smooths the principal directions: each vertex averages its neighbours' directions (signs
// aligned), weighted by how anisotropic their curvature is ((k1 - k2) / (|k1| + |k2|)), so
// near umbilics (a sphere) the field follows its well-defined surroundings, and where there
// are none, rings around the world's vertical axis (a weak prior). Vertices on creases and
// non-manifold edges have no say (their estimate sees the fold).
HatchDirections hatch_directions(const Mesh& mesh, const Topology& topology, const Curvature& curvature,
                                 int iterations = 10);

// Faces that are smooth-shaded (their corner normals differ, by more than about 0.08 degrees):
// hatched along the directions. Flat facets keep the triplanar mapping. #F.
std::vector<std::uint8_t> smooth_shaded_faces(const Mesh& mesh, std::span<const glm::vec3> corner_normals);

struct HatchRankTexel {
  float rank1 = 2.0f, cover1 = 0.0f;  // along the primary direction: smallest rank, its coverage
  float rank2 = 2.0f, cover2 = 0.0f;  // along the second direction (cross-hatching)
  bool valid = false;                  // the pixel's centre sees a smooth face
};

// Image rows [y0, y0 + height) of the map (all of them, or a band's).
struct HatchRankMap {
  int width = 0, height = 0, y0 = 0;
  std::vector<HatchRankTexel> texels;
  const HatchRankTexel* at(double x, double y) const {
    if (!(x >= 0 && y >= double(y0))) return nullptr;
    const int ix = int(x), iy = int(y) - y0;
    if (ix >= width || iy >= height) return nullptr;
    return &texels[std::size_t(iy) * std::size_t(width) + std::size_t(ix)];
  }
};

// What the rank map needs at each pixel centre (the field its streamlines follow).
struct HatchFieldTexel {
  glm::vec2 dir1{0.0f}, dir2{0.0f};  // image-space unit directions; zero where none
  float depth = 0.0f;
  std::uint32_t object = kNoSurface;
  bool smooth = false;
};

// Stroke layout: spacing between seeds and stroke length, in multiples of the stroke width.
inline constexpr float kHatchSeedSpacing = 6.0f;
inline constexpr float kHatchStrokeLength = 18.0f;

// The rank map of the image the context's camera sees, rows [row_begin, row_end) of it (-1:
// to the last row): one primary ray per pixel centre, the directions interpolated in the hit
// face and projected, then the streamlines. A pixel's texel depends only on the field along its
// own streamline, at most half a stroke's length away, and seeds sit on a grid of the whole
// image, so the map of a band is the whole image's map of those rows, texel for texel: it
// traces the field over the band and that reach above and below it, and a print-size page
// never needs the map of the whole image.
HatchRankMap make_hatch_rank_map(const SampleContext& context, const HatchDirections& directions,
                                 std::span<const std::uint8_t> smooth_faces, float stroke_width_px,
                                 int row_begin = 0, int row_end = -1);
// The same into `map`, with `field_rows` for the field: band after band, their memory is
// reused (fresh memory is page faults and zeroing, a fifth of a print-size hatched run here).
void make_hatch_rank_map_into(HatchRankMap& map, std::vector<HatchFieldTexel>& field_rows,
                              const SampleContext& context, const HatchDirections& directions,
                              std::span<const std::uint8_t> smooth_faces, float stroke_width_px, int row_begin,
                              int row_end);

// Paper brightness in [0, 1] at a texel for darkness in [0, 1] (1 - light intensity): none in
// highlights, sparse primary strokes in lit areas, all of them by mid tones, cross-hatching in
// the darker half, and a solid fill approaching black in the darkest.
float curvature_hatch_paper(const HatchRankTexel& texel, float darkness);

}  // namespace lw
