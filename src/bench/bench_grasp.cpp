// Offline grasp generation: the whole demo con-rod at the paper's parameters, and the cross-section's BVH query
// beside a brute-force loop over all triangles (its baseline).
#include <chrono>
#include <cstdio>
#include <string>
#include <tuple>

#include "bench.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/grasp/cross_section.hpp"
#include "bestpick/grasp/sampling_grid.hpp"
#include "bestpick/io/wireframe_json.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/quality/generate.hpp"

namespace bestpick::bench {
namespace {

void BenchGrasp(const BenchOptions& options) {
  const mesh::TriangleMesh part = mesh::LoadMesh(options.data_dir + "/conrod/conrod.ply", "m");
  const mesh::Wireframe wireframe = io::LoadWireframe(options.data_dir + "/conrod/wireframe.json");
  const gripper::Gripper gripper = gripper::Gripper::Default();

  // Cross-sections of 2000 grid poses: BVH query (+ cut and clip) against cutting every triangle, on the demo
  // con-rod and on the finer hex nut; the pieces must agree exactly.
  const mesh::TriangleMesh nut = mesh::LoadMesh(options.shared_dir + "/parts/hexnut_tn06_mm.obj", "mm");
  const mesh::Wireframe nut_axis({{Eigen::Vector3d(-0.01, 0, 0), Eigen::Vector3d(0.01, 0, 0)}});
  for (const auto& [label, mesh, wire] : {std::tuple<std::string, const mesh::TriangleMesh&, const mesh::Wireframe&>{
                                              "con-rod, 1900 triangles", part, wireframe},
                                          {"hex nut, 4400 triangles", nut, nut_axis}}) {
    const grasp::SamplingGrid grid(wire, 0.003, 0.003 / grasp::MeanSurfaceDistance(mesh, wire));
    const mesh::TriangleBvh bvh(mesh);
    std::vector<int> all(mesh.num_faces());
    for (int t = 0; t < mesh.num_faces(); ++t) all[t] = t;
    std::vector<grasp::SectionSegment> section;
    std::vector<int> scratch;
    const std::int64_t stride = std::max<std::int64_t>(1, grid.num_samples() / 2000);
    long bvh_pieces = 0, brute_pieces = 0;
    const double bvh_time = MedianSeconds(
        [&] {
          bvh_pieces = 0;
          for (std::int64_t s = 0; s < grid.num_samples(); s += stride) {
            grasp::ComputeCrossSection(bvh, grid.Pose(grid.Index(s)), gripper.psi_half_extents(), section, scratch);
            bvh_pieces += static_cast<long>(section.size());
          }
        },
        options.quick ? 1 : 5);
    const double brute_time = MedianSeconds(
        [&] {
          brute_pieces = 0;
          for (std::int64_t s = 0; s < grid.num_samples(); s += stride) {
            grasp::CutTriangles(bvh, all, grid.Pose(grid.Index(s)), gripper.psi_half_extents(), section);
            brute_pieces += static_cast<long>(section.size());
          }
        },
        options.quick ? 1 : 5);
    const double poses = static_cast<double>((grid.num_samples() + stride - 1) / stride);
    PrintRow("cross-section, every triangle cut (" + label + ", per pose)", brute_time / poses, "baseline");
    PrintRow("cross-section, BVH query (" + label + ", per pose)", bvh_time / poses,
             Format("%.1fx faster; pieces %.0f vs %.0f", brute_time / bvh_time, static_cast<double>(bvh_pieces),
                    static_cast<double>(brute_pieces)) +
                 (bvh_pieces == brute_pieces ? " (same)" : " (DIFFERENT)"));
  }

  // The whole demo con-rod at the paper's parameters (Δd = 3 mm, ε = 3 mm, 3×3×3, γ = 2).
  quality::GenerateOptions generate;
  quality::GraspSet set;
  const int threads = GetNumThreads();
  const auto start = std::chrono::steady_clock::now();
  set = quality::GenerateGrasps(part, wireframe, gripper, generate);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& f = set.funnel;
  const double n = static_cast<double>(f.samples);
  PrintRow("generate demo con-rod, step 3 mm, eps 3 mm, gamma 2 (whole run)", seconds,
           Format("%.0f samples, %.1f us per sample, %.0f threads", n, 1e6 * seconds / n, threads));
  PrintLine(Format("  funnel: samples %.0f | feasible %.1f %% | stable and feasible %.1f %%", n, 100.0 * f.feasible / n,
                   100.0 * f.stable / n) +
            Format(" | robust %.1f %% (%.0f grasps)", 100.0 * f.robust / n, static_cast<double>(f.robust)));
  if (!options.quick) {
    SetNumThreads(1);
    const auto start1 = std::chrono::steady_clock::now();
    quality::GenerateGrasps(part, wireframe, gripper, generate);
    const double one = std::chrono::duration<double>(std::chrono::steady_clock::now() - start1).count();
    SetNumThreads(0);
    PrintRow("generate demo con-rod on 1 thread", one, Format("speed-up %.2fx on %.0f threads", one / seconds, threads));
  }
}

BESTPICK_BENCHMARK("grasp", BenchGrasp);

}  // namespace
}  // namespace bestpick::bench
