// Mesh kernels (no speed target; they show the cost of loading and checking a part).
#include "bench.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/topology.hpp"

namespace bestpick::bench {
namespace {

void BenchMesh(const BenchOptions& options) {
  const std::string path = options.test_data_dir + "/hexnut_tn06_mm.obj";
  const int repeats = options.quick ? 3 : 20;
  mesh::TriangleMesh part;
  PrintRow("load + weld (hex nut OBJ, 4400 triangles)", MedianSeconds([&] { part = mesh::LoadMesh(path, "mm"); }, 5));
  PrintRow("topology check", MedianSeconds([&] { mesh::AnalyzeTopology(part); }, repeats));
  PrintRow("mass properties", MedianSeconds([&] { mesh::ComputeMassProperties(part); }, repeats));
}

BESTPICK_BENCHMARK("mesh", BenchMesh);

}  // namespace
}  // namespace bestpick::bench
