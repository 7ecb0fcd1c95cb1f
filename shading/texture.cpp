#include "shading/texture.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace lw {

namespace {

int wrap(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

glm::vec4 sample_bilinear(const Image& image, const glm::vec2& uv) {
  if (image.width <= 0 || image.height <= 0) return glm::vec4(1.0f);
  // Texel centres sit at half-integers, as in OpenGL.
  const float x = uv.x * float(image.width) - 0.5f;
  const float y = (1.0f - uv.y) * float(image.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float tx = x - fx, ty = y - fy;
  const int x0 = wrap(int(fx), image.width), x1 = wrap(int(fx) + 1, image.width);
  const int y0 = wrap(int(fy), image.height), y1 = wrap(int(fy) + 1, image.height);
  const glm::vec4 top = glm::mix(image.at(x0, y0), image.at(x1, y0), tx);
  const glm::vec4 bottom = glm::mix(image.at(x0, y1), image.at(x1, y1), tx);
  return glm::mix(top, bottom, ty);
}

glm::vec4 sample_nearest(const Image& image, const glm::vec2& uv) {
  if (image.width <= 0 || image.height <= 0) return glm::vec4(1.0f);
  const int x = wrap(int(std::floor(uv.x * float(image.width))), image.width);
  const int y = wrap(int(std::floor((1.0f - uv.y) * float(image.height))), image.height);
  return image.at(x, y);
}

int texture_side_for(int width, int height) { return std::clamp(2 * std::max(width, height), 1024, 8192); }

std::vector<Image> load_material_textures(const Mesh& mesh, int max_side) {
  std::vector<Image> textures(mesh.materials.size());
  std::map<std::filesystem::path, std::size_t> first_use;
  for (std::size_t m = 0; m < mesh.materials.size(); ++m) {
    const std::filesystem::path& path = mesh.materials[m].diffuse_texture;
    if (path.empty()) continue;
    const auto [it, inserted] = first_use.emplace(path, m);
    textures[m] = inserted ? read_texture(path, max_side) : textures[it->second];
  }
  return textures;
}

}  // namespace lw
