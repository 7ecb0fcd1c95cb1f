#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "geometry/primitives.h"
#include "geometry/ray_scene.h"

namespace lw {
namespace {

TEST(RayScene, RayThroughSphereCentreHitsAtAnalyticDistance) {
  const Mesh sphere = make_icosphere({0, 0, 0}, 1.0, 5);  // all vertices on the unit sphere
  const RayScene scene(sphere);
  Ray ray;
  ray.origin = {0.0, 0.0, 5.0};
  ray.direction = glm::normalize(glm::dvec3(0.0, 0.0, -1.0) + glm::dvec3(1e-4, 2e-4, 0.0));
  const auto hit = scene.intersect(ray);
  ASSERT_TRUE(hit);
  // A tessellated sphere lies inside the true one by at most the chord sagitta.
  EXPECT_NEAR(hit->t, 4.0, 2e-3);
  EXPECT_GE(hit->t, 4.0 - 1e-6);
}

TEST(RayScene, IgnoredTrianglesAreSkipped) {
  const Mesh sphere = make_icosphere({0, 0, 0}, 1.0, 3);
  const RayScene scene(sphere);
  Ray ray;
  ray.origin = {0.01, 0.02, 5.0};
  ray.direction = {0, 0, -1};
  const auto first = scene.intersect(ray);
  ASSERT_TRUE(first);
  const std::vector<std::uint32_t> ignore = {first->triangle};
  const auto second = scene.intersect(ray, ignore);
  ASSERT_TRUE(second);
  EXPECT_NE(second->triangle, first->triangle);
  EXPECT_GT(second->t, 5.5);  // the far side of the sphere
  EXPECT_TRUE(scene.occluded(ray));
  ray.tmax = 3.5;
  EXPECT_FALSE(scene.occluded(ray));
}

TEST(RayScene, CountHitsCountsSurfacesNotTriangles) {
  Mesh two = make_icosphere({0, 0, 0}, 1.0, 3);
  append_mesh(two, make_icosphere({0, 0, -4}, 1.0, 3));
  const RayScene scene(two);
  Ray ray;
  ray.origin = {0, 0, 5};  // straight through vertices and edges of both spheres
  ray.direction = {0, 0, -1};
  EXPECT_EQ(scene.count_hits(ray, {}, 10), 4);
  EXPECT_EQ(scene.count_hits(ray, {}, 3), 3);
  ray.tmax = 5.0;  // only the near side of the first sphere (t = 4)
  EXPECT_EQ(scene.count_hits(ray, {}, 10), 1);
  ray.tmax = 7.0;  // both sides of the first sphere (t = 4 and 6)
  EXPECT_EQ(scene.count_hits(ray, {}, 10), 2);
}

TEST(RayScene, ScaleInvariant) {
  for (double scale : {1e-3, 1.0, 1e3}) {
    Mesh box = make_box({0, 0, 0}, {1, 1, 1});
    for (auto& p : box.positions) p *= float(scale);
    const RayScene scene(box);
    Ray ray;
    ray.origin = glm::dvec3(0.5, 0.5, 3.0) * scale;
    ray.direction = {0, 0, -1};
    const auto hit = scene.intersect(ray);
    ASSERT_TRUE(hit) << scale;
    EXPECT_NEAR(hit->t / scale, 2.0, 1e-6) << scale;
    EXPECT_EQ(scene.count_hits(ray, {}, 10), 2) << scale;
  }
}

// Packets answer exactly what single rays do: coherent rays through a grid over two spheres
// (hits, misses, edges and vertices), in packets of every size from 1 to 16, scaled.
TEST(RayScene, PacketsMatchSingleRays) {
  for (double scale : {1e-3, 1.0, 1e3}) {
    Mesh two = make_icosphere({0, 0, 0}, 1.0, 3);
    append_mesh(two, make_icosphere({0.8, 0.3, -2.0}, 0.7, 2));
    for (auto& p : two.positions) p *= float(scale);
    const RayScene scene(two);
    std::vector<Ray> rays;
    for (int j = 0; j < 23; ++j)
      for (int i = 0; i < 23; ++i) {
        Ray ray;
        ray.origin = glm::dvec3(0.0, 0.0, 6.0) * scale;
        const glm::dvec3 target = glm::dvec3(-1.6 + 0.15 * i, -1.6 + 0.15 * j, 0.0) * scale;
        ray.direction = glm::normalize(target - ray.origin);
        ray.tmin = 0.5 * scale;
        ray.tmax = (i == 5 ? 5.5 : 1e30) * scale;  // one column ends before the first sphere
        rays.push_back(ray);
      }
    int hits = 0, misses = 0;
    for (std::size_t size = 1; size <= RayScene::kPacketSize; ++size)
      for (std::size_t begin = 0; begin + size <= rays.size(); begin += size) {
        std::vector<std::optional<RayHit>> packet(size);
        scene.intersect_packet(std::span(rays).subspan(begin, size), packet);
        for (std::size_t i = 0; i < size; ++i) {
          const std::optional<RayHit> single = scene.intersect(rays[begin + i]);
          ASSERT_EQ(bool(packet[i]), bool(single)) << scale << " " << begin + i;
          if (!single) {
            ++misses;
            continue;
          }
          ++hits;
          EXPECT_EQ(packet[i]->triangle, single->triangle) << begin + i;
          EXPECT_NEAR(packet[i]->t / scale, single->t / scale, 1e-6) << begin + i;
          EXPECT_NEAR(packet[i]->u, single->u, 1e-6);
          EXPECT_NEAR(packet[i]->v, single->v, 1e-6);
        }
      }
    EXPECT_GT(hits, 1000);
    EXPECT_GT(misses, 1000);
  }
}

// The build quality changes how the BVH is built, never what a ray meets: the lines and the
// shading keep their exact answers whichever the pipeline chooses.
TEST(RayScene, EveryBuildQualityGivesTheSameHits) {
  Mesh two = make_icosphere({0, 0, 0}, 1.0, 4);
  append_mesh(two, make_icosphere({0.8, 0.3, -2.0}, 0.7, 3));
  const RayScene low(two, BvhQuality::low), medium(two, BvhQuality::medium), high(two, BvhQuality::high);
  int hits = 0;
  for (int j = 0; j < 41; ++j)
    for (int i = 0; i < 41; ++i) {
      Ray ray;
      ray.origin = {0.1, -0.05, 6.0};
      ray.direction = glm::normalize(glm::dvec3(-1.6 + 0.08 * i, -1.6 + 0.08 * j, 0.0) - ray.origin);
      ray.tmin = 0.0;
      const std::optional<RayHit> a = medium.intersect(ray);
      for (const RayScene* other : {&low, &high}) {
        const std::optional<RayHit> b = other->intersect(ray);
        ASSERT_EQ(bool(a), bool(b)) << i << " " << j;
        if (!a) continue;
        EXPECT_EQ(a->triangle, b->triangle);
        EXPECT_EQ(a->t, b->t);
        EXPECT_EQ(medium.occluded(ray), other->occluded(ray));
      }
      hits += bool(a);
    }
  EXPECT_GT(hits, 500);
  EXPECT_LT(hits, 41 * 41);
}

// The near and far parts of a ray counted in one walk: surfaces at t = 4, 6 (first sphere) and
// 8, 10 (second), through vertices and edges (each met by several triangles, one surface).
TEST(RayScene, CountHitsSplitCountsEachPartApart) {
  Mesh two = make_icosphere({0, 0, 0}, 1.0, 3);
  append_mesh(two, make_icosphere({0, 0, -4}, 1.0, 3));
  const RayScene scene(two);
  Ray ray;
  ray.origin = {0, 0, 5};
  ray.direction = {0, 0, -1};
  EXPECT_EQ(scene.count_hits_split(ray, 7.0, {}, {}, {}, {}, 10), 4);
  EXPECT_EQ(scene.count_hits_split(ray, 7.0, {}, {}, {}, {}, 3), 3);
  // The first sphere's front triangles skipped in the near part only, then in the far part only.
  std::vector<std::uint32_t> front;
  for (std::uint32_t f = 0; f < two.triangle_count(); ++f) {
    const glm::uvec3 t = two.triangles[f];
    if (two.positions[t[0]].z > 0.9f || two.positions[t[1]].z > 0.9f || two.positions[t[2]].z > 0.9f) front.push_back(f);
  }
  ASSERT_FALSE(front.empty());
  EXPECT_EQ(scene.count_hits_split(ray, 7.0, front, {}, {}, {}, 10), 3);
  EXPECT_EQ(scene.count_hits_split(ray, 7.0, {}, {}, front, {}, 10), 4);  // none of them lies past 7
  EXPECT_EQ(scene.count_hits_split(ray, 3.0, {}, {}, front, {}, 10), 3);  // all past 3
}

// Over random rays, splits, faces to skip and caps, the one walk counts what the two queries
// of the near and far parts count (visibility's QI relied on the two until it used this).
TEST(RayScene, CountHitsSplitIsTheTwoQueries) {
  Mesh mesh = make_icosphere({0, 0, 0}, 1.0, 3);
  append_mesh(mesh, make_icosphere({0.4, 0.2, -1.5}, 0.8, 2));
  append_mesh(mesh, make_icosphere({-0.3, -0.5, 1.2}, 0.6, 2));
  const RayScene scene(mesh);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), part(0.0, 1.0);
  std::uniform_int_distribution<std::uint32_t> face(0, std::uint32_t(mesh.triangle_count() - 1));
  int hit_rays = 0, both_parts = 0;
  for (int k = 0; k < 20000; ++k) {
    Ray ray;
    ray.origin = glm::dvec3(unit(rng), unit(rng), unit(rng)) * 1.5;
    ray.direction = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
    ray.tmin = 0.01 * part(rng);
    ray.tmax = 6.0 * part(rng) + 0.1;
    const double split = ray.tmin + (ray.tmax - ray.tmin) * part(rng);
    std::vector<std::uint32_t> near_ignore, far_ignore;
    if (const auto first = scene.intersect(ray)) near_ignore.push_back(first->triangle);
    for (int j = 0; j < 40; ++j) (j % 2 ? near_ignore : far_ignore).push_back(face(rng));
    const int cap = 1 + k % 4;
    Ray near = ray, far = ray;
    near.tmax = split;
    far.tmin = split;
    const int far_count = scene.count_hits(far, far_ignore, cap);
    const int expected = far_count + (far_count < cap ? scene.count_hits(near, near_ignore, cap - far_count) : 0);
    ASSERT_EQ(scene.count_hits_split(ray, split, near_ignore, {}, far_ignore, {}, cap), expected) << k;
    hit_rays += expected > 0;
    both_parts += far_count > 0 && scene.count_hits(near, near_ignore, cap) > 0;
  }
  EXPECT_GT(hit_rays, 3000);   // the rays did meet surfaces
  EXPECT_GT(both_parts, 150);  // in both parts at once
}

}  // namespace
}  // namespace lw
