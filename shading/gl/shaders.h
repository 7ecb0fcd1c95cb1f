#pragma once
// GLSL 4.50 core sources of the GL path, kept as C++ raw string literals in shaders.cpp.
namespace lw {

// Camera-space position and normal for shading, clip position for the geometry shader
// (the report's section 2.2, first paragraph).
extern const char* const kOutlineVertexShader;
// The report's geometry shader: GL_TRIANGLES_ADJACENCY in; for a front-facing triangle
// (equation (1), n_z > 0) one quad per edge whose adjacent triangle is not front facing
// (emitEdgeQuad, corners A = e0 - ext, B = e0 - n - ext, C = e1 + ext, D = e1 - n + ext, the
// quad's z that of its edge), then the triangle itself, with the isEdge flag telling the
// fragment shader which is which.
extern const char* const kOutlineGeometryShader;
// isEdge fragments get the line colour; the rest are shaded in one of the CPU styles with
// the same formulas as shading/styles.cpp; or, for measurement, a 0/1 line mask.
extern const char* const kOutlineFragmentShader;

}  // namespace lw
