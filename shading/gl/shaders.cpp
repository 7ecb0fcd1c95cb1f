#include "shading/gl/shaders.h"

namespace lw {

const char* const kOutlineVertexShader = R"glsl(
#version 450 core
layout(location = 0) in vec3 VertexPosition;
layout(location = 1) in vec3 VertexNormal;
layout(location = 2) in vec2 VertexTexCoord;
layout(location = 3) in vec4 VertexColor;  // a = 0: the material has no colour (palette)

uniform mat4 ModelViewMatrix;   // camera_from_world
uniform mat3 NormalMatrix;      // its rotation (cameras are rigid)
uniform mat4 ProjectionMatrix;  // clip_from_camera

out VertexData {
  vec3 position;  // camera space
  vec3 normal;    // camera space
  vec2 uv;
  vec4 color;
  vec3 world;
} vs_out;

void main() {
  vec4 p = ModelViewMatrix * vec4(VertexPosition, 1.0);
  vs_out.position = p.xyz;
  vs_out.normal = NormalMatrix * VertexNormal;
  vs_out.uv = VertexTexCoord;
  vs_out.color = VertexColor;
  vs_out.world = VertexPosition;
  gl_Position = ProjectionMatrix * p;
}
)glsl";

const char* const kOutlineGeometryShader = R"glsl(
#version 450 core
layout(triangles_adjacency) in;
layout(triangle_strip, max_vertices = 15) out;

in VertexData {
  vec3 position;
  vec3 normal;
  vec2 uv;
  vec4 color;
  vec3 world;
} gs_in[];

out FragData {
  vec3 position;
  vec3 normal;
  vec2 uv;
  vec4 color;
  vec3 world;
  vec2 edge_pixel;   // quads: window position of the edge point this fragment extends
  float edge_depth;  // quads: window depth of that edge point
} gs_out;
flat out int GIsEdge;
flat out vec3 GFaceNormal;  // camera-space geometric normal of the triangle

uniform float EdgeWidth;   // pixels (the report's EdgeWidth, which it gives in NDC units)
uniform float PctExtend;   // fraction of the edge's length added at both ends
uniform vec2 ViewportSize;
uniform bool DrawEdges;
uniform bool DrawBorders;
uniform bool DrawTriangles;

// The report's equation (1): the z of the normal of triangle (a, b, c), here in normalized
// device coordinates; front facing when positive (counter-clockwise on screen).
bool isFrontFacing(vec3 a, vec3 b, vec3 c) {
  return ((a.x * b.y - b.x * a.y) + (b.x * c.y - c.x * b.y) + (c.x * a.y - a.x * c.y)) > 0.0;
}

vec2 windowFromNdc(vec2 ndc) { return (0.5 * ndc + 0.5) * ViewportSize; }

void emitQuadCorner(vec2 xy, float z, vec2 edge_xy, int source) {
  gs_out.position = gs_in[source].position;
  gs_out.normal = gs_in[source].normal;
  gs_out.uv = gs_in[source].uv;
  gs_out.color = gs_in[source].color;
  gs_out.world = gs_in[source].world;
  gs_out.edge_pixel = windowFromNdc(edge_xy);
  gs_out.edge_depth = 0.5 * z + 0.5;
  gl_Position = vec4(xy, z, 1.0);
  EmitVertex();
}

// The report's emitEdgeQuad: ext = PctExtend (e1 - e0); v = normalize(e1 - e0); n = v turned
// a quarter to the left, times EdgeWidth. The triangle is counter-clockwise, so +n points into
// it and the quad (e0 .. e0 - n) lies outside, over what is beyond the silhouette. v and n are
// taken in pixels, so the line is EdgeWidth pixels wide whatever the image's aspect ratio.
void emitEdgeQuad(vec3 e0, vec3 e1, int i0, int i1) {
  vec2 ext = PctExtend * (e1.xy - e0.xy);
  vec2 pixels_per_ndc = 0.5 * ViewportSize;
  vec2 v = normalize((e1.xy - e0.xy) * pixels_per_ndc);
  vec2 n = vec2(-v.y, v.x) * EdgeWidth / pixels_per_ndc;
  GIsEdge = 1;
  emitQuadCorner(e0.xy - ext, e0.z, e0.xy - ext, i0);      // A
  emitQuadCorner(e0.xy - n - ext, e0.z, e0.xy - ext, i0);  // B
  emitQuadCorner(e1.xy + ext, e1.z, e1.xy + ext, i1);      // C
  emitQuadCorner(e1.xy - n + ext, e1.z, e1.xy + ext, i1);  // D
  EndPrimitive();
}

