// Issue 17's known answers for the styles a user steers: pixel art on one block grid with a
// palette, Gooch warm where lit and cool in shadow by default, and shadows with their own tone
// per style over an analytic sphere-over-plane shadow, with no lit sliver along its edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "geometry/error.h"
#include "geometry/math.h"
#include "geometry/ray_scene.h"
#include "shading/composite.h"
#include "shading/gbuffer.h"
#include "shading/palette.h"
#include "shading/shade.h"
#include "tests/shading/test_shade_scenes.h"

namespace lw {
namespace {

using shade_test::front_camera;

int byte_of(float linear) { return int(std::lround(srgb_from_linear(std::clamp(linear, 0.0f, 1.0f)) * 255.0f)); }

// ---- pixel art ----

TEST(PixelArt, LinesOnTheBlockGridKeepBlocksUniformAndInThePalette) {
  // A sphere without a material colour, pixel style, 6 px blocks, 8 colours with the line's
  // black kept among them; then a circle of ink around it drawn on the grid.
  Mesh sphere = make_uv_sphere(glm::dvec3(0.0), 1.0, 24, 48);
  shade_test::set_sphere_normals_and_uvs(sphere, glm::dvec3(0.0));
  const RayScene scene(sphere);
  const Camera camera = front_camera(120, 96, 2.6);
  ShadeOptions o;
  o.style = ShadeStyle::pixel;
  o.pixelate.block_px = 6;
  o.pixelate.palette_colors = 8;
  o.pixelate.keep_colors = {glm::vec3(0.0f)};
  o.samples = 4;
  ShadeResult shaded = shade_image_with_stats(sphere, scene, camera, o, shading_normals(sphere, 30.0));
  ASSERT_EQ(shaded.palette.size(), 8u);
  EXPECT_NE(std::find(shaded.palette.begin(), shaded.palette.end(), glm::vec3(0.0f)), shaded.palette.end());
  Stroke ring;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * kPi * i / 64.0;
    ring.line.points.push_back({60.0 + 36.9 * std::cos(a), 48.0 + 36.9 * std::sin(a), 5.0});
  }
  ring.line.closed = true;
  ring.style.width_px = 3.0;
  composite_strokes_on_grid(shaded.image, {ring}, 6, shaded.palette);
  const Image& image = shaded.image;
  std::set<std::array<int, 3>> colours;
  int ink_blocks = 0;
  for (int by = 0; by < image.height / 6; ++by)
    for (int bx = 0; bx < image.width / 6; ++bx) {
      const glm::vec4 c = image.at(bx * 6, by * 6);
      for (int y = by * 6; y < by * 6 + 6; ++y)
        for (int x = bx * 6; x < bx * 6 + 6; ++x) ASSERT_EQ(image.at(x, y), c) << "block " << bx << "," << by;
      if (c == glm::vec4(1.0f)) continue;  // paper
      colours.insert({byte_of(c.r), byte_of(c.g), byte_of(c.b)});
      ink_blocks += c == glm::vec4(0, 0, 0, 1) ? 1 : 0;
    }
  EXPECT_LE(colours.size(), 8u);
  EXPECT_GE(colours.size(), 4u);  // the sphere's shading has several tones
  // The ring, 2 pi 36.9 px long, crosses about 2 pi 36.9 / 6 = 39 blocks, each once at least.
  EXPECT_GE(ink_blocks, 38);
  EXPECT_LE(ink_blocks, 80);
}

TEST(PixelArt, FixedPaletteAndPaperStaysPaper) {
  const Mesh sphere = shade_test::lit_sphere(glm::vec3(0.7f, 0.3f, 0.2f), 16);
  const RayScene scene(sphere);
  ShadeOptions o;
  o.style = ShadeStyle::pixel;
  o.pixelate.block_px = 4;
  o.pixelate.palette = parse_palette("GIMP Palette\nName: three\nColumns: 3\n# comment\n255 0 0 red\n40 10 10\n0 0 255\n",
                                     "three.gpl");
  ASSERT_EQ(o.pixelate.palette.size(), 3u);
  const ShadeResult shaded = shade_image_with_stats(sphere, scene, front_camera(64, 64, 2.4), o,
                                                    shading_normals(sphere, 30.0));
  EXPECT_EQ(shaded.palette, o.pixelate.palette);
  int paper = 0;
  for (const glm::vec4& p : shaded.image.pixels) {
    if (p == glm::vec4(1.0f)) {
      ++paper;
      continue;
    }
    EXPECT_NE(std::find(o.pixelate.palette.begin(), o.pixelate.palette.end(), glm::vec3(p)), o.pixelate.palette.end());
  }
  EXPECT_GT(paper, 64 * 64 / 4);  // the corners are paper, not the nearest palette colour
}

TEST(PixelArt, PaletteFilesNameTheLineOfAMistake) {
  EXPECT_EQ(parse_palette("ff0000\n#00ff00\n; comment\n0000ff name\n", "p.hex").size(), 3u);
  const glm::vec3 red = parse_palette("#ff0000\n", "p.hex")[0];
  EXPECT_FLOAT_EQ(red.r, 1.0f);
  EXPECT_FLOAT_EQ(red.g, 0.0f);
  try {
    parse_palette("ff0000\nf00\n", "p.hex");
    FAIL() << "a 3-digit colour must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.hex:2:"), std::string::npos) << e.what();
  }
  try {
    parse_palette("GIMP Palette\n255 0\n", "g.gpl");
    FAIL() << "a colour with two channels must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("g.gpl:2:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_palette("# only a comment? no: not hex\n", "c.hex"), InputError);
  EXPECT_THROW(parse_palette("\n\n", "empty.hex"), InputError);
}

