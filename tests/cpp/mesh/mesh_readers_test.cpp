// The strict mesh readers: a truncated, bit-flipped or mis-counted file is refused with
// a reason, never a crash or a hang; every valid form loads as before.
#include "mesh/mesh_readers_internal.hpp"

#include <algorithm>
#include <cstring>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "test_util.hpp"

namespace bestpick::mesh::internal {
namespace {

// Reads the bytes; true when they give a mesh, false on an InputError (anything else fails the test).
bool Reads(const std::string& bytes, const std::string& extension) {
  try {
    const RawMesh raw = ReadMeshBytes(bytes, extension, "x" + extension);
    for (const std::int32_t i : raw.triangles) EXPECT_LT(i, static_cast<std::int32_t>(raw.vertices.size() / 3));
    return true;
  } catch (const InputError&) {
    return false;
  }
}

std::string DemoPly() { return ReadFile(testing::ProjectData("conrod/conrod.ply")); }

TEST(MeshReaders, TheDemoPartLoadsAsBefore) {
  // The shipped con-rod is written by SaveMesh (binary PLY, float64 of float32 values): it reads back exactly.
  const TriangleMesh conrod = MakeConrod(ConrodParams::Demo());  // the filleted part
  const RawMesh raw = ReadMeshBytes(DemoPly(), ".ply", "conrod.ply");
  ASSERT_EQ(raw.vertices.size(), 3u * conrod.num_vertices());
  ASSERT_EQ(raw.triangles.size(), 3u * conrod.num_faces());
  EXPECT_EQ(std::memcmp(raw.vertices.data(), conrod.vertices().data(), raw.vertices.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(raw.triangles.data(), conrod.faces().data(), raw.triangles.size() * 4), 0);
}

// Truncated anywhere (every byte of the header, about 1300 cuts spread over the body: every 37th byte of the sharp
// part's 47 kB, every ~950th of the filleted part's 1.2 MB): refused, never a crash or a hang.
TEST(MeshReaders, TruncatedPlyIsRefusedEverywhere) {
  const std::string ply = DemoPly();
  const std::size_t header = ply.find("end_header") + 11;
  const std::size_t stride = std::max<std::size_t>(37, (ply.size() - header) / 1300) | 1;
  int refused = 0;
  for (std::size_t cut = 0; cut < ply.size(); cut += cut < header + 16 ? 1 : stride) {
    EXPECT_FALSE(Reads(ply.substr(0, cut), ".ply")) << cut;
    ++refused;
  }
  EXPECT_GT(refused, 1000);
  EXPECT_TRUE(Reads(ply, ".ply"));
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadMeshBytes(ply.substr(0, 100), ".ply", "cut.ply"), InputError,
                                 "^cut.ply: not a readable mesh \\(the PLY header has no end_header line");
  BESTPICK_EXPECT_THROWS_MESSAGE(
      ReadMeshBytes(ply.substr(0, ply.size() - 5), ".ply", "cut.ply"), InputError,
      "cut.ply: not a readable mesh \\(the file ends in element 'face' entry 49731 of 49732");
}

// Bit flips in the header and the faces (a fixed seed): every outcome is a mesh or an InputError.
TEST(MeshReaders, BitFlipsNeverCrash) {
  const std::string ply = DemoPly();
  const std::size_t header = ply.find("end_header") + 11;
  std::mt19937 random(12);
  int loaded = 0, refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string bytes = ply;
    const bool in_header = trial % 2 == 0;
    const std::size_t at = in_header ? random() % header : header + random() % (ply.size() - header);
    bytes[at] = static_cast<char>(bytes[at] ^ (1 << (random() % 8)));
    (Reads(bytes, ".ply") ? loaded : refused)++;
  }
  EXPECT_GT(refused, 100);  // an index out of range, a broken keyword, a count too large
  EXPECT_GT(loaded, 100);   // a flipped coordinate bit is still a mesh
}

// Counts that do not fit the file are refused at once, before anything is allocated.
TEST(MeshReaders, CountsThatDoNotFitAreRefusedBeforeAllocating) {
  const std::string ply = DemoPly();
  for (const char* count : {"element vertex 1000000000", "element face 1000000000", "element vertex 4294967295"}) {
    std::string bytes = ply;
    const std::string key = std::string(count).substr(0, std::string(count).rfind(' '));
    const std::size_t at = bytes.find(key);
    ASSERT_NE(at, std::string::npos);
    bytes.replace(at, bytes.find('\n', at) - at, count);
    BESTPICK_EXPECT_THROWS_MESSAGE(ReadMeshBytes(bytes, ".ply", "big.ply"), InputError,
                                   "declares [0-9]+ entries, more than the [0-9]+ bytes left can hold");
  }
  // A binary STL whose count needs more bytes than it has.
  std::string stl(84, '\0');
  const std::uint32_t n = 1000000000;
  std::memcpy(&stl[80], &n, 4);
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadMeshBytes(stl, ".stl", "big.stl"), InputError,
                                 "a binary STL of 1000000000 triangles needs 50000000084 bytes, the file has 84");
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadMeshBytes("OFF\n1000000000 1000000000 0\n", ".off", "big.off"), InputError,
                                 "more than 50000000 vertices, the limit of a mesh \\(50 million\\)");
}

