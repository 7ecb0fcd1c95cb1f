#include "shading/gl/gl_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "geometry/error.h"
#include "shading/gl/adjacency.h"
#include "shading/gl/gl_context.h"
#include "shading/gl/shaders.h"
#include "shading/hatch_textures.h"
#include "shading/texture.h"

namespace lw {

namespace {

GLuint link_outline_program() {
  const GLuint vs = compile_gl_shader(GL_VERTEX_SHADER, kOutlineVertexShader, "vertex");
  const GLuint gs = compile_gl_shader(GL_GEOMETRY_SHADER, kOutlineGeometryShader, "geometry");
  const GLuint fs = compile_gl_shader(GL_FRAGMENT_SHADER, kOutlineFragmentShader, "fragment");
  const GLuint program = glCreateProgram();
  for (const GLuint s : {vs, gs, fs}) glAttachShader(program, s);
  glLinkProgram(program);
  for (const GLuint s : {vs, gs, fs}) glDeleteShader(s);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    glDeleteProgram(program);
    throw GlError("GL: the outline program does not link: " + log);
  }
  return program;
}

// A premultiplied RGBA float image as a GL texture, rows flipped so that t = 0 is the image's
// bottom row (texture coordinates follow OBJ/OpenGL, shading/texture.h).
GLuint upload_material_texture(const Image& image) {
  std::vector<glm::vec4> rows(image.pixels.size());
  for (int y = 0; y < image.height; ++y)
    std::copy_n(&image.at(0, image.height - 1 - y), image.width, rows.begin() + std::ptrdiff_t(y) * image.width);
  GLuint texture = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &texture);
  glTextureStorage2D(texture, 1, GL_RGBA32F, image.width, image.height);
  glTextureSubImage2D(texture, 0, 0, 0, image.width, image.height, GL_RGBA, GL_FLOAT, rows.data());
  glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR);  // shading/texture.h: bilinear, no mips
  glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_REPEAT);
  return texture;
}

// The tonal art map as a 2D array texture: layer t = tone t, every pyramid level a mip level.
GLuint upload_tonal_art_map(const TonalArtMap& tam) {
  const int levels = int(tam.levels.size());
  const int size = tam.levels.front().size;
  GLuint texture = 0;
  glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &texture);
  glTextureStorage3D(texture, levels, GL_R32F, size, size, kHatchTones);
  std::vector<float> layer;
  for (int level = 0; level < levels; ++level) {
    const TamLevel& l = tam.levels[std::size_t(level)];
    layer.resize(l.texels.size());
    for (int tone = 0; tone < kHatchTones; ++tone) {
      for (std::size_t i = 0; i < l.texels.size(); ++i) layer[i] = l.texels[i][std::size_t(tone)];
      glTextureSubImage3D(texture, level, 0, 0, tone, l.size, l.size, 1, GL_RED, GL_FLOAT, layer.data());
    }
  }
  glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_REPEAT);
  return texture;
}

glm::mat4 to_float(const glm::dmat4& m) { return glm::mat4(m); }

}  // namespace

// Triangles drawn with one look (a scene object's own, or the image-wide one) and one
// material's texture and tint.
inline constexpr std::uint32_t kImageWideLook = ~std::uint32_t(0);
struct MaterialRange {
  std::uint32_t object = kImageWideLook;  // object id of an object with its own look
  std::uint32_t material = 0;
  std::size_t first_triangle = 0;
  std::size_t triangle_count = 0;
};

struct GlRenderer::Impl {
  GLuint program = 0;
  GLuint vao = 0;
  GLuint vertex_buffer = 0;
  GLuint index_buffer = 0;
  std::vector<MaterialRange> ranges;
  std::vector<GLuint> material_textures;  // per material, 0 = none
  std::vector<glm::vec3> texture_tints;   // per material
  mutable GLuint tam_texture = 0;         // uploaded on the first hatch draw
  std::size_t triangles = 0;
  bool has_uvs = false;
  Bounds3 bounds;

