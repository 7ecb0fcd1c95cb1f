// Hatching along a principal-direction field (see hatch_field.h).
#include "shading/hatch_field.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/parallel_for.h>

#include "geometry/error.h"
#include "geometry/suggest.h"
#include "shading/hash.h"
#include "shading/shade.h"

namespace lw {
namespace {

using glm::dvec3;

// A line field has no sign: flip b to agree with a.
dvec3 aligned(const dvec3& b, const dvec3& a) { return glm::dot(a, b) < 0.0 ? -b : b; }
glm::dvec2 aligned(const glm::dvec2& b, const glm::dvec2& a) { return glm::dot(a, b) < 0.0 ? -b : b; }

dvec3 tangent_part(const dvec3& d, const dvec3& n) { return d - glm::dot(d, n) * n; }

// Rings around the vertical axis: the field where curvature says nothing (a sphere).
dvec3 ring_direction(const dvec3& n) {
  dvec3 d = glm::cross(dvec3(0, 1, 0), n);
  if (glm::length(d) < 1e-3) d = glm::cross(dvec3(1, 0, 0), n);
  return glm::normalize(d);
}

struct Neighbours {
  std::vector<std::uint32_t> offsets, vertices;  // CSR, #V + 1 and 2 #E
};

Neighbours vertex_neighbours(const Topology& topology, std::size_t vertex_count) {
  Neighbours nb;
  nb.offsets.assign(vertex_count + 1, 0);
  for (const TopoEdge& e : topology.edges) {
    ++nb.offsets[e.v0 + 1];
    ++nb.offsets[e.v1 + 1];
  }
  for (std::size_t v = 0; v < vertex_count; ++v) nb.offsets[v + 1] += nb.offsets[v];
  nb.vertices.resize(nb.offsets.back());
  std::vector<std::uint32_t> next(nb.offsets.begin(), nb.offsets.end() - 1);
  for (const TopoEdge& e : topology.edges) {
    nb.vertices[next[e.v0]++] = e.v1;
    nb.vertices[next[e.v1]++] = e.v0;
  }
  return nb;
}

float unit_float(std::uint32_t h) { return float(unit_interval(h)); }

HatchFieldTexel field_at(const SampleContext& context, const HatchDirections& directions,
                    std::span<const std::uint8_t> smooth_faces, int x, int y) {
  HatchFieldTexel out;
  const SurfaceSample s = trace_sample(context, x + 0.5, y + 0.5, false);
  if (!s.hit) return out;
  out.depth = s.depth;
  out.object = s.object_id;
  out.smooth = s.triangle < smooth_faces.size() && smooth_faces[s.triangle];
  if (!out.smooth) return out;
  const Mesh& mesh = *context.mesh;
  const glm::uvec3& t = mesh.triangles[s.triangle];
  const dvec3 p0 = mesh.position(t[0]), p1 = mesh.position(t[1]), p2 = mesh.position(t[2]);
  const dvec3 n = glm::cross(p1 - p0, p2 - p0);
  const double area2 = glm::dot(n, n);
  if (!(area2 > 0.0)) return out;
  // Barycentrics of the hit, for interpolating the vertices' directions.
  const double b1 = glm::dot(glm::cross(s.position - p0, p2 - p0), n) / area2;
  const double b2 = glm::dot(glm::cross(p1 - p0, s.position - p0), n) / area2;
  const double b0 = 1.0 - b1 - b2;
  const dvec3 d0(directions.primary[t[0]]);
  dvec3 d = b0 * d0 + b1 * aligned(dvec3(directions.primary[t[1]]), d0) +
            b2 * aligned(dvec3(directions.primary[t[2]]), d0);
  dvec3 normal = b0 * dvec3(directions.normals[t[0]]) + b1 * dvec3(directions.normals[t[1]]) +
                 b2 * dvec3(directions.normals[t[2]]);
  if (!(glm::length(normal) > 0.0)) return out;
  normal = glm::normalize(normal);
  d = tangent_part(d, normal);
  if (!(glm::length(d) > 0.0)) return out;
  d = glm::normalize(d);
  const dvec3 e = glm::cross(normal, d);
  // Image directions by projecting a short step (a thousandth of the depth) each way.
  const double step = 1e-3 * std::max(double(s.depth), 1e-30);
  const ImagePoint at = project(context.camera, s.position);
  const auto image_dir = [&](const dvec3& w) {
    const ImagePoint q = project(context.camera, s.position + step * w);
    const glm::dvec2 v(q.x - at.x, q.y - at.y);
    const double len = glm::length(v);
    return len > 0.0 && std::isfinite(len) ? glm::vec2(v / len) : glm::vec2(0.0f);
  };
  out.dir1 = image_dir(d);
  out.dir2 = image_dir(e);
  return out;
}

struct StrokeHit {
  float rank = 2.0f, cover = 0.0f;
};

// Walks the streamline of one direction field through pixel centre (x, y) both ways, and finds
// the stroke seeds it passes within half a stroke width of: the lowest-ranked one wins.
// The field of image rows [y0, y1) (a band and its reach), in an image `height` rows high.
struct FieldRows {
  const std::vector<HatchFieldTexel>& texels;
  int width = 0, height = 0, y0 = 0, y1 = 0;
};

// How far a streamline walks from its pixel: the rows a band's field must reach beyond it.
int stroke_reach_rows(float width_px) { return int(std::ceil(0.5f * kHatchStrokeLength * width_px)) + 1; }

StrokeHit strokes_through(const FieldRows& field, int x, int y, int which, float width_px) {
  const float spacing = kHatchSeedSpacing * width_px, half_length = 0.5f * kHatchStrokeLength * width_px;
  const float margin = std::min(width_px, 0.25f * spacing);
  const int width = field.width, height = field.height;
  const auto texel = [&](const glm::vec2& q) -> const HatchFieldTexel* {
    const int ix = int(std::floor(q.x)), iy = int(std::floor(q.y));
    if (ix < 0 || iy < 0 || ix >= width || iy >= height) return nullptr;  // the image's edge
    LW_CHECK(iy >= field.y0 && iy < field.y1);  // within the reach the band's field was traced for
    return &field.texels[std::size_t(iy - field.y0) * std::size_t(width) + std::size_t(ix)];
  };
  StrokeHit best;
  const auto visit_seed = [&](const glm::vec2& q) {
    const int cx = int(std::floor(q.x / spacing)), cy = int(std::floor(q.y / spacing));
    const std::uint32_t h = mix32(std::uint32_t(cx) * 0x9e3779b1u ^ mix32(std::uint32_t(cy) + 0x632be5abu * std::uint32_t(which + 1)));
    const glm::vec2 seed = glm::vec2(float(cx), float(cy)) * spacing +
                           glm::vec2(margin + unit_float(h) * (spacing - 2.0f * margin),
                                     margin + unit_float(mix32(h)) * (spacing - 2.0f * margin));
    const float cover = std::clamp(0.5f * width_px + 0.5f - glm::length(q - seed), 0.0f, 1.0f);
    if (cover <= 0.0f) return;
    const float rank = unit_float(mix32(h ^ 0x5bd1e995u));
    if (rank < best.rank) best = {rank, cover};
    else if (rank == best.rank) best.cover = std::max(best.cover, cover);
  };
  const glm::vec2 start(float(x) + 0.5f, float(y) + 0.5f);
  const HatchFieldTexel& origin = *texel(start);
  const glm::vec2 dir0 = which == 0 ? origin.dir1 : origin.dir2;
  if (dir0 == glm::vec2(0.0f)) return best;
  visit_seed(start);
  for (const float sign : {1.0f, -1.0f}) {
    glm::vec2 q = start, dir = sign * dir0;
    float depth = origin.depth;
    for (float walked = 0.0f; walked < half_length; walked += 1.0f) {
      q += dir;
      const HatchFieldTexel* t = texel(q);
      // Stop at the image edge, off the surface, at a silhouette (depth jump) or a facet.
      if (t == nullptr || !t->smooth || t->object != origin.object || std::abs(t->depth - depth) > 0.03f * depth) break;
      const glm::vec2 next = which == 0 ? t->dir1 : t->dir2;
      if (next == glm::vec2(0.0f)) break;
      dir = glm::vec2(aligned(glm::dvec2(next), glm::dvec2(dir)));
      depth = t->depth;
      visit_seed(q);
    }
  }
  return best;
}

}  // namespace

const char* hatch_space_name(HatchSpace space) {
  switch (space) {
    case HatchSpace::automatic: return "auto";
    case HatchSpace::uv: return "uv";
    case HatchSpace::screen: return "screen";
    case HatchSpace::triplanar: return "triplanar";
    case HatchSpace::curvature: return "curvature";
  }
  return "auto";
}

HatchSpace parse_hatch_space(const std::string& name) {
  for (const HatchSpace s : {HatchSpace::automatic, HatchSpace::curvature, HatchSpace::triplanar, HatchSpace::uv,
                             HatchSpace::screen})
    if (name == hatch_space_name(s)) return s;
  static constexpr std::array<std::string_view, 5> kNames = {"auto", "curvature", "triplanar", "uv", "screen"};
  throw InputError("--hatch: unknown hatch space '" + name + "' (expected auto, curvature, triplanar, uv or screen)" +
                   did_you_mean(name, kNames));
}

HatchDirections hatch_directions(const Mesh& mesh, const Topology& topology, const Curvature& curvature,
                                 int iterations) {
  const std::size_t nv = mesh.vertex_count();
  LW_CHECK(curvature.size() == nv);
  HatchDirections out;
  out.normals = curvature.normals;
  std::vector<float> weight(nv);
  std::vector<dvec3> dir(nv), next(nv);
  tbb::parallel_for(std::size_t(0), nv, [&](std::size_t v) {
    const double k1 = curvature.k1[v], k2 = curvature.k2[v], sum = std::abs(k1) + std::abs(k2);
    weight[v] = sum > 0.0 ? float((k1 - k2) / sum) : 0.0f;
    dir[v] = dvec3(curvature.dir1[v]);
  });
  // At a vertex on a crease (a dihedral angle over 30 degrees) the estimate sees the fold, not
  // the surface beside it (the rim of a drilled hole has its largest curvature across the rim):
  // such vertices take their direction from their neighbours, or from the prior.
  constexpr double kCrease = 30.0 * 3.14159265358979323846 / 180.0;
  for (const TopoEdge& e : topology.edges)
    if (e.is_nonmanifold() || e.dihedral > kCrease) weight[e.v0] = weight[e.v1] = 0.0f;
  const Neighbours nb = vertex_neighbours(topology, nv);
  constexpr double kPrior = 0.05;  // the rings' weight: decides only where curvature is silent
  for (int it = 0; it < iterations; ++it) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 2048), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t v = r.begin(); v != r.end(); ++v) {
        const dvec3 n(curvature.normals[v]);
        dvec3 sum = double(weight[v]) * dir[v];
        for (std::uint32_t i = nb.offsets[v]; i < nb.offsets[v + 1]; ++i) {
          const std::uint32_t u = nb.vertices[i];
          sum += double(weight[u]) * aligned(dir[u], dir[v]);
        }
        sum += kPrior * aligned(ring_direction(n), sum == dvec3(0.0) ? dir[v] : sum);
        const dvec3 t = tangent_part(sum, n);
        const double len = glm::length(t);
        next[v] = len > 0.0 && std::isfinite(len) ? t / len : dir[v];
      }
    });
    std::swap(dir, next);
  }
  out.primary.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) out.primary[v] = glm::vec3(dir[v]);
  return out;
}