TEST(MeshReaders, EveryPlyFlavour) {
  const std::string square_ascii =
      "ply\nformat ascii 1.0\ncomment a unit square as a quad\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nelement face 1\nproperty list uchar int "
      "vertex_indices\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
      "0 0 0 255\n1 0 0 255\n1 1 0 255\n0 1 0 255\n4 0 1 2 3\n0 1\n";
  const RawMesh ascii = ReadMeshBytes(square_ascii, ".ply", "square.ply");
  EXPECT_EQ(ascii.vertices.size(), 12u);
  EXPECT_EQ(ascii.triangles, (std::vector<std::int32_t>{0, 1, 2, 0, 2, 3}));  // the quad as a fan
  // The same as big-endian binary, with a double and a short.
  std::string big =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property short z\nelement face 1\nproperty list uchar uint vertex_index\nend_header\n";
  const auto put = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const char*>(p);
    for (std::size_t i = 0; i < n; ++i) big.push_back(b[n - 1 - i]);  // host is little-endian
  };
  const double xy[3][2] = {{0, 0}, {2, 0}, {0, 3}};
  for (const auto& v : xy) {
    put(&v[0], 8);
    put(&v[1], 8);
    const std::int16_t z = 5;
    put(&z, 2);
  }
  big.push_back(3);
  for (std::uint32_t i = 0; i < 3; ++i) put(&i, 4);
  const RawMesh binary = ReadMeshBytes(big, ".ply", "big.ply");
  EXPECT_EQ(binary.vertices, (std::vector<double>{0, 0, 5, 2, 0, 5, 0, 3, 5}));
  EXPECT_EQ(binary.triangles, (std::vector<std::int32_t>{0, 1, 2}));
  // Faces before the vertices, a face index out of range, a header without format, a float list count.
  BESTPICK_EXPECT_THROWS_MESSAGE(
      ReadMeshBytes("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 3\n"
                    "property float x\nproperty float y\nproperty float z\nend_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n",
                    ".ply", "f.ply"),
      InputError, "refers to vertex 0, but there are 0");
  std::string wrong = square_ascii;
  wrong.replace(wrong.find("4 0 1 2 3"), 9, "4 0 1 2 7");
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadMeshBytes(wrong, ".ply", "w.ply"), InputError,
                                 "element 'face' entry 0 of 1 refers to vertex 7, but there are 4");
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadMeshBytes("ply\nelement vertex 0\nend_header\n", ".ply", "n.ply"), InputError,
                                 "no format line");
}