  ~Impl() {
    glDeleteProgram(program);
    glDeleteVertexArrays(1, &vao);
    glDeleteBuffers(1, &vertex_buffer);
    glDeleteBuffers(1, &index_buffer);
    for (const GLuint t : material_textures)
      if (t) glDeleteTextures(1, &t);
    if (tam_texture) glDeleteTextures(1, &tam_texture);
  }

  GLint location(const char* name) const { return glGetUniformLocation(program, name); }
  void set(const char* name, int v) const { glProgramUniform1i(program, location(name), v); }
  void set(const char* name, bool v) const { glProgramUniform1i(program, location(name), v ? 1 : 0); }
  void set(const char* name, float v) const { glProgramUniform1f(program, location(name), v); }
  void set(const char* name, double v) const { glProgramUniform1f(program, location(name), float(v)); }
  void set(const char* name, const glm::vec2& v) const { glProgramUniform2f(program, location(name), v.x, v.y); }
  void set(const char* name, const glm::vec3& v) const { glProgramUniform3f(program, location(name), v.x, v.y, v.z); }
  void set(const char* name, const glm::mat3& m) const {
    glProgramUniformMatrix3fv(program, location(name), 1, GL_FALSE, &m[0][0]);
  }
  void set(const char* name, const glm::mat4& m) const {
    glProgramUniformMatrix4fv(program, location(name), 1, GL_FALSE, &m[0][0]);
  }

  void set_style_uniforms(const Camera& camera, const ShadeOptions& o) const;
};

void GlRenderer::Impl::set_style_uniforms(const Camera& camera, const ShadeOptions& o) const {
  set("Style", int(o.style));
  set("LightDir", glm::normalize(o.light_dir));
  set("Ambient", o.ambient);
  set("ToonLevels", std::max(o.toon.levels, 2));
  set("ToonEdgeWidth", o.toon.edge_width);
  set("ToonSpecular", o.toon.specular);
  set("ToonShininess", o.toon.shininess);
  set("ToonSpecularThreshold", o.toon.specular_threshold);
  set("ToonSpecularColor", o.toon.specular_color);
  set("GoochCool", o.gooch.cool);
  set("GoochDefaultGrey", kGoochDefaultGrey);
  set("GoochWarm", o.gooch.warm);
  set("GoochAlpha", o.gooch.alpha);
  set("GoochBeta", o.gooch.beta);
  set("GoochSpecular", o.gooch.specular);
  set("GoochShininess", o.gooch.shininess);
  // shade_image's choice of hatch space (styles.cpp resolve_hatch_space): automatic is
  // triplanar without hatch directions (GL has none: curvature hatching is CPU only), and uv
  // falls back to triplanar on a mesh without uvs.
  HatchSpace space = o.hatch.space;
  if (space == HatchSpace::automatic || space == HatchSpace::curvature) space = HatchSpace::triplanar;
  if (space == HatchSpace::uv && !has_uvs) space = HatchSpace::triplanar;
  set("HatchSpace", int(space));
  set("HatchUvRepeats", o.hatch.uv_repeats);
  set("HatchScreenTile", o.hatch.screen_tile_px);
  set("HatchTriplanarScale", float(double(o.hatch.triplanar_tiles) / std::max(bounds.radius(), 1e-30)));
  set("HatchCenter", glm::vec3(bounds.center()));
  set("WorldFromCamera", glm::mat3(glm::dmat3(camera.world_from_camera)));
  set("HatchInk", o.hatch.ink);
  set("HatchPaper", o.hatch.paper);
  set("HatchTint", o.hatch.tint);
  // The tonal art map level comes from the whole pixel's footprint scaled so strokes look
  // stroke_width_px wide (styles.cpp hatch_tones), whatever the sample count.
  set("FootprintScale", o.hatch.stroke_width_px / kTamStrokeWidthTexels);
  set("PixelTexelSize", float(std::max(o.pixelate.texel_size, 1)));
  set("PixelLit", o.pixelate.lit);
}