std::vector<std::uint8_t> smooth_shaded_faces(const Mesh& mesh, std::span<const glm::vec3> corner_normals) {
  LW_CHECK(corner_normals.size() == 3 * mesh.triangle_count());
  // A flat facet's corners all carry one normal (split at its creases); on a smooth surface
  // they differ, if only by a tenth of a degree on a fine mesh. 1 - 1e-6 is about 0.08 degrees,
  // far above float rounding of a unit vector.
  constexpr double kSameCos = 1.0 - 1e-6;
  std::vector<std::uint8_t> out(mesh.triangle_count(), 0);
  tbb::parallel_for(std::size_t(0), out.size(), [&](std::size_t f) {
    const dvec3 n0(corner_normals[3 * f]), n1(corner_normals[3 * f + 1]), n2(corner_normals[3 * f + 2]);
    out[f] = glm::dot(n0, n1) < kSameCos || glm::dot(n1, n2) < kSameCos || glm::dot(n2, n0) < kSameCos;
  });
  return out;
}

void make_hatch_rank_map_into(HatchRankMap& map, std::vector<HatchFieldTexel>& field_rows,
                              const SampleContext& context, const HatchDirections& directions,
                              std::span<const std::uint8_t> smooth_faces, float stroke_width_px, int row_begin,
                              int row_end) {
  LW_CHECK(directions.primary.size() == context.mesh->vertex_count());
  const int width = context.camera.width, height = context.camera.height;
  if (row_end < 0) row_end = height;
  LW_CHECK(0 <= row_begin && row_begin <= row_end && row_end <= height);
  const int reach = stroke_reach_rows(stroke_width_px);
  const int field_y0 = std::max(0, row_begin - reach), field_y1 = std::min(height, row_end + reach);
  std::vector<HatchFieldTexel>& texels = field_rows;
  texels.resize(std::size_t(width) * std::size_t(field_y1 - field_y0));  // every texel is written below
  tbb::parallel_for(tbb::blocked_range<int>(field_y0, field_y1, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < width; ++x)
        texels[std::size_t(y - field_y0) * std::size_t(width) + std::size_t(x)] =
            field_at(context, directions, smooth_faces, x, y);
  });
  const FieldRows field{texels, width, height, field_y0, field_y1};
  map.width = width;
  map.height = row_end - row_begin;
  map.y0 = row_begin;
  map.texels.resize(std::size_t(width) * std::size_t(map.height));  // every texel is written below
  tbb::parallel_for(tbb::blocked_range<int>(row_begin, row_end, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < width; ++x) {
        HatchRankTexel& out = map.texels[std::size_t(y - row_begin) * std::size_t(width) + std::size_t(x)];
        if (!texels[std::size_t(y - field_y0) * std::size_t(width) + std::size_t(x)].smooth) {
          out = HatchRankTexel{};
          continue;
        }
        const StrokeHit a = strokes_through(field, x, y, 0, stroke_width_px);
        const StrokeHit b = strokes_through(field, x, y, 1, stroke_width_px);
        out = {a.rank, a.cover, b.rank, b.cover, true};
      }
  });
}