// ---- Gooch ----

// Mean R - B (8-bit sRGB) over the brightest and darkest quartiles of the sphere's pixels by
// the analytic n.l, for a unit sphere filling an orthographic view of height 2.4.
struct Quartiles {
  double lit = 0, shadow = 0;
};
Quartiles gooch_quartiles(const Image& image, const glm::vec3& light) {
  std::vector<std::pair<float, int>> by_light;  // (n.l, R - B)
  const glm::vec3 l = glm::normalize(light);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double px = ((x + 0.5) / image.width - 0.5) * 2.4, py = (0.5 - (y + 0.5) / image.height) * 2.4;
      const double r2 = px * px + py * py;
      if (r2 > 0.95 * 0.95) continue;  // inside the silhouette, clear of its anti-aliased edge
      const glm::vec3 n(float(px), float(py), float(std::sqrt(1.0 - r2)));
      const glm::vec4 c = image.at(x, y);
      by_light.push_back({glm::dot(n, l), byte_of(c.r) - byte_of(c.b)});
    }
  std::sort(by_light.begin(), by_light.end());
  const std::size_t q = by_light.size() / 4;
  Quartiles out;
  for (std::size_t i = 0; i < q; ++i) {
    out.shadow += by_light[i].second;
    out.lit += by_light[by_light.size() - 1 - i].second;
  }
  out.shadow /= double(q);
  out.lit /= double(q);
  return out;
}

TEST(Gooch, DefaultIsWarmWhereLitAndCoolInShadow) {
  // The default material (no colour) and the default light, as a user sees it first.
  Mesh sphere = make_uv_sphere(glm::dvec3(0.0), 1.0, 48, 96);
  shade_test::set_sphere_normals_and_uvs(sphere, glm::dvec3(0.0));
  ASSERT_FALSE(sphere.materials.at(0).has_diffuse);
  const RayScene scene(sphere);
  ShadeOptions o;
  o.style = ShadeStyle::gooch;
  o.samples = 1;
  const Image image = shade_image(sphere, scene, front_camera(96, 96, 2.4), o);
  const Quartiles q = gooch_quartiles(image, o.light_dir);
  EXPECT_GE(q.lit, 20.0);
  EXPECT_LE(q.shadow, -20.0);
  // Before issue 17 the default palette blue gave the lit quartile little warmth (+18 of 255
  // on the bunny): the grey really is what makes the difference.
  const glm::vec3 blue = palette_color(0);
  const GoochTones tones = gooch_tones(blue, o.gooch);
  EXPECT_LT(tones.warm.r - tones.warm.b, 0.2f);
}

