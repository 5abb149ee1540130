// Mesh files into triangle lists through assimp: triangulated, node transforms baked in, identical
// vertices joined, every mesh of the file merged into one MeshData. assimp is a private dependency
// of libvtla; nothing of it shows in the public header.
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

#include "data/atomic_file.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::sim {

void update_aabb(MeshData& mesh) {
  const double inf = std::numeric_limits<double>::infinity();
  mesh.aabb_min = {inf, inf, inf};
  mesh.aabb_max = {-inf, -inf, -inf};
  for (const Vec3& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) {
      mesh.aabb_min[k] = std::min(mesh.aabb_min[k], v[k]);
      mesh.aabb_max[k] = std::max(mesh.aabb_max[k], v[k]);
    }
  if (mesh.vertices.empty()) mesh.aabb_min = mesh.aabb_max = {0, 0, 0};
}

MeshData import_mesh(const std::string& path, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) throw Error(path, "mesh scale must be a positive number");
  if (!std::ifstream(path).good()) throw Error(path, "cannot open the mesh file");
  Assimp::Importer importer;
  // Points and lines are kept (not removed) so that they can be reported instead of silently lost.
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                aiProcess_ValidateDataStructure);
  if (!scene) throw Error(path, std::string("assimp could not read the mesh: ") + importer.GetErrorString());
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) throw Error(path, "assimp read an incomplete scene (a parse error?)");
  if (scene->mNumMeshes == 0) throw Error(path, "the file has no meshes");
  MeshData out;
  out.source = path;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D& p = m->mVertices[v];
      Vec3 q{scale * p.x, scale * p.y, scale * p.z};
      if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]))
        throw Error(path, "mesh " + std::to_string(mi) + " vertex " + std::to_string(v) + " is not finite");
      out.vertices.push_back(q);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3)
        throw Error(path, "mesh " + std::to_string(mi) + " face " + std::to_string(f) + " has " +
                              std::to_string(face.mNumIndices) + " vertices after triangulation (points or lines are not a surface)");
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= m->mNumVertices)
          throw Error(path, "mesh " + std::to_string(mi) + " face " + std::to_string(f) + " indexes a vertex out of range");
        t[k] = base + static_cast<int>(face.mIndices[k]);
      }
      out.faces.push_back(t);
    }
  }
  if (out.faces.empty()) throw Error(path, "the file's meshes have no triangles");
  update_aabb(out);
  return out;
}

std::string mjcf_mesh_asset(const MeshData& mesh, const std::string& name) {
  if (mesh.faces.empty()) throw Error(mesh.source.empty() ? name : mesh.source, "mesh has no triangles");
  std::string v, f;
  char buf[96];
  for (const Vec3& p : mesh.vertices) {
    std::snprintf(buf, sizeof buf, "%s%.9g %.9g %.9g", v.empty() ? "" : " ", p[0], p[1], p[2]);
    v += buf;
  }
  for (const auto& t : mesh.faces) {
    std::snprintf(buf, sizeof buf, "%s%d %d %d", f.empty() ? "" : " ", t[0], t[1], t[2]);
    f += buf;
  }
  return "<mesh name=\"" + name + "\" vertex=\"" + v + "\" face=\"" + f + "\"/>";
}

void write_binary_stl(const MeshData& mesh, const std::string& path) {
  data::AtomicFile out(path);
  {
    std::ofstream os(out.temp_path(), std::ios::binary | std::ios::trunc);
    char header[80] = "vtla binary STL";
    os.write(header, 80);
    const uint32_t n = static_cast<uint32_t>(mesh.faces.size());
    os.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : mesh.faces) {
      const Vec3 &a = mesh.vertices.at(t[0]), &b = mesh.vertices.at(t[1]), &c = mesh.vertices.at(t[2]);
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
      float rec[12];
      for (int k = 0; k < 3; ++k) {
        rec[k] = static_cast<float>(len > 0 ? nrm[k] / len : 0.0);
        rec[3 + k] = static_cast<float>(a[k]);
        rec[6 + k] = static_cast<float>(b[k]);
        rec[9 + k] = static_cast<float>(c[k]);
      }
      os.write(reinterpret_cast<const char*>(rec), sizeof rec);
      const uint16_t attr = 0;
      os.write(reinterpret_cast<const char*>(&attr), 2);
    }
    os.flush();
    if (!os) throw Error(path, "cannot write '" + out.temp_path() + "'");
  }
  out.commit();
}

}  // namespace vtla::sim
