#include "bestpick/mesh/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/core/progress.hpp"
#include "bestpick/core/units.hpp"
#include "mesh/assimp_import_internal.hpp"
#include "mesh/mesh_readers_internal.hpp"

namespace bestpick::mesh {

namespace fs = std::filesystem;

namespace {

std::string Lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options) {
  if (!std::isfinite(options.scale) || options.scale <= 0)
    throw InputError(path + ": scale must be finite and > 0, got " + std::to_string(options.scale));
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": not a regular file");
  if (fs::file_size(path, ec) == 0) throw InputError(path + ": file is empty, expected a mesh");

  const auto size = static_cast<std::int64_t>(fs::file_size(path, ec));
  if (ec || size > internal::kMaxMeshFileBytes)
    throw InputError(path + ": the file is larger than the limit of a mesh file, 4 GiB");

  ProgressReporter progress("load " + fs::path(path).filename().string(), 3);
  std::vector<double> vertices;
  std::vector<std::int32_t> faces;
  const std::string extension = Lowercase(fs::path(path).extension().string());
  if (internal::ReadsExtension(extension)) {
    // Our own strict readers: a truncated or corrupt file is refused, it cannot crash or hang the process.
    internal::RawMesh raw = internal::ReadMeshBytes(ReadFile(path), extension, path);
    for (double& c : raw.vertices) c *= options.scale;
    vertices = std::move(raw.vertices);
    faces = std::move(raw.triangles);
  } else {
    // Other formats through assimp, isolated in a child process (assimp_import_internal.hpp).
    internal::RawMesh raw = internal::ImportWithAssimp(path);
    for (double& c : raw.vertices) c *= options.scale;
    vertices = std::move(raw.vertices);
    faces = std::move(raw.triangles);
  }
  progress.Advance();
  if (faces.empty()) throw InputError(path + ": the file holds no triangles, expected a triangle mesh");

  Vertices v = Eigen::Map<const Vertices>(vertices.data(), static_cast<Eigen::Index>(vertices.size() / 3), 3);
  Faces f = Eigen::Map<const Faces>(faces.data(), static_cast<Eigen::Index>(faces.size() / 3), 3);
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    if (!v.row(i).allFinite())
      throw InputError(path + ": vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or infinity)");
  }
  TriangleMesh mesh(std::move(v), std::move(f));
  progress.Advance();
  return options.weld ? WeldVertices(mesh) : mesh;
}

TriangleMesh LoadMesh(const std::string& path, const std::string& unit, bool weld) {
  double scale = 0;
  try {
    scale = UnitScale(unit);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  MeshLoadOptions options;
  options.scale = scale;
  options.weld = weld;
  return LoadMesh(path, options);
}

namespace {

template <typename T>
void AppendBinary(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // little-endian host (x86-64, aarch64)
  out.append(bytes, sizeof(T));
}

std::string EncodePly(const TriangleMesh& mesh) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment bestpick\n";
  out += "element vertex " + std::to_string(mesh.num_vertices()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  out += "element face " + std::to_string(mesh.num_faces()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < mesh.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) AppendBinary(out, mesh.vertices()(i, k));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    AppendBinary(out, static_cast<std::uint8_t>(3));
    for (int c = 0; c < 3; ++c) AppendBinary(out, static_cast<std::int32_t>(mesh.faces()(f, c)));
  }
  return out;
}

std::string EncodeStl(const TriangleMesh& mesh) {
  std::string out(80, ' ');
  const char header[] = "binary STL written by bestpick";
  std::memcpy(out.data(), header, sizeof(header) - 1);
  AppendBinary(out, static_cast<std::uint32_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d n = mesh.face_normal(f);
    for (int k = 0; k < 3; ++k) AppendBinary(out, static_cast<float>(n[k]));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) AppendBinary(out, static_cast<float>(mesh.vertices()(mesh.faces()(f, c), k)));
    AppendBinary(out, static_cast<std::uint16_t>(0));
  }
  return out;
}

std::string EncodeObj(const TriangleMesh& mesh) {
  std::string out = "# written by bestpick\n";
  char line[128];
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    std::snprintf(line, sizeof(line), "v %.17g %.17g %.17g\n", mesh.vertices()(i, 0), mesh.vertices()(i, 1),
                  mesh.vertices()(i, 2));
    out += line;
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    std::snprintf(line, sizeof(line), "f %d %d %d\n", mesh.faces()(f, 0) + 1, mesh.faces()(f, 1) + 1,
                  mesh.faces()(f, 2) + 1);
    out += line;
  }
  return out;
}

}  // namespace

void SaveMesh(const TriangleMesh& mesh, const std::string& path) {
  const std::string extension = Lowercase(fs::path(path).extension().string());
  std::string bytes;
  if (extension == ".ply") {
    bytes = EncodePly(mesh);
  } else if (extension == ".stl") {
    bytes = EncodeStl(mesh);
  } else if (extension == ".obj") {
    bytes = EncodeObj(mesh);
  } else {
    throw InputError(path + ": cannot save a mesh as '" + extension + "', expected .ply, .stl or .obj");
  }
  WriteFileAtomic(path, bytes);
}

}  // namespace bestpick::mesh