TEST(Gooch, ToneOptionsAreThePapersBlueAndYellow) {
  GoochParams p;
  p.cool = {0.0f, 0.1f, 0.5f};
  p.warm = {0.6f, 0.3f, 0.0f};
  p.alpha = 0.1f;
  p.beta = 0.5f;
  const glm::vec3 kd(0.4f);
  const GoochTones t = gooch_tones(kd, p);
  EXPECT_FLOAT_EQ(t.cool.g, 0.1f + 0.04f);
  EXPECT_FLOAT_EQ(t.cool.b, 0.5f + 0.04f);
  EXPECT_FLOAT_EQ(t.warm.r, 0.6f + 0.2f);
  EXPECT_FLOAT_EQ(t.warm.b, 0.2f);
}

// ---- light and shadows ----

// A unit sphere centred at (0, 0.2, 0) over the plane y = -1 (8 x 8), seen from the front and
// above, lit from above-right-front. Camera space light, as --light.
struct ShadowScene {
  Mesh mesh;
  Camera camera;
  glm::dvec3 centre{0.0, 0.2, 0.0};
  double radius = 1.0;
};

ShadowScene sphere_over_plane() {
  ShadowScene s;
  Mesh sphere = make_uv_sphere(s.centre, s.radius, 48, 96);
  shade_test::set_sphere_normals_and_uvs(sphere, s.centre);
  set_single_object(sphere, "sphere", glm::vec3(0.8f));
  Mesh floor = make_plane(0.0, 0.0, 0.0, 8.0, 1);
  transform_mesh(floor, glm::dmat4(glm::dvec4(1, 0, 0, 0), glm::dvec4(0, 0, -1, 0), glm::dvec4(0, 1, 0, 0),
                                   glm::dvec4(0, -1.0, 0, 1)));
  shade_test::set_flat_normals_and_planar_uvs(floor, 1.0);
  set_single_object(floor, "floor", glm::vec3(0.8f));
  s.mesh = sphere;
  append_mesh(s.mesh, floor);
  Camera intrinsics;
  intrinsics.width = 160;
  intrinsics.height = 120;
  intrinsics.projection = Projection::orthographic;
  intrinsics.ortho_height = 5.0;
  intrinsics.near_plane = 0.1;
  intrinsics.far_plane = 100.0;
  s.camera = look_at(glm::dvec3(0.0, 6.0, 6.0), glm::dvec3(0.0, -0.5, 0.0), glm::dvec3(0, 1, 0), intrinsics);
  return s;
}

enum class Region { sphere_lit, sphere_dark, floor_lit, floor_shadow, edge };

