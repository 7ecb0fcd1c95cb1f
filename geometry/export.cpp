#include "geometry/export.h"

#include <cctype>
#include <charconv>
#include <cstring>
#include <string>

#include "geometry/atomic_file.h"
#include "geometry/error.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

// Shortest text that reads back as the same float: the mesh stores floats.
void append_number(std::string& out, float v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, ec == std::errc() ? end : buffer);
}

void append_index(std::string& out, std::uint64_t v) {
  char buffer[24];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, ec == std::errc() ? end : buffer);
}

bool has_named_materials(const Mesh& mesh) {
  for (const Material& m : mesh.materials)
    if (m.has_diffuse || !m.diffuse_texture.empty()) return true;
  return false;
}

std::string mtl_text(const Mesh& mesh) {
  std::string out = "# written by linework\n";
  for (const Material& m : mesh.materials) {
    out += "newmtl " + m.name + "\nKd ";
    append_number(out, m.diffuse.r);
    out += ' ';
    append_number(out, m.diffuse.g);
    out += ' ';
    append_number(out, m.diffuse.b);
    out += '\n';
    if (!m.diffuse_texture.empty()) out += "map_Kd " + m.diffuse_texture.filename().string() + "\n";
  }
  return out;
}

}  // namespace

void write_obj(const fs::path& path, const Mesh& mesh) {
  std::string out;
  out.reserve(mesh.positions.size() * 40 + mesh.triangles.size() * 40);
  out += "# written by linework\n";
  const bool materials = has_named_materials(mesh);
  if (materials) {
    fs::path mtl = path;
    mtl.replace_extension(".mtl");
    write_text_atomically(mtl, mtl_text(mesh));
    out += "mtllib " + mtl.filename().string() + "\n";
  }
  for (const glm::vec3& p : mesh.positions) {
    out += "v ";
    append_number(out, p.x);
    out += ' ';
    append_number(out, p.y);
    out += ' ';
    append_number(out, p.z);
    out += '\n';
  }
  for (const glm::vec2& t : mesh.corner_uvs) {
    out += "vt ";
    append_number(out, t.x);
    out += ' ';
    append_number(out, t.y);
    out += '\n';
  }
  for (const glm::vec3& n : mesh.corner_normals) {
    out += "vn ";
    append_number(out, n.x);
    out += ' ';
    append_number(out, n.y);
    out += ' ';
    append_number(out, n.z);
    out += '\n';
  }
  std::uint32_t object = ~0u, material = ~0u;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const std::uint32_t o = f < mesh.object_ids.size() ? mesh.object_ids[f] : 0;
    const std::uint32_t m = f < mesh.material_ids.size() ? mesh.material_ids[f] : 0;
    if (o != object && o < mesh.object_names.size()) out += "g " + mesh.object_names[o] + "\n";
    if (materials && m != material && m < mesh.materials.size()) out += "usemtl " + mesh.materials[m].name + "\n";
    object = o;
    material = m;
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_index(out, std::uint64_t(mesh.triangles[f][k]) + 1);
      const std::uint64_t corner = 3 * f + std::size_t(k) + 1;
      if (mesh.has_uvs() || mesh.has_normals()) {
        out += '/';
        if (mesh.has_uvs()) append_index(out, corner);
        if (mesh.has_normals()) {
          out += '/';
          append_index(out, corner);
        }
      }
    }
    out += '\n';
  }
  write_text_atomically(path, out);
}

void write_ply(const fs::path& path, const Mesh& mesh) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by linework\nelement vertex " +
                    std::to_string(mesh.positions.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(mesh.triangles.size()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  const std::size_t header = out.size();
  out.resize(header + mesh.positions.size() * 12 + mesh.triangles.size() * 13);
  char* p = out.data() + header;
  for (const glm::vec3& v : mesh.positions) {
    std::memcpy(p, &v, 12);  // x86 and ARM are little-endian, as the header says
    p += 12;
  }
  for (const glm::uvec3& t : mesh.triangles) {
    *p++ = 3;
    std::memcpy(p, &t, 12);
    p += 12;
  }
  write_text_atomically(path, out);
}

void write_mesh(const fs::path& path, const Mesh& mesh) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".obj")
    write_obj(path, mesh);
  else if (ext == ".ply")
    write_ply(path, mesh);
  else
    throw InputError(path.string() + ": can write .obj or .ply meshes, not '" + ext + "'");
}

}  // namespace lw
