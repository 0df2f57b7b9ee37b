// Offline grasp generation: the whole demo con-rod at the paper's parameters, and the cross-section's BVH query
// beside a brute-force loop over all triangles (its baseline).
#include <chrono>
#include <cstdio>
#include <string>
#include <tuple>

#include "bench.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/grasp/cross_section.hpp"
#include "bestpick/grasp/feasibility.hpp"
#include "bestpick/grasp/sampling_grid.hpp"
#include "bestpick/io/wireframe_json.hpp"
#include "bestpick/mesh/auto_wireframe.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/mesh/example_parts.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/quality/epsilon.hpp"
#include "bestpick/quality/generate.hpp"

namespace bestpick::bench {
namespace {

// The first version's per-sample work over a grid: each pose on its own, feasibility first, then the section,
// every contact (sampled ones too) and q. Timed on all threads, as GenerateGrasps() runs.
double FirstVersionSweep(const mesh::TriangleMesh& part, const mesh::Wireframe& wireframe,
                         const gripper::Gripper& gripper, const quality::GraspParameters& p) {
  const grasp::SamplingGrid grid(wireframe, p.step, p.delta_theta);
  const mesh::TriangleBvh bvh(part);
  const grasp::FeasibilityChecker checker(part, bvh, gripper);
  const auto start = std::chrono::steady_clock::now();
  long stable = 0;
#pragma omp parallel reduction(+ : stable)
  {
    std::vector<grasp::SectionSegment> section;
    std::vector<int> scratch;
    quality::EpsilonEvaluator epsilon;
    quality::ContactMatrix points, normals;
#pragma omp for schedule(dynamic, 32)
    for (std::int64_t s = 0; s < grid.num_samples(); ++s) {
      const Eigen::Isometry3d X_PG = grid.Pose(grid.Index(s));
      if (!checker.IsFeasible(X_PG)) continue;
      grasp::ComputeCrossSection(bvh, X_PG, gripper.psi_half_extents(), section, scratch);
      const auto contacts = grasp::ComputeContacts(section, X_PG, {p.epsilon, p.contact_spacing});
      if (contacts.size() < 2) continue;
      points.resize(static_cast<Eigen::Index>(contacts.size()), 3);
      normals.resize(static_cast<Eigen::Index>(contacts.size()), 3);
      for (size_t i = 0; i < contacts.size(); ++i) {
        points.row(static_cast<Eigen::Index>(i)) = contacts[i].point_P.transpose();
        normals.row(static_cast<Eigen::Index>(i)) = contacts[i].normal_P.transpose();
      }
      stable += epsilon.Evaluate(points, normals, p.center_of_mass, p.rho) > 0;
    }
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The automatic wire-frame of parts up to 20,000 triangles (target: 1 s on 2 cores).
void BenchWireframes(const BenchOptions& options) {
  std::vector<std::pair<std::string, mesh::TriangleMesh>> parts;
  for (const std::string& name : mesh::ExamplePartNames()) parts.emplace_back(name, mesh::MakeExamplePart(name));
  mesh::ConrodParams fine;
  fine.circle_segments = 1024;
  parts.emplace_back("con-rod, 1024-segment circles", mesh::MakeConrod(fine));
  parts.emplace_back("CAD con-rod (3 shells)", mesh::LoadMesh(options.test_data_dir + "/conrod_cad_inch.stl", "inch"));
  parts.emplace_back("hex nut", mesh::LoadMesh(options.test_data_dir + "/hexnut_tn06_mm.obj", "mm"));
  for (const auto& [name, part] : parts) {
    mesh::AutoWireframe w;
    const double seconds = MedianSeconds([&] { w = mesh::ComputeWireframe(part); }, options.quick ? 1 : 3);
    PrintRow("wire-frame, " + name + Format(" (%.0f triangles)", part.num_faces()), seconds,
             std::string(mesh::WireframeMethodName(w.solids.front().method)) +
                 Format(", %.0f segments, %.0f mm", w.wireframe.num_segments(), 1000 * w.wireframe.total_length()));
  }
}

BESTPICK_BENCHMARK("wireframe", BenchWireframes);

void BenchGrasp(const BenchOptions& options) {
  const mesh::TriangleMesh part = mesh::LoadMesh(options.data_dir + "/conrod/conrod.ply", "m");
  const mesh::Wireframe wireframe = io::LoadWireframe(options.data_dir + "/conrod/wireframe.json");
  const gripper::Gripper gripper = gripper::Gripper::Default();

  // Cross-sections of 2000 grid poses: BVH query (+ cut and clip) against cutting every triangle, on the demo
  // con-rod and on the finer hex nut; the pieces must agree exactly.
  const mesh::TriangleMesh nut = mesh::LoadMesh(options.test_data_dir + "/hexnut_tn06_mm.obj", "mm");
  const mesh::Wireframe nut_axis({{Eigen::Vector3d(-0.01, 0, 0), Eigen::Vector3d(0.01, 0, 0)}});
  for (const auto& [label, mesh, wire] :
       {std::tuple<std::string, const mesh::TriangleMesh&, const mesh::Wireframe&>{
            "demo con-rod, " + std::to_string(part.num_faces()) + " triangles", part, wireframe},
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

  // The whole demo con-rod at the paper's parameters (Δd = 3 mm, ε = 3 mm, 3×3×3, γ = 2), beside the per-sample
  // work of the first version on the same grid: every pose on its own (feasibility, then its section, all its
  // contacts and q), no shared twins, no reduction of the contacts to those that span the wrench space.
  quality::GenerateOptions generate;
  quality::GraspSet set;
  const int threads = GetNumThreads();
  const auto start = std::chrono::steady_clock::now();
  set = quality::GenerateGrasps(part, wireframe, gripper, generate);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& f = set.funnel;
  const double n = static_cast<double>(f.samples);
  const double old_seconds = FirstVersionSweep(part, wireframe, gripper, set.parameters);
  PrintRow("generate demo con-rod, step 3 mm: the first version's sweep, every pose alone (same grid)", old_seconds,
           Format("baseline, %.1f us per sample", 1e6 * old_seconds / n));
  PrintRow("generate demo con-rod, step 3 mm, eps 3 mm, gamma 2 (whole run)", seconds,
           Format("%.0f samples, %.1f us per sample, %.0f threads", n, 1e6 * seconds / n, threads) +
               Format("; %.2fx less time per sample", old_seconds / seconds));
  PrintLine(Format("  funnel: samples %.0f | feasible %.1f %% | stable and feasible %.1f %%", n, 100.0 * f.feasible / n,
                   100.0 * f.stable / n) +
            Format(" | robust %.1f %% (%.0f grasps)", 100.0 * f.robust / n, static_cast<double>(f.robust)));
  {
    // The thesis's advice made routine (§4.1): a high-resolution model, Δd = 1 mm and contacts 1 mm apart.
    quality::GenerateOptions fine;
    fine.step = 0.001;
    fine.contact_spacing = 0.001;
    const auto fine_start = std::chrono::steady_clock::now();
    const quality::GraspSet fine_set = quality::GenerateGrasps(part, wireframe, gripper, fine);
    const double fine_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - fine_start).count();
    const double fine_n = static_cast<double>(fine_set.funnel.samples);
    PrintRow("generate demo con-rod, step 1 mm, contacts 1 mm apart (target 10 s)", fine_seconds,
             Format("%.0f samples (%.1fx the 3 mm grid), %.1f us per sample", fine_n, fine_n / n,
                    1e6 * fine_seconds / fine_n) +
                 Format(", %.0f robust", static_cast<double>(fine_set.funnel.robust)));
  }
  {
    quality::GenerateOptions pads;
    pads.contact_model = quality::ContactModel::kPad;
    const auto pad_start = std::chrono::steady_clock::now();
    const quality::GraspSet pad_set = quality::GenerateGrasps(part, wireframe, gripper, pads);
    const double pad_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - pad_start).count();
    PrintRow("generate demo con-rod, step 3 mm, pad contacts", pad_seconds,
             Format("%.1f us per sample, %.0f robust (plane: %.0f)", 1e6 * pad_seconds / n,
                    static_cast<double>(pad_set.funnel.robust), static_cast<double>(f.robust)));
  }
  if (!options.quick) {
    SetNumThreads(1);
    const auto start1 = std::chrono::steady_clock::now();
    quality::GenerateGrasps(part, wireframe, gripper, generate);
    const double one = std::chrono::duration<double>(std::chrono::steady_clock::now() - start1).count();
    SetNumThreads(0);
    PrintRow("generate demo con-rod on 1 thread", one,
             Format("speed-up %.2fx on %.0f threads", one / seconds, threads));
  }
}

BESTPICK_BENCHMARK("grasp", BenchGrasp);

}  // namespace
}  // namespace bestpick::bench