// One edge (triangle slots i0 -> i1, adjacent slot ia): a quad when the adjacent triangle is
// not front facing. A border repeats slot i0 in slot ia (shading/gl/adjacency.h): a degenerate
// triangle with n_z = 0, so not front facing.
void edge(vec3 p[6], int i0, int ia, int i1) {
  bool border = gl_in[ia].gl_Position == gl_in[i0].gl_Position;
  if (border && !DrawBorders) return;
  if (!border && gl_in[ia].gl_Position.w <= 0.0) return;  // behind the eye: no valid facing
  if (!isFrontFacing(p[i0], p[ia], p[i1])) emitEdgeQuad(p[i0], p[i1], i0, i1);
}

void main() {
  vec3 p[6];
  for (int i = 0; i < 6; ++i) p[i] = gl_in[i].gl_Position.xyz / gl_in[i].gl_Position.w;
  vec3 a = gs_in[0].position, b = gs_in[2].position, c = gs_in[4].position;
  vec3 ng = cross(b - a, c - a);
  GFaceNormal = dot(ng, ng) > 0.0 ? normalize(ng) : vec3(0.0, 0.0, 1.0);

  // Vertices behind the eye project to nonsense; such triangles get no quads (the clipper
  // still draws their visible part below).
  bool in_front = gl_in[0].gl_Position.w > 0.0 && gl_in[2].gl_Position.w > 0.0 &&
                  gl_in[4].gl_Position.w > 0.0;
  if (DrawEdges && in_front && isFrontFacing(p[0], p[2], p[4])) {
    edge(p, 0, 1, 2);
    edge(p, 2, 3, 4);
    edge(p, 4, 5, 0);
  }

  // The original triangle, unchanged.
  if (!DrawTriangles) return;
  GIsEdge = 0;
  for (int i = 0; i < 6; i += 2) {
    gs_out.position = gs_in[i].position;
    gs_out.normal = gs_in[i].normal;
    gs_out.uv = gs_in[i].uv;
    gs_out.color = gs_in[i].color;
    gs_out.world = gs_in[i].world;
    gs_out.edge_pixel = vec2(0.0);
    gs_out.edge_depth = 0.0;
    gl_Position = gl_in[i].gl_Position;
    EmitVertex();
  }
  EndPrimitive();
}
)glsl";

const char* const kOutlineFragmentShader = R"glsl(
#version 450 core
in FragData {
  vec3 position;
  vec3 normal;
  vec2 uv;
  vec4 color;
  vec3 world;
  vec2 edge_pixel;
  float edge_depth;
} fs_in;
flat in int GIsEdge;
flat in vec3 GFaceNormal;

layout(location = 0) out vec4 FragColor;

// Output: 0 shaded image, 1 line mask (1 on quads, 0 on triangles), 2 line mask whose quads
// pass by the depth at their edge (EdgeDepth texture) instead of their own depth.
uniform int Output;
uniform vec3 LineColor;
uniform sampler2D EdgeDepth;     // Output 2: window depth of the triangles alone
uniform float EdgeDepthBias;     // Output 2: camera-space distance an edge may lie behind
uniform bool Orthographic;
uniform float NearPlane;
uniform float FarPlane;
uniform vec2 ViewportSize;

