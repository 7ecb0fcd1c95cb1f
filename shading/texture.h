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

// One image per material: its diffuse texture read with read_texture, or empty when it has
// none. Each file is read once even when several materials share it. Textures are reduced to
// at most max_side pixels a side (see texture_side_for). Throws InputError (from
// read_texture) naming a texture that cannot be read.
std::vector<Image> load_material_textures(const Mesh& mesh, int max_side = 8192);

// The texture side a render of width x height can use: twice its larger side (a texture
// seen at most about once across the image, with room for magnification), 1024 to 8192.
int texture_side_for(int width, int height);

}  // namespace lw