// Where pixel (x, y)'s centre ray lands, analytically: on the sphere (lit or facing away, with a
// margin about the terminator) or on the floor (in the sphere's shadow along the world light
// or not, with a margin of 4% of the radius about the shadow's edge), or near an edge.
Region region_of(const ShadowScene& s, const glm::dvec3& light_world, int x, int y, double terminator = 0.15) {
  const Ray ray = camera_ray(s.camera, x + 0.5, y + 0.5);
  const glm::dvec3 d = glm::normalize(ray.direction);
  const glm::dvec3 oc = ray.origin - s.centre;
  const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - s.radius * s.radius;
  const double disc = b * b - c;
  if (disc > 0) {
    if (disc < 0.05) return Region::edge;  // grazing the silhouette
    const glm::dvec3 p = ray.origin + d * (-b - std::sqrt(disc));
    const double nl = glm::dot(glm::normalize(p - s.centre), light_world);
    if (std::abs(nl) < terminator) return Region::edge;  // about the terminator
    return nl > 0 ? Region::sphere_lit : Region::sphere_dark;
  }
  const double t = (-1.0 - ray.origin.y) / d.y;
  const glm::dvec3 p = ray.origin + d * t;
  if (std::abs(p.x) > 3.8 || std::abs(p.z) > 3.8) return Region::edge;
  const glm::dvec3 q = p - s.centre;
  const double along = glm::dot(q, light_world);
  const double across = glm::length(q - along * light_world);
  // In shadow: the ray from the floor point towards the light passes through the sphere.
  if (along < 0 && across < 0.96 * s.radius) return Region::floor_shadow;
  if (along >= 0 || across > 1.04 * s.radius) return Region::floor_lit;
  return Region::edge;
}

TEST(Shadows, ToonShadowIsItsOwnBandWithNoLitSliver) {
  const ShadowScene s = sphere_over_plane();
  const RayScene scene(s.mesh);
  ShadeOptions o;
  o.style = ShadeStyle::toon;
  o.toon.specular = false;
  o.light_dir = {0.3f, 0.9f, 0.2f};  // camera space: mostly up the image
  o.samples = 1;
  const Image plain = shade_image(s.mesh, scene, s.camera, o);
  o.shadows = true;
  const Image shadowed = shade_image(s.mesh, scene, s.camera, o);
  const glm::dvec3 l = glm::normalize(glm::dmat3(s.camera.world_from_camera) * glm::dvec3(glm::normalize(o.light_dir)));
  const float shadow_tone = 0.8f * o.ambient * o.shadow_level;
  const float floor_lit = 0.8f * lit(toon_band(float(l.y), o.toon.levels, 0.0f), o.ambient);
  int floor_shadow = 0, changed = 0, pixels = 0;
  for (int y = 0; y < s.camera.height; ++y)
    for (int x = 0; x < s.camera.width; ++x) {
      const Region r = region_of(s, l, x, y);
      const float v = shadowed.at(x, y).r;
      ++pixels;
      changed += std::abs(v - plain.at(x, y).r) > 1e-4f ? 1 : 0;
      switch (r) {
        case Region::floor_shadow:
          ++floor_shadow;
          ASSERT_NEAR(v, shadow_tone, 1e-5f) << "floor in the shadow at " << x << "," << y;
          break;
        case Region::sphere_dark:  // the side facing away is the same shadow: no sliver between
          ASSERT_NEAR(v, shadow_tone, 1e-5f) << "sphere facing away at " << x << "," << y;
          break;
        case Region::floor_lit:
          ASSERT_NEAR(v, floor_lit, 1e-5f) << "lit floor at " << x << "," << y;
          break;
        case Region::sphere_lit:
          ASSERT_GT(v, shadow_tone + 0.05f) << "lit sphere at " << x << "," << y;
          break;
        case Region::edge:
          break;
      }
    }
  EXPECT_GT(floor_shadow, 300);
  // The shadow is its own band: below the darkest lit band, so every shadowed pixel changes.
  EXPECT_LT(shadow_tone, 0.8f * o.ambient);
  EXPECT_GT(changed, pixels / 10);
}