TEST(MeshReaders, StlObjAndOff) {
  // ASCII STL (two solids), binary STL with trailing bytes.
  const std::string ascii =
      "solid a\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n"
      "endsolid a\nsolid b\nendsolid b\n";
  const RawMesh stl = ReadMeshBytes(ascii, ".stl", "a.stl");
  EXPECT_EQ(stl.triangles.size(), 3u);
  std::string broken = ascii;
  broken.replace(broken.find("vertex 1 0 0"), 12, "vertex 1,5 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadMeshBytes(broken, ".stl", "b.stl"), InputError,
                                 "line 5: vertex x: expected a number, got '1,5'");
  // OBJ: v/vt/vn references, negative indices, a polygon, and a vertex written "1,5" (the campaign's hang).
  // (-1 is the last vertex defined so far; 4 is defined after the face.)
  const std::string obj = "# a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2//1 -1 4\nv 0 1 0\n";
  const RawMesh quad = ReadMeshBytes(obj, ".obj", "q.obj");
  EXPECT_EQ(quad.triangles, (std::vector<std::int32_t>{0, 1, 2, 0, 2, 3}));
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadMeshBytes("v 0 0 0\nv 1,5 0 0\nv 0 1 0\nf 1 2 3\n", ".obj", "c.obj"), InputError,
                                 "line 2: x: expected a number, got '1,5'");
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadMeshBytes("v 0 0 0\nf 1 2 3\n", ".obj", "r.obj"), InputError,
                                 "the face of line 2 refers to vertex 1, but there are 1");
  // OFF with a comment and a quad; truncated.
  const std::string off = "OFF\n# a square\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  EXPECT_EQ(ReadMeshBytes(off, ".off", "s.off").triangles.size(), 6u);
  EXPECT_FALSE(Reads(off.substr(0, off.size() - 4), ".off"));
  // Every truncation of each is refused or loads, never crashes.
  for (const auto& [bytes, extension] :
       {std::pair<std::string, std::string>{ascii, ".stl"}, {obj, ".obj"}, {off, ".off"}})
    for (std::size_t cut = 0; cut <= bytes.size(); ++cut) Reads(bytes.substr(0, cut), extension);
}

// Through LoadMesh: files, the unit, and the size limit's message.
TEST(MeshReaders, LoadMeshUsesThemForTheirExtensions) {
  testing::ScratchDir dir;
  const std::string ply = DemoPly();
  dir.write("cut.ply", ply.substr(0, ply.size() / 2));
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("cut.ply")), InputError, "cut.ply: not a readable mesh \\(");
  dir.write("square.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  const TriangleMesh square = LoadMesh(dir.file("square.off"), "mm");
  EXPECT_EQ(square.num_faces(), 2);
  EXPECT_DOUBLE_EQ(square.bounds().sizes().x(), 0.001);
  EXPECT_TRUE(ReadsExtension(".ply") && ReadsExtension(".off") && !ReadsExtension(".dae"));
}

// Found by the fuzzer: a list property among the vertex's coordinates shifted z's slot past the values read.
TEST(MeshReaders, AListPropertyAmongTheCoordinatesKeepsTheirPlaces) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property list uchar int tags\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 2 7 7 5\n1 0 0 6\n0 1 1 9 4\n3 0 1 2\n";
  const RawMesh raw = ReadMeshBytes(ply, ".ply", "tags.ply");
  ASSERT_EQ(raw.vertices.size(), 9u);
  EXPECT_EQ(raw.vertices[2], 5.0);
  EXPECT_EQ(raw.vertices[5], 6.0);
  EXPECT_EQ(raw.vertices[8], 4.0);
  EXPECT_FALSE(Reads(ReadFile(std::string(BESTPICK_SOURCE_DIR) +
                              "/tests/fuzz/regressions/mesh_ply/list-property-between-vertex-coordinates.ply"),
                     ".ply"));
}

// assimp runs in a child process: its null dereference, its gigabyte request and its leak on the fuzzer's COLLADA
// files end there, as one InputError line here; a valid file still loads.
TEST(MeshReaders, AssimpCrashesAndHugeRequestsEndInTheChildProcess) {
  const std::string regressions = std::string(BESTPICK_SOURCE_DIR) + "/tests/fuzz/regressions/mesh_dae/";
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(regressions + "misspelt-count-null-deref.dae"), InputError,
                                 "misspelt-count-null-deref.dae: not a readable mesh: assimp could not read it: it "
                                 "crashed \\(Segmentation fault\\)$");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(regressions + "broken-vertex-source-2gb-alloc.dae"), InputError,
                                 "broken-vertex-source-2gb-alloc.dae: not a readable mesh: assimp could not read it");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(regressions + "leak.dae"), InputError,
                                 "leak.dae: not a readable mesh: assimp could not read it: Cannot parse");
  const TriangleMesh cube = LoadMesh(std::string(BESTPICK_SOURCE_DIR) + "/tests/fuzz/corpus/mesh_dae/cube.dae");
  EXPECT_EQ(cube.num_faces(), 12);
}

}  // namespace
}  // namespace bestpick::mesh::internal