// Styles, parameters and formulas of shading/shade.h and shading/styles.cpp.
uniform int Style;  // 0 toon, 1 gooch, 2 hatch, 3 pixel, 4 flat, 5 diffuse
uniform vec3 LightDir;  // camera space, towards the light, unit
uniform float Ambient;
uniform int ToonLevels;
uniform float ToonEdgeWidth;
uniform bool ToonSpecular;
uniform float ToonShininess;
uniform float ToonSpecularThreshold;
uniform vec3 ToonSpecularColor;
uniform vec3 GoochCool;
uniform float GoochDefaultGrey;
uniform vec3 GoochWarm;
uniform float GoochAlpha;
uniform float GoochBeta;
uniform float GoochSpecular;
uniform float GoochShininess;
uniform int HatchSpace;  // 1 uv, 2 screen, 3 triplanar
uniform float HatchUvRepeats;
uniform float HatchScreenTile;
uniform float HatchTriplanarScale;  // triplanar_tiles / bounds radius
uniform vec3 HatchCenter;           // bounds centre (world)
uniform mat3 WorldFromCamera;
uniform vec3 HatchInk;
uniform vec3 HatchPaper;
uniform bool HatchTint;
uniform float FootprintScale;       // stroke_width_px / kTamStrokeWidthTexels, as the CPU shader's
uniform sampler2DArray Tam;         // the six tones, mip-mapped
uniform float TamSize;              // finest level, texels
uniform bool HasTexture;            // the material's diffuse texture
uniform sampler2D DiffuseTexture;
uniform vec3 TextureTint;           // the material's diffuse colour, or 1 without one
uniform bool HasObjectColor;        // a scene's per-object colour: replaces material and texture
uniform vec3 ObjectColor;
uniform float PixelTexelSize;
uniform bool PixelLit;

float linearDepth(float window_depth) {
  float z = 2.0 * window_depth - 1.0;
  if (Orthographic) return NearPlane + 0.5 * (z + 1.0) * (FarPlane - NearPlane);
  return 2.0 * FarPlane * NearPlane / ((FarPlane + NearPlane) - z * (FarPlane - NearPlane));
}

float lit(float intensity) { return Ambient + (1.0 - Ambient) * intensity; }

float toonBand(float intensity) {
  float n = float(max(ToonLevels, 2));
  float t = clamp(intensity, 0.0, 1.0) * n;
  float index = min(floor(t), n - 1.0);
  float half_width = 0.5 * ToonEdgeWidth * n;
  if (half_width > 0.0) {
    float boundary = clamp(round(t), 1.0, n - 1.0);
    if (abs(t - boundary) < half_width)
      index = (boundary - 1.0) + smoothstep(boundary - half_width, boundary + half_width, t);
  }
  return index / (n - 1.0);
}

vec3 toonColor(vec3 kd, vec3 n, vec3 l, vec3 v) {
  float intensity = max(0.0, dot(n, l));
  vec3 color = kd * lit(toonBand(intensity));
  if (ToonSpecular && intensity > 0.0) {
    vec3 h = normalize(l + v);
    float s = pow(max(0.0, dot(n, h)), ToonShininess);
    float half_width = 0.5 * ToonEdgeWidth;
    float w = half_width > 0.0
        ? smoothstep(ToonSpecularThreshold - half_width, ToonSpecularThreshold + half_width, s)
        : (s > ToonSpecularThreshold ? 1.0 : 0.0);
    color = mix(color, ToonSpecularColor, w);
  }
  return color;
}

vec3 goochColor(vec3 kd, vec3 n, vec3 l, vec3 v) {
  vec3 cool = GoochCool + GoochAlpha * kd;
  vec3 warm = GoochWarm + GoochBeta * kd;
  float ln = dot(l, n);
  vec3 color = 0.5 * (1.0 + ln) * warm + 0.5 * (1.0 - ln) * cool;
  if (GoochSpecular > 0.0 && ln > 0.0) {
    vec3 h = normalize(l + v);
    color += vec3(GoochSpecular * pow(max(0.0, dot(n, h)), GoochShininess));
  }
  return color;
}

