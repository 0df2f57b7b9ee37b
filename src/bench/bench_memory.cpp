// Peak memory of the offline stage against the part's number of triangles (docs/bad-input.md, "Memory and time").
// Each measurement runs in a child process (this executable again, with --child), so that its peak resident set
// (getrusage's ru_maxrss of the child) is its own: the baseline is a child that only makes the mesh, next to the
// mesh's own bytes. Meshes are the filleted con-rod at finer mesh steps, as given and damaged the ways repair
// handles differently: a large hole (closed in the solid), a dent pushed through the part (self-intersections: the
// wrap), and two overlapping copies of half the triangles each (crossing shells: the union).
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/gripper/gripper.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/mesh/shapes.hpp"
#include "bestpick/quality/generate.hpp"

extern char** environ;

namespace bestpick::bench {
namespace {

// The con-rod's triangles against its mesh step (filleted style): 49,732 at 1 mm, 151,368 at 0.5 mm, ~1 M at 0.168.
double MeshStepFor(double triangles) { return 1e-3 * std::pow(triangles / 49732.0, -1.0 / 1.72); }

mesh::ConrodParams Params(double triangles) {
  mesh::ConrodParams p = mesh::ConrodParams::Demo();
  p.mesh_step = MeshStepFor(triangles);
  return p;
}

// The con-rod of about `triangles` triangles, damaged as `kind` says.
mesh::TriangleMesh MakeMesh(const std::string& kind, double triangles) {
  if (kind == "crossing shells") {
    // Two copies of half the triangles, the second shifted by a few millimetres: their surfaces cross everywhere.
    const mesh::TriangleMesh half = mesh::MakeConrod(Params(triangles / 2));
    const mesh::TriangleMesh shifted = half.Transformed(Eigen::Isometry3d(Eigen::Translation3d(0.003, 0.002, 0.001)));
    return mesh::CombineShells({half, shifted});
  }
  const mesh::TriangleMesh part = mesh::MakeConrod(Params(triangles));
  if (kind == "as given") return part;
  const Eigen::Vector3d top_of_big_end(0.0, -0.027, 0.011);  // on the big boss's top face
  if (kind == "large hole") {
    // Faces with a corner within 12 mm of a point on the big end's top face are removed: a hole of many edges.
    std::vector<Eigen::Vector3i> kept;
    for (int f = 0; f < part.num_faces(); ++f) {
      bool near = false;
      for (int c = 0; c < 3; ++c)
        near = near || (part.vertices().row(part.faces()(f, c)).transpose() - top_of_big_end).norm() < 0.012;
      if (!near) kept.push_back(part.faces().row(f).transpose());
    }
    mesh::Faces faces(static_cast<Eigen::Index>(kept.size()), 3);
    for (std::size_t f = 0; f < kept.size(); ++f) faces.row(static_cast<Eigen::Index>(f)) = kept[f].transpose();
    return mesh::TriangleMesh(part.vertices(), std::move(faces));
  }
  if (kind == "dent through") {
    // The vertices within 4 mm of that point pushed down 40 mm, through the bottom face: self-intersections.
    mesh::Vertices vertices = part.vertices();
    for (Eigen::Index v = 0; v < vertices.rows(); ++v)
      if ((vertices.row(v).transpose() - top_of_big_end).norm() < 0.004) vertices(v, 2) -= 0.04;
    return mesh::TriangleMesh(std::move(vertices), part.faces());
  }
  throw InputError("unknown mesh kind '" + kind + "'");
}

double MeshBytes(const mesh::TriangleMesh& m) {
  return static_cast<double>(m.num_vertices()) * 3 * sizeof(double) +
         static_cast<double>(m.num_faces()) * 3 * sizeof(std::int32_t);
}

// The child: makes the mesh and, unless `what` is "mesh", generates a grasp set on it (3 mm steps, the default; the
// plane contact model, the con-rod's wire-frame). Prints "<triangles> <mesh bytes> <seconds> <solid source> <grasps>".
int RunChild(const std::vector<std::string>& args) {
  if (args.size() != 3) return 2;
  SetLogThreshold(LogLevel::kError);
  const std::string& what = args[0];
  const std::string& kind = args[1];
  const double triangles = std::stod(args[2]);
  const mesh::TriangleMesh part = MakeMesh(kind, triangles);
  std::string source = "-";
  std::size_t grasps = 0;
  const auto start = std::chrono::steady_clock::now();
  if (what == "generate") {
    try {
      const mesh::PartModel model(part);
      source = mesh::SolidSourceName(model.prepared().source);
      quality::GenerateOptions options;
      options.step = 0.003;
      grasps =
          quality::GenerateGrasps(model, mesh::ConrodWireframe(Params(triangles)), gripper::Gripper::Default(), options)
              .grasps.size();
    } catch (const InputError& e) {
      source = "refused";  // also a bounded outcome; the parent prints it
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (char& c : source)
    if (c == ' ') c = '_';
  std::printf("%d %.0f %.3f %s %zu\n", part.num_faces(), MeshBytes(part), seconds, source.c_str(), grasps);
  return 0;
}

struct ChildResult {
  bool ok = false;
  int triangles = 0;
  double mesh_bytes = 0, seconds = 0, peak_bytes = 0;
  std::string source;
  std::size_t grasps = 0;
};

ChildResult Spawn(const std::string& what, const std::string& kind, double triangles) {
  int out[2];
  if (pipe(out) != 0) return {};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  std::vector<std::string> args = {"bestpick-bench",         "--child", "generate-memory", what, kind,
                                   std::to_string(triangles)};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  std::string text;
  char buffer[256];
  for (ssize_t n; spawned == 0 && (n = read(out[0], buffer, sizeof buffer)) > 0;) text.append(buffer, n);
  close(out[0]);
  if (spawned != 0) return {};
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return {};
  ChildResult r;
  char source[64] = {};
  if (std::sscanf(text.c_str(), "%d %lf %lf %63s %zu", &r.triangles, &r.mesh_bytes, &r.seconds, source, &r.grasps) != 5)
    return {};
  r.source = source;
  for (char& c : r.source)
    if (c == '_') c = ' ';
  r.peak_bytes = static_cast<double>(usage.ru_maxrss) * 1024;  // Linux reports kilobytes
  r.ok = true;
  return r;
}

void BenchGenerateMemory(const BenchOptions& options) {
  const std::vector<double> sizes = options.quick ? std::vector<double>{50e3} : std::vector<double>{50e3, 250e3, 1e6};
  const std::vector<std::string> kinds = {"as given", "large hole", "dent through", "crossing shells"};
  PrintLine("peak resident memory of generate (3 mm grid, plane contacts) in a child process; goal: <= 4 GB");
  std::printf("%-16s %10s %9s %12s %12s %8s %9s  %s\n", "mesh", "triangles", "mesh MB", "mesh-only MB", "generate MB",
              "ratio", "time s", "solid");
  double worst = 0;
  for (const double size : sizes)
    for (const std::string& kind : kinds) {
      const ChildResult base = Spawn("mesh", kind, size);
      const ChildResult run = Spawn("generate", kind, size);
      if (!base.ok || !run.ok) throw Error("the memory child for '" + kind + "' failed");
      worst = std::max(worst, run.peak_bytes);
      std::printf("%-16s %10d %9.1f %12.0f %12.0f %8.1f %9.1f  %s (%zu grasps)\n", kind.c_str(), run.triangles,
                  run.mesh_bytes / 1e6, base.peak_bytes / 1e6, run.peak_bytes / 1e6, run.peak_bytes / run.mesh_bytes,
                  run.seconds, run.source.c_str(), run.grasps);
      std::fflush(stdout);
    }
  PrintLine(Format("worst peak: %.2f GB, goal 4 GB: ", worst / 1e9) + (worst <= 4e9 ? "met" : "MISSED"));
}

BESTPICK_BENCHMARK("generate-memory", BenchGenerateMemory);
const ChildRegistration kChild("generate-memory", RunChild);

}  // namespace
}  // namespace bestpick::bench
