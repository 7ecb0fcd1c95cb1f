#pragma once
// Sampling of material textures (map_Kd). Texture coordinates follow OBJ/OpenGL: (0,0) is the
// bottom-left of the image, so v is flipped against Image's top-down rows. Wrap mode: repeat.
#include <vector>

#include <glm/glm.hpp>

#include "geometry/mesh.h"
#include "shading/image.h"

namespace lw {

// Bilinear, wrap repeat; premultiplied RGBA as stored. An empty image samples as opaque white.
glm::vec4 sample_bilinear(const Image& image, const glm::vec2& uv);
// The texel containing uv (wrap repeat), no filtering.
glm::vec4 sample_nearest(const Image& image, const glm::vec2& uv);

// One image per material: its diffuse texture read with read_image, or empty when it has
// none. Each file is read once even when several materials share it. Throws InputError
// (from read_image) naming a texture that cannot be read.
std::vector<Image> load_material_textures(const Mesh& mesh);

}  // namespace lw