// sample_tam_footprint: up to 8 trilinear probes along the longer axis of the footprint,
// level from the longer axis over the probe count.
void tamFootprint(vec2 uv, vec2 dx, vec2 dy, out float h[6]) {
  for (int i = 0; i < 6; ++i) h[i] = 0.0;
  float lx = length(dx) * TamSize, ly = length(dy) * TamSize;
  vec2 major_axis = lx >= ly ? dx : dy;
  float major = max(lx, ly);
  float minor = max(min(lx, ly), major / 8.0);
  int probes = major > 0.0 ? clamp(int(ceil(major / max(minor, 1e-12))), 1, 8) : 1;
  float lod = log2(max(major / float(probes), 1e-6));
  for (int k = 0; k < probes; ++k) {
    float offset = probes == 1 ? 0.0 : (float(k) + 0.5) / float(probes) - 0.5;
    for (int i = 0; i < 6; ++i) h[i] += textureLod(Tam, vec3(uv + offset * major_axis, float(i)), lod).r;
  }
  for (int i = 0; i < 6; ++i) h[i] /= float(probes);
}

float hatchBlend(float intensity, float h[6]) {
  float shades = 1.0 / 6.0;
  intensity = clamp(intensity, 0.0, 1.0);
  // The report's if-chain, f(intensity, i, shades) = 6 (intensity - i shades).
  if (intensity <= shades) return mix(h[5], h[4], 6.0 * (intensity - 0.0 * shades));
  if (intensity <= 2.0 * shades) return mix(h[4], h[3], 6.0 * (intensity - 1.0 * shades));
  if (intensity <= 3.0 * shades) return mix(h[3], h[2], 6.0 * (intensity - 2.0 * shades));
  if (intensity <= 4.0 * shades) return mix(h[2], h[1], 6.0 * (intensity - 3.0 * shades));
  if (intensity <= 5.0 * shades) return mix(h[1], h[0], 6.0 * (intensity - 4.0 * shades));
  return mix(h[0], 1.0, 6.0 * (intensity - 5.0 * shades));
}

// Where the hatch tiles sit, and their change per output pixel (image x and y, so y down).
struct HatchFrame {
  vec2 pixel;
  vec3 q, qdx, qdy;
  vec2 uv, uvdx, uvdy;
};

HatchFrame hatchFrame() {
  HatchFrame f;
  float k = FootprintScale;
  f.pixel = vec2(gl_FragCoord.x, ViewportSize.y - gl_FragCoord.y);
  f.q = (fs_in.world - HatchCenter) * HatchTriplanarScale;
  f.qdx = dFdx(f.q) * k;
  f.qdy = -dFdy(f.q) * k;
  f.uv = fs_in.uv * HatchUvRepeats;
  f.uvdx = dFdx(f.uv) * k;
  f.uvdy = -dFdy(f.uv) * k;
  return f;
}