GlRenderer::GlRenderer(const Mesh& mesh, const Topology& topology, const ShadeOptions& shade)
    : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.triangles = mesh.triangle_count();
  r.has_uvs = mesh.has_uvs();
  r.bounds = mesh_bounds(mesh);
  r.program = link_outline_program();

  const std::vector<GlVertex> vertices = build_gl_vertices(mesh, topology, shade.crease_degrees);
  const std::vector<std::uint32_t> adjacency = build_adjacency_indices(mesh, topology);

  // Triangles grouped by look, then material (stable), so each group draws with its own
  // style uniforms and texture. Objects without a look of their own share the image-wide one.
  std::vector<bool> has_own_look;
  for (const ObjectShade& object : shade.objects) {
    if (object.object_id >= has_own_look.size()) has_own_look.resize(object.object_id + 1u, false);
    has_own_look[object.object_id] = true;
  }
  const auto look_of = [&](std::uint32_t f) {
    const std::uint32_t object = mesh.object_ids.empty() ? 0u : mesh.object_ids[f];
    return object < has_own_look.size() && has_own_look[object] ? object : kImageWideLook;
  };
  const auto material_of = [&](std::uint32_t f) { return mesh.material_ids.empty() ? 0u : mesh.material_ids[f]; };
  std::vector<std::uint32_t> order(r.triangles);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return std::pair(look_of(a), material_of(a)) < std::pair(look_of(b), material_of(b));
  });
  std::vector<std::uint32_t> indices(adjacency.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    std::copy_n(adjacency.begin() + std::ptrdiff_t(6 * std::size_t(order[i])), 6,
                indices.begin() + std::ptrdiff_t(6 * i));
    const std::uint32_t look = look_of(order[i]), m = material_of(order[i]);
    if (r.ranges.empty() || r.ranges.back().object != look || r.ranges.back().material != m)
      r.ranges.push_back({look, m, i, 0});
    ++r.ranges.back().triangle_count;
  }

  const std::vector<Image> textures = load_material_textures(mesh);
  r.material_textures.assign(mesh.materials.size(), 0);
  r.texture_tints.assign(mesh.materials.size(), glm::vec3(1.0f));
  for (std::size_t m = 0; m < mesh.materials.size(); ++m) {
    if (mesh.materials[m].has_diffuse) r.texture_tints[m] = mesh.materials[m].diffuse;
    if (m < textures.size() && textures[m].width > 0) r.material_textures[m] = upload_material_texture(textures[m]);
  }

  glCreateBuffers(1, &r.vertex_buffer);
  glNamedBufferStorage(r.vertex_buffer, GLsizeiptr(vertices.size() * sizeof(GlVertex)),
                       vertices.empty() ? nullptr : vertices.data(), 0);
  glCreateBuffers(1, &r.index_buffer);
  glNamedBufferStorage(r.index_buffer, GLsizeiptr(indices.size() * sizeof(std::uint32_t)),
                       indices.empty() ? nullptr : indices.data(), 0);
  glCreateVertexArrays(1, &r.vao);
  glVertexArrayVertexBuffer(r.vao, 0, r.vertex_buffer, 0, sizeof(GlVertex));
  glVertexArrayElementBuffer(r.vao, r.index_buffer);
  const auto attribute = [&](GLuint index, GLint size, std::size_t offset) {
    glEnableVertexArrayAttrib(r.vao, index);
    glVertexArrayAttribFormat(r.vao, index, size, GL_FLOAT, GL_FALSE, GLuint(offset));
    glVertexArrayAttribBinding(r.vao, index, 0);
  };
  attribute(0, 3, offsetof(GlVertex, position));
  attribute(1, 3, offsetof(GlVertex, normal));
  attribute(2, 2, offsetof(GlVertex, uv));
  attribute(3, 4, offsetof(GlVertex, color));

  // Texture units: 0 material texture, 1 tonal art map, 2 edge depth.
  r.set("DiffuseTexture", 0);
  r.set("Tam", 1);
  r.set("EdgeDepth", 2);
  check_gl("GL: uploading the mesh");
}