// The shadow's edge on the sphere is its smooth terminator (where the interpolated normal turns
// from the light), not the facets': a face that looks away while its shading normals do not is
// lit, unless something beyond its neighbours blocks the light. With faces looking away counted
// as shadow, the edge zigzagged along the triangles, over a band of n.l up to about 0.1 here.
TEST(Shadows, TerminatorFollowsTheShadingNormalsNotTheFacets) {
  const ShadowScene s = sphere_over_plane();
  const RayScene scene(s.mesh);
  ShadeOptions o;
  o.style = ShadeStyle::toon;
  o.toon.specular = false;
  o.light_dir = {0.3f, 0.9f, 0.2f};
  o.samples = 1;
  o.shadows = true;
  const Image shadowed = shade_image(s.mesh, scene, s.camera, o);
  const glm::dvec3 l = glm::normalize(glm::dmat3(s.camera.world_from_camera) * glm::dvec3(glm::normalize(o.light_dir)));
  const float shadow_tone = 0.8f * o.ambient * o.shadow_level;
  int lit_near_terminator = 0;
  for (int y = 0; y < s.camera.height; ++y)
    for (int x = 0; x < s.camera.width; ++x) {
      const Region r = region_of(s, l, x, y, 0.03);
      const float v = shadowed.at(x, y).r;
      if (r == Region::sphere_lit) {
        ASSERT_GT(v, shadow_tone + 0.05f) << "lit sphere at " << x << "," << y;
        if (region_of(s, l, x, y) == Region::edge) ++lit_near_terminator;
      }
      if (r == Region::sphere_dark) {
        ASSERT_NEAR(v, shadow_tone, 1e-5f) << "sphere facing away at " << x << "," << y;
      }
    }
  EXPECT_GT(lit_near_terminator, 20);  // the band the old margin left out is really tested
}

TEST(Shadows, GoochShadowIsCoolAndHatchShadowIsDenser) {
  const ShadowScene s = sphere_over_plane();
  const RayScene scene(s.mesh);
  ShadeOptions o;
  o.light_dir = {0.3f, 0.9f, 0.2f};
  o.samples = 1;
  o.shadows = true;
  const glm::dvec3 l = glm::normalize(glm::dmat3(s.camera.world_from_camera) * glm::dvec3(glm::normalize(o.light_dir)));
  o.style = ShadeStyle::gooch;
  const Image gooch = shade_image(s.mesh, scene, s.camera, o);
  const glm::vec3 cool = gooch_tones(glm::vec3(0.8f), o.gooch).cool;
  o.style = ShadeStyle::hatch;
  const Image hatch_shadowed = shade_image(s.mesh, scene, s.camera, o);
  o.shadows = false;
  const Image hatch_plain = shade_image(s.mesh, scene, s.camera, o);
  double with = 0, without = 0;
  int n = 0;
  for (int y = 0; y < s.camera.height; ++y)
    for (int x = 0; x < s.camera.width; ++x) {
      if (region_of(s, l, x, y) != Region::floor_shadow) continue;
      const glm::vec4 c = gooch.at(x, y);
      ASSERT_NEAR(c.r, cool.r, 1e-5f);
      ASSERT_NEAR(c.b, cool.b, 1e-5f);
      with += hatch_shadowed.at(x, y).r;
      without += hatch_plain.at(x, y).r;
      ++n;
    }
  ASSERT_GT(n, 300);
  // Denser hatching: less paper in the shadow than in the lit floor it replaces, and less than
  // the ambient-only tone (the side facing away without shadows).
  EXPECT_LT(with / n, 0.6 * (without / n));
  const std::array<float, 6> h{0.9f, 0.75f, 0.6f, 0.45f, 0.3f, 0.15f};
  EXPECT_LT(hatch_blend(o.ambient * o.shadow_level, h), hatch_blend(o.ambient, h));
}

// ---- variable-width strokes as one outline ----

double distance_to(const Polyline& line, glm::dvec2 q) {
  double best = 1e300;
  const std::size_t n = line.points.size(), segments = line.closed ? n : n - 1;
  for (std::size_t k = 0; k < segments; ++k) {
    const glm::dvec2 a(line.points[k]), b(line.points[(k + 1) % n]);
    const double t = std::clamp(glm::dot(q - a, b - a) / std::max(glm::dot(b - a, b - a), 1e-30), 0.0, 1.0);
    best = std::min(best, glm::length(q - (a + t * (b - a))));
  }
  return best;
}

