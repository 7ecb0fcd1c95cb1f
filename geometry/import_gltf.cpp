// glTF 2.0 (.gltf with external or embedded buffers, .glb) through assimp: triangulation and
// structure validation only, no other post-processing. Node transforms are applied, each
// node with meshes becomes an object, and materials keep their base colour.
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <vector>

#include "geometry/import_detail.h"

namespace lw::import_detail {

namespace {

glm::dmat4 to_glm(const aiMatrix4x4& m) {
  // assimp stores rows (a1..a4 is the first row); glm stores columns.
  return glm::dmat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4);
}

struct Instance {
  const aiNode* node;
  glm::dmat4 world_from_node;
};

// Every node with meshes, with its accumulated transform, in depth-first order (a stack, not
// recursion, so deep hierarchies cannot overflow the call stack).
std::vector<Instance> mesh_instances(const aiScene& scene) {
  std::vector<Instance> instances, stack{{scene.mRootNode, glm::dmat4(1.0)}};
  while (!stack.empty()) {
    const Instance top = stack.back();
    stack.pop_back();
    const glm::dmat4 world = top.world_from_node * to_glm(top.node->mTransformation);
    if (top.node->mNumMeshes > 0) instances.push_back({top.node, world});
    for (unsigned i = top.node->mNumChildren; i-- > 0;)
      if (top.node->mChildren[i]) stack.push_back({top.node->mChildren[i], world});
  }
  return instances;
}

Material convert_material(const aiMaterial& m, const std::filesystem::path& folder, std::size_t index) {
  Material out;
  aiString name;
  out.name = m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0 ? std::string(name.C_Str())
                                                                          : "material" + std::to_string(index);
  aiColor4D base;
  aiColor3D diffuse;
  if (m.Get(AI_MATKEY_BASE_COLOR, base) == AI_SUCCESS) {
    out.diffuse = {base.r, base.g, base.b};
    out.has_diffuse = true;
  } else if (m.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
    out.diffuse = {diffuse.r, diffuse.g, diffuse.b};
    out.has_diffuse = true;
  }
  aiString texture;
  if (m.GetTexture(aiTextureType_BASE_COLOR, 0, &texture) == AI_SUCCESS ||
      m.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
    const std::string file = texture.C_Str();
    // "*N" names a texture embedded in the file; the Material has no slot for pixels.
    if (!file.empty() && file[0] != '*' && file.rfind("data:", 0) != 0) {
      const std::filesystem::path p(file);
      out.diffuse_texture = (p.is_absolute() ? p : folder / p).lexically_normal();
    }
  }
  return out;
}

}  // namespace

Mesh read_gltf(const std::filesystem::path& path, const ImportOptions& options) {
  std::vector<FileCamera> cameras = check_gltf_document(path, options);
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_ValidateDataStructure);
  } catch (const std::exception& e) {
    fail(path, std::string("cannot read glTF: ") + e.what());
  }
  if (!scene || !scene->mRootNode) fail(path, std::string("cannot read glTF: ") + importer.GetErrorString());

  const std::vector<Instance> instances = mesh_instances(*scene);
  std::uint64_t triangles = 0;
  bool normals = false, uvs = false;
  for (const Instance& instance : instances)
    for (unsigned i = 0; i < instance.node->mNumMeshes; ++i) {
      const unsigned index = instance.node->mMeshes[i];
      if (index >= scene->mNumMeshes) fail(path, "node refers to a missing mesh");
      const aiMesh& m = *scene->mMeshes[index];
      for (unsigned f = 0; f < m.mNumFaces; ++f) triangles += m.mFaces[f].mNumIndices == 3 ? 1 : 0;
      normals = normals || m.HasNormals();
      uvs = uvs || m.HasTextureCoords(0);
    }
  check_triangle_limit(path, triangles, options);
  if (triangles == 0) fail(path, "no triangles");

  Mesh mesh;
  const std::filesystem::path folder = path.parent_path();
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) mesh.materials.push_back(convert_material(*scene->mMaterials[i], folder, i));
  mesh.triangles.reserve(std::size_t(triangles));
  if (normals) mesh.corner_normals.reserve(3 * std::size_t(triangles));
  if (uvs) mesh.corner_uvs.reserve(3 * std::size_t(triangles));
  for (const Instance& instance : instances) {
    const auto object = std::uint32_t(mesh.object_names.size());
    std::string name = instance.node->mName.C_Str();
    if (name.empty()) name = scene->mMeshes[instance.node->mMeshes[0]]->mName.C_Str();
    mesh.object_names.push_back(name.empty() ? "node" + std::to_string(object) : name);
    const glm::dmat4& world = instance.world_from_node;
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(world)));
    const bool mirrored = glm::determinant(glm::dmat3(world)) < 0.0;  // keep fronts in front
    for (unsigned i = 0; i < instance.node->mNumMeshes; ++i) {
      const aiMesh& m = *scene->mMeshes[instance.node->mMeshes[i]];
      const auto first = std::uint32_t(mesh.positions.size());
      for (unsigned v = 0; v < m.mNumVertices; ++v) {
        const aiVector3D& p = m.mVertices[v];
        mesh.positions.emplace_back(world * glm::dvec4(p.x, p.y, p.z, 1.0));
      }
      const std::uint32_t material =
          m.mMaterialIndex < mesh.materials.size() ? m.mMaterialIndex : 0;
      for (unsigned f = 0; f < m.mNumFaces; ++f) {
        const aiFace& face = m.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines
        unsigned c[3] = {face.mIndices[0], face.mIndices[1], face.mIndices[2]};
        if (mirrored) std::swap(c[1], c[2]);
        for (unsigned k : c)
          if (k >= m.mNumVertices) fail(path, "face index out of range in mesh " + std::string(m.mName.C_Str()));
        mesh.triangles.push_back({first + c[0], first + c[1], first + c[2]});
        mesh.object_ids.push_back(object);
        mesh.material_ids.push_back(material);
        for (unsigned k : c) {
          if (normals) {
            const glm::dvec3 n = m.HasNormals() ? normal_matrix * glm::dvec3(m.mNormals[k].x, m.mNormals[k].y, m.mNormals[k].z)
                                                : glm::dvec3(0.0);
            mesh.corner_normals.emplace_back(n);  // zero: repaired with the face normal later
          }
          if (uvs)
            mesh.corner_uvs.push_back(m.HasTextureCoords(0) ? glm::vec2(m.mTextureCoords[0][k].x, m.mTextureCoords[0][k].y)
                                                            : glm::vec2(0.0f));
        }
      }
    }
  }
  for (const glm::vec3& p : mesh.positions)
    if (!all_finite(p)) fail(path, "non-finite vertex coordinate");
  mesh.cameras = std::move(cameras);
  for (const glm::vec3& n : mesh.corner_normals)
    if (!all_finite(n)) fail(path, "non-finite normal");
  return mesh;
}

}  // namespace lw::import_detail