HatchRankMap make_hatch_rank_map(const SampleContext& context, const HatchDirections& directions,
                                 std::span<const std::uint8_t> smooth_faces, float stroke_width_px, int row_begin,
                                 int row_end) {
  HatchRankMap map;
  std::vector<HatchFieldTexel> field;
  make_hatch_rank_map_into(map, field, context, directions, smooth_faces, stroke_width_px, row_begin, row_end);
  return map;
}

float curvature_hatch_paper(const HatchRankTexel& texel, float darkness) {
  const float t = std::clamp(darkness, 0.0f, 1.0f);
  // Densities: the fraction of strokes drawn. None in highlights; sparse where lit.
  const float primary = t < 0.06f ? 0.0f : std::clamp(0.15f + (t - 0.06f) * 1.6f, 0.0f, 1.0f);
  const float cross = std::clamp((t - 0.45f) * 2.2f, 0.0f, 1.0f);
  const float s = std::clamp((t - 0.7f) / 0.3f, 0.0f, 1.0f);
  const float fill = 0.8f * s * s * (3.0f - 2.0f * s);
  // A stroke fades in over a small range of density, so a tone gradient along a stroke does
  // not cut it with a hard end.
  const auto drawn = [](float rank, float density) { return std::clamp((density - rank) / 0.04f + 0.5f, 0.0f, 1.0f); };
  const float ink1 = texel.cover1 * drawn(texel.rank1, primary);
  const float ink2 = texel.cover2 * drawn(texel.rank2, cross);
  return (1.0f - ink1) * (1.0f - ink2) * (1.0f - fill);
}

}  // namespace lw