void hatchTones(HatchFrame f, vec3 n, out float h[6]) {
  if (HatchSpace == 2) {
    float inv = 1.0 / HatchScreenTile;
    float k = FootprintScale;
    tamFootprint(f.pixel * inv, vec2(k * inv, 0.0), vec2(0.0, k * inv), h);
  } else if (HatchSpace == 3) {
    vec3 nw = abs(WorldFromCamera * n);
    vec3 w = nw * nw * nw * nw;  // sharp blend: mostly one projection, short transitions
    w /= (w.x + w.y + w.z);
    float sum[6] = float[6](0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    float t[6];
    float total = 0.0;
    // Each projection keeps "up" (world +Y, or +Z seen from above) vertical in the tile.
    if (w.x >= 0.01) {
      tamFootprint(f.q.zy, f.qdx.zy, f.qdy.zy, t);
      for (int i = 0; i < 6; ++i) sum[i] += w.x * t[i];
      total += w.x;
    }
    if (w.y >= 0.01) {
      tamFootprint(f.q.xz, f.qdx.xz, f.qdy.xz, t);
      for (int i = 0; i < 6; ++i) sum[i] += w.y * t[i];
      total += w.y;
    }
    if (w.z >= 0.01) {
      tamFootprint(f.q.xy, f.qdx.xy, f.qdy.xy, t);
      for (int i = 0; i < 6; ++i) sum[i] += w.z * t[i];
      total += w.z;
    }
    for (int i = 0; i < 6; ++i) h[i] = sum[i] / total;
  } else {
    tamFootprint(f.uv, f.uvdx, f.uvdy, h);
  }
}

vec3 baseColor() {
  if (HasObjectColor) return ObjectColor;
  vec3 kd = fs_in.color.rgb;
  // As the CPU shader: Gooch shades a neutral grey where the material has no colour.
  if (Style == 1 && fs_in.color.a == 0.0) kd = vec3(GoochDefaultGrey);
  if (HasTexture) {
    vec4 t;
    if (Style == 3) {
      // The report's pixelation, equation (8) on texel coordinates, then that block's texel.
      vec2 size = vec2(textureSize(DiffuseTexture, 0));
      vec2 snapped = floor(fs_in.uv * size / PixelTexelSize) * PixelTexelSize / size;
      t = texelFetch(DiffuseTexture, ivec2(mod(floor((snapped + 0.5 / size) * size), size)), 0);
    } else {
      t = texture(DiffuseTexture, fs_in.uv);
    }
    vec3 straight = t.a > 0.0 ? t.rgb / t.a : vec3(0.0);
    kd = TextureTint * straight;
  }
  return kd;
}

void main() {
  // Derivatives before any branch that differs between neighbouring fragments.
  HatchFrame frame = hatchFrame();
  if (Output == 1) {
    FragColor = vec4(GIsEdge == 1 ? 1.0 : 0.0, 0.0, 0.0, 1.0);
    return;
  }
  if (Output == 2) {
    // The report's suggested fix for its section 2.3: decide a quad's visibility by the depth
    // at its edge (the most distant of the 3x3 pixels around it, so the front triangle beside
    // the edge counts) instead of by the depth of each of its fragments.
    ivec2 centre = ivec2(floor(fs_in.edge_pixel));
    ivec2 size = textureSize(EdgeDepth, 0);
    float scene = 0.0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        scene = max(scene, texelFetch(EdgeDepth, clamp(centre + ivec2(dx, dy), ivec2(0), size - 1), 0).r);
    if (scene < 1.0 && linearDepth(fs_in.edge_depth) > linearDepth(scene) + EdgeDepthBias) discard;
    FragColor = vec4(1.0, 0.0, 0.0, 1.0);
    return;
  }
  if (GIsEdge == 1) {
    FragColor = vec4(LineColor, 1.0);
    return;
  }

  // The CPU shader's normal conventions (shading/gbuffer.cpp trace_sample): the shading
  // normal follows the geometric side, and back faces are shaded as their visible side.
  vec3 ray = Orthographic ? vec3(0.0, 0.0, -1.0) : normalize(fs_in.position);
  vec3 ng = GFaceNormal;
  vec3 n = normalize(fs_in.normal);
  if (!(dot(n, n) > 0.0)) n = ng;
  if (dot(n, ng) < 0.0) n = -n;
  if (dot(ng, ray) > 0.0) n = -n;
  vec3 v = -ray;
  vec3 l = LightDir;

  vec3 color;
  if (Style == 0) {
    color = toonColor(baseColor(), n, l, v);
  } else if (Style == 1) {
    color = clamp(goochColor(baseColor(), n, l, v), 0.0, 1.0);
  } else if (Style == 2) {
    float h[6];
    hatchTones(frame, n, h);
    float paper = hatchBlend(lit(max(0.0, dot(n, l))), h);
    vec3 paper_color = HatchTint ? HatchPaper * baseColor() : HatchPaper;
    color = mix(HatchInk, paper_color, paper);
  } else if (Style == 3) {
    color = PixelLit ? baseColor() * lit(max(0.0, dot(n, l))) : baseColor();
  } else if (Style == 4) {
    color = baseColor();
  } else {
    color = baseColor() * lit(max(0.0, dot(n, l)));
  }
  FragColor = vec4(color, 1.0);
}
)glsl";

}  // namespace lw