TEST(StrokeOutline, OneLoopWhoseFillIsTheWholeStrokeEvenWhereItTurnsTighterThanItsWidth) {
  std::vector<Polyline> lines;
  Polyline zigzag;  // 120 degree turns, segments shorter than the width
  for (int i = 0; i < 12; ++i) zigzag.points.push_back({20.0 + 5.0 * i, i % 2 == 0 ? 20.0 : 28.0, 1.0});
  lines.push_back(zigzag);
  Polyline spiral;  // curvature radius down to 1.5 px under a 10 px wide stroke
  for (int i = 0; i < 80; ++i) {
    const double a = 0.25 * i, radius = 1.5 + 0.3 * i;
    spiral.points.push_back({60.0 + radius * std::cos(a), 70.0 + radius * std::sin(a), 1.0});
  }
  lines.push_back(spiral);
  Polyline ring;  // closed, dense, a hole in the middle
  for (int i = 0; i < 90; ++i) {
    const double a = 2.0 * kPi * i / 90.0;
    ring.points.push_back({30.0 + 12.0 * std::cos(a), 75.0 + 12.0 * std::sin(a), 1.0});
  }
  ring.closed = true;
  lines.push_back(ring);
  Polyline hairpin{{{80.0, 20.0, 1.0}, {100.0, 20.0, 1.0}, {80.0, 21.0, 1.0}}};  // turns back on itself
  lines.push_back(hairpin);
  const double width = 10.0;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const Polyline& line = lines[li];
    const std::vector<double> widths(line.points.size(), width);
    const auto loops = stroke_outline(line, widths);
    EXPECT_EQ(loops.size(), line.closed ? 2u : 1u) << "line " << li;
    Stroke s;
    s.line = line;
    s.widths_px = widths;
    const int w = 120, h = 100;
    const std::vector<float> coverage = stroke_coverage(w, h, {s});
    int inside = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double d = distance_to(line, {x + 0.5, y + 0.5});
        const float c = coverage[std::size_t(y) * w + std::size_t(x)];
        if (d < 0.5 * width - 0.75) {
          ++inside;
          ASSERT_GT(c, 0.5f) << "a hole at " << x << "," << y << " in line " << li;
        }
        if (d > 0.5 * width + 0.75) {
          ASSERT_LT(c, 0.5f) << "ink outside at " << x << "," << y << " in line " << li;
        }
      }
    EXPECT_GT(inside, 50) << "line " << li;
  }
}

TEST(StrokeOutline, TaperedStrokeFollowsItsWidths) {
  Polyline line;
  std::vector<double> widths;
  for (int i = 0; i <= 40; ++i) {
    line.points.push_back({10.0 + 2.0 * i, 30.0 + 8.0 * std::sin(i * 0.15), 1.0});
    widths.push_back(1.0 + 0.25 * i);  // 1 px to 11 px
  }
  Stroke s;
  s.line = line;
  s.widths_px = widths;
  const std::vector<float> coverage = stroke_coverage(100, 60, {s});
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 100; ++x) {
      // The radius of the nearest point's disc, near enough for a taper this gentle.
      const glm::dvec2 q(x + 0.5, y + 0.5);
      double d = 1e300, radius = 0;
      for (std::size_t i = 0; i < line.points.size(); ++i) {
        const double di = glm::length(q - glm::dvec2(line.points[i])) - 0.5 * widths[i];
        if (di < d) d = di, radius = 0.5 * widths[i];
      }
      const float c = coverage[std::size_t(y) * 100 + std::size_t(x)];
      if (d < -1.0) {
        ASSERT_GT(c, 0.5f) << x << "," << y << " r " << radius;
      }
      if (d > 1.5) {
        ASSERT_LT(c, 0.5f) << x << "," << y << " r " << radius;
      }
    }
}

}  // namespace
}  // namespace lw
