#include "shading/gl/present.h"

#include <algorithm>
#include <vector>

#include <epoxy/gl.h>

#include "shading/gl/gl_context.h"

namespace lw {

namespace {

// One triangle covering the viewport; each fragment fetches its own texel (no filtering, so
// pixel blocks and anti-aliased edges reach the window exactly as drawn).
const char* const kPresentVertexShader = R"glsl(
#version 450 core
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)glsl";

const char* const kPresentFragmentShader = R"glsl(
#version 450 core
layout(location = 0) out vec4 FragColor;
layout(binding = 0) uniform sampler2D Linear;
vec3 srgbFromLinear(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
  vec4 c = texelFetch(Linear, ivec2(gl_FragCoord.xy), 0);
  FragColor = vec4(srgbFromLinear(c.rgb), 1.0);
}
)glsl";

}  // namespace

GlPresenter::GlPresenter() {
  const GLuint vs = compile_gl_shader(GL_VERTEX_SHADER, kPresentVertexShader, "present vertex");
  const GLuint fs = compile_gl_shader(GL_FRAGMENT_SHADER, kPresentFragmentShader, "present fragment");
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    glDeleteProgram(program_);
    throw GlError("GL: the present program does not link");
  }
  glCreateVertexArrays(1, &vao_);  // core profile: a draw needs a VAO, even without attributes
}

GlPresenter::~GlPresenter() {
  glDeleteProgram(program_);
  glDeleteVertexArrays(1, &vao_);
  if (texture_) glDeleteTextures(1, &texture_);
}

void GlPresenter::show(std::uint32_t texture, int width, int height) const {
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_FRAMEBUFFER_SRGB);  // the shader encodes
  glUseProgram(program_);
  glBindTextureUnit(0, texture);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  check_gl("GL: showing the image");
}

void GlPresenter::show(const Image& image) {
  if (!texture_ || texture_width_ != image.width || texture_height_ != image.height) {
    if (texture_) glDeleteTextures(1, &texture_);
    glCreateTextures(GL_TEXTURE_2D, 1, &texture_);
    glTextureStorage2D(texture_, 1, GL_RGBA32F, image.width, image.height);
    texture_width_ = image.width;
    texture_height_ = image.height;
  }
  // Image rows run top-down, GL's bottom-up: upload them flipped.
  std::vector<glm::vec4> rows(image.pixels.size());
  for (int y = 0; y < image.height; ++y)
    std::copy_n(&image.at(0, image.height - 1 - y), image.width, rows.begin() + std::ptrdiff_t(y) * image.width);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(texture_, 0, 0, 0, image.width, image.height, GL_RGBA, GL_FLOAT, rows.data());
  show(texture_, image.width, image.height);
}

}  // namespace lw