GlRenderer::~GlRenderer() = default;
GlRenderer::GlRenderer(GlRenderer&&) noexcept = default;
GlRenderer& GlRenderer::operator=(GlRenderer&&) noexcept = default;

std::size_t GlRenderer::triangle_count() const { return impl_->triangles; }
double GlRenderer::bounds_radius() const { return impl_->bounds.radius(); }

void GlRenderer::draw(const Camera& camera, const GlOptions& options, GlOutput output,
                      std::uint32_t edge_depth_texture) const {
  const Impl& r = *impl_;
  const ShadeOptions& o = options.shade;
  glViewport(0, 0, camera.width, camera.height);
  glUseProgram(r.program);

  const glm::dmat4 camera_from_world_m = camera_from_world(camera);
  r.set("ModelViewMatrix", to_float(camera_from_world_m));
  r.set("NormalMatrix", glm::mat3(glm::dmat3(camera_from_world_m)));
  r.set("ProjectionMatrix", to_float(clip_from_camera(camera)));
  r.set("ViewportSize", glm::vec2(float(camera.width), float(camera.height)));
  r.set("EdgeWidth", options.edge_width_px);
  r.set("PctExtend", options.pct_extend);
  r.set("DrawEdges", options.outlines);
  r.set("DrawBorders", options.border_quads);
  r.set("DrawTriangles", output != GlOutput::edge_depth);
  r.set("Output", output == GlOutput::shaded ? 0 : output == GlOutput::line_mask ? 1 : 2);
  r.set("LineColor", options.line_color);
  r.set("Orthographic", camera.projection == Projection::orthographic);
  r.set("NearPlane", camera.near_plane);
  r.set("FarPlane", camera.far_plane);
  r.set("EdgeDepthBias", options.edge_depth_bias > 0.0 ? options.edge_depth_bias : 0.01 * r.bounds.radius());

  if (output == GlOutput::edge_depth) {
    glDisable(GL_DEPTH_TEST);
    glBindTextureUnit(2, edge_depth_texture);
  } else {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
  }
  glDisable(GL_CULL_FACE);  // the report draws every triangle; back faces lose the depth test

  glBindVertexArray(r.vao);
  for (const MaterialRange& range : r.ranges) {
    // The range's look: the image-wide options, or an object's style, parameters and colour
    // over them (as shade_image does).
    const ObjectShade* own = nullptr;
    for (const ObjectShade& object : o.objects)
      if (range.object != kImageWideLook && object.object_id == range.object) own = &object;
    ShadeOptions look = o;
    if (own) {
      look.style = own->style;
      look.toon = own->toon;
      look.gooch = own->gooch;
      look.hatch = own->hatch;
    }
    r.set_style_uniforms(camera, look);
    r.set("HasObjectColor", own != nullptr && own->color.has_value());
    if (own && own->color) r.set("ObjectColor", *own->color);

    if (look.style == ShadeStyle::hatch && output == GlOutput::shaded) {
      if (!r.tam_texture) r.tam_texture = upload_tonal_art_map(default_tonal_art_map());
      glBindTextureUnit(1, r.tam_texture);
      r.set("TamSize", float(default_tonal_art_map().levels.front().size));
    }
    const GLuint texture = range.material < r.material_textures.size() ? r.material_textures[range.material] : 0;
    const bool textured = texture != 0 && !(look.style == ShadeStyle::hatch && !look.hatch.tint);
    r.set("HasTexture", textured);
    if (textured) {
      glBindTextureUnit(0, texture);
      r.set("TextureTint", r.texture_tints[range.material]);
    }
    glDrawElements(GL_TRIANGLES_ADJACENCY, GLsizei(6 * range.triangle_count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(6 * range.first_triangle * sizeof(std::uint32_t)));
  }
  glBindVertexArray(0);
  check_gl("GL: drawing the outlines");
}

}  // namespace lw
