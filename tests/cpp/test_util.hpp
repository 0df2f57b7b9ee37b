#pragma once
// Shared test helpers: small known meshes, a scratch folder, and drake-style message checks.

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::testing {

/// Expects `statement` to throw `exception_type` whose what() matches the regular expression `pattern`.
#define BESTPICK_EXPECT_THROWS_MESSAGE(statement, exception_type, pattern) \
  do {                                                                     \
    try {                                                                  \
      statement;                                                           \
      ADD_FAILURE() << "expected " #exception_type " from " #statement;    \
    } catch (const exception_type& e) {                                    \
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern)))        \
          << "message: " << e.what() << "\ndoes not match: " << (pattern); \
    }                                                                      \
  } while (0)

/// An axis-aligned box [0, sx] × [0, sy] × [0, sz], outward oriented, 8 vertices and 12 triangles.
inline mesh::TriangleMesh MakeBox(double sx = 1, double sy = 1, double sz = 1) {
  mesh::Vertices v(8, 3);
  v << 0, 0, 0, sx, 0, 0, sx, sy, 0, 0, sy, 0, 0, 0, sz, sx, 0, sz, sx, sy, sz, 0, sy, sz;
  mesh::Faces f(12, 3);
  f << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7;
  return mesh::TriangleMesh(v, f);
}

/// The same box centred at the origin.
inline mesh::TriangleMesh CentredBox(double sx, double sy, double sz) {
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(-sx / 2, -sy / 2, -sz / 2);
  return MakeBox(sx, sy, sz).Transformed(shift);
}

/// A fresh empty folder under the system temporary folder, removed at destruction.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() / ("bestpick-" + std::string(info->test_suite_name()) + "-" +
                                                      info->name() + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string path_string() const { return path_.string(); }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(file(name), std::ios::binary) << bytes;
  }
  /// Names of the entries in the folder (to check that nothing partial was left behind).
  int num_entries() const {
    int n = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(path_)) ++n;
    return n;
  }

 private:
  std::filesystem::path path_;
};

/// A third-party mesh of tests/data/ (see its PROVENANCE.md).
inline std::string TestData(const std::string& name) {
  return std::string(BESTPICK_SOURCE_DIR) + "/tests/data/" + name;
}
inline std::string ProjectData(const std::string& name) { return std::string(BESTPICK_SOURCE_DIR) + "/data/" + name; }

}  // namespace bestpick::testing
