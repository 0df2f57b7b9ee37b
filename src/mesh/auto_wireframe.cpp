// The automatic wire-frame: one method per solid, chosen from its shape, with fallbacks that never leave a solid
// without segments.
#include "bestpick/mesh/auto_wireframe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/shells.hpp"
#include "bestpick/mesh/solid_preparation.hpp"
#include "bestpick/mesh/topology.hpp"
#include "mesh/medial_graph_internal.hpp"
#include "mesh/plate_axis_internal.hpp"
#include "mesh/wireframe_methods_internal.hpp"

namespace bestpick::mesh {

namespace {

constexpr int kRemeshTriangles = 1500;  // per shell, before the curve skeleton's flow
constexpr int kFlowIterations = 500;

std::string Millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", 1000 * metres);
  return text;
}

// The extents of a solid along its principal axes of inertia, largest first, and those axes (columns).
struct PrincipalBox {
  Eigen::Vector3d center;
  Eigen::Matrix3d axes;
  Eigen::Vector3d extents;
};

PrincipalBox PrincipalBoxOf(const TriangleMesh& solid) {
  const MassProperties mass = ComputeMassProperties(solid);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(mass.inertia);
  PrincipalBox box;
  box.center = mass.center_of_mass;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int i = 0; i < solid.num_vertices(); ++i) {
    const Eigen::Vector3d q = eigen.eigenvectors().transpose() * (solid.vertices().row(i).transpose() - box.center);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d extents = hi - lo;
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return extents(a) > extents(b); });
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d axis = eigen.eigenvectors().col(order[k]);
    Eigen::Index largest = 0;
    axis.cwiseAbs().maxCoeff(&largest);
    if (axis(largest) < 0) axis = -axis;  // a sign of our own, not the solver's
    box.axes.col(k) = axis;
    box.extents(k) = extents(order[k]);
    // The centre of the extent along the axis, on which the segments of the principal-axes fallback lie.
    box.center += 0.5 * (hi(order[k]) + lo(order[k])) * eigen.eigenvectors().col(order[k]);
  }
  return box;
}

// The last resort for a compact solid whose curve skeleton collapses: segments through the centre of its
// principal box along each axis at least 2 Δd long, over the middle 60 % of the extent.
std::vector<Segment> PrincipalAxesSegments(const PrincipalBox& box, double step) {
  std::vector<Segment> segments;
  for (int k = 0; k < 3; ++k) {
    const double half = 0.3 * box.extents(k);
    if (2 * half < 2 * step) continue;
    segments.push_back({box.center - half * box.axes.col(k), box.center + half * box.axes.col(k)});
  }
  return segments;
}

double TotalLength(const std::vector<Segment>& segments) {
  double total = 0;
  for (const Segment& s : segments) total += s.length();
  return total;
}

// One solid's segments by one method, or nothing with the reason in `why`.
std::vector<Segment> Apply(WireframeMethod method, const TriangleMesh& solid, const PrincipalBox& box,
                           const AutoWireframeOptions& options, SolidWireframe& report, std::string& why) {
  internal::SimplifyOptions simplify;
  simplify.segments = options.segments;
  simplify.min_length = options.step;
  simplify.min_deviation = options.step;
  switch (method) {
    case WireframeMethod::kRing: {
      const auto frame = internal::FindRotationalFrame(solid, options.rotation_tolerance);
      if (!frame) {
        why = "it is not rotational (no principal axis about which its outline is round within " +
              std::to_string(static_cast<int>(100 * options.rotation_tolerance)) + " %)";
        return {};
      }
      report.shape = "rotational, " + Millimetres(2 * frame->radius) + " mm across, " + Millimetres(frame->height) +
                     " mm along the axis";
      return internal::RingWireframe(solid, *frame, options.step, &report.notes);
    }
    case WireframeMethod::kPlate: {
      const auto frame = internal::FindPlateFrame(solid, options.plate_ratio);
      if (!frame) {
        why = "it is not a plate: its thinnest extent is " +
              std::to_string(static_cast<int>(std::lround(100 * box.extents(2) / box.extents(1)))) +
              " % of the middle one (a plate's is at most " +
              std::to_string(static_cast<int>(std::lround(100 * options.plate_ratio))) + " %)";
        return {};
      }
      report.shape = "plate, " + Millimetres(frame->thickness) + " mm thick, " + Millimetres(frame->length) + " x " +
                     Millimetres(frame->width) + " mm";
      return internal::SimplifyMedialGraph(internal::PlateMedialAxis(solid, *frame), simplify);
    }
    case WireframeMethod::kCurve: {
      report.shape = "solid, " + Millimetres(box.extents(0)) + " x " + Millimetres(box.extents(1)) + " x " +
                     Millimetres(box.extents(2)) + " mm";
      // The flow wants one closed shell: a solid of several (nested, touching) stands in by its wrap.
      const TriangleMesh shell = SplitShells(solid).size() == 1 ? solid : AlphaWrap(solid, DefaultWrapAlpha(solid), 0);
      std::vector<Segment> segments = internal::SimplifyMedialGraph(
          internal::CurveSkeletonGraph(shell, kFlowIterations, kRemeshTriangles), simplify);
      if (TotalLength(segments) < box.extents(0) / 3) {
        // A compact solid: its skeleton shrinks to a point or a stub.
        report.notes.push_back("the curve skeleton collapsed (" + Millimetres(TotalLength(segments)) +
                               " mm); segments along the principal axes instead");
        segments = PrincipalAxesSegments(box, options.step);
      }
      return segments;
    }
    case WireframeMethod::kAuto: break;
  }
  BESTPICK_DEMAND(false, "Apply() takes a concrete method");
  return {};
}

}  // namespace

std::vector<std::string> AutoWireframe::Describe() const {
  std::vector<std::string> lines;
  for (size_t i = 0; i < solids.size(); ++i) {
    const SolidWireframe& s = solids[i];
    std::string line = "solid " + std::to_string(i + 1) + " of " + std::to_string(solids.size()) + ": " +
                       WireframeMethodName(s.method) + " (" + s.shape + "): " + std::to_string(s.num_segments) +
                       " segments, " + Millimetres(s.length) + " mm";
    for (const std::string& note : s.notes) line += "; " + note;
    lines.push_back(line);
  }
  return lines;
}

AutoWireframe ComputeWireframe(const TriangleMesh& mesh, const AutoWireframeOptions& options) {
  BESTPICK_CHECK_ARG(std::isfinite(options.step) && options.step > 0,
                     "step must be finite and > 0 [m], got " + std::to_string(options.step));
  BESTPICK_CHECK_ARG(options.segments >= 0 && options.segments <= kMaxSkeletonSegments,
                     "segments must be 0 (automatic) to " + std::to_string(kMaxSkeletonSegments) + ", got " +
                         std::to_string(options.segments));
  BESTPICK_CHECK_ARG(options.plate_ratio > 0 && options.plate_ratio < 1,
                     "the plate ratio must be in (0, 1), got " + std::to_string(options.plate_ratio));
  BESTPICK_CHECK_ARG(options.rotation_tolerance > 0 && options.rotation_tolerance < 1,
                     "the rotation tolerance must be in (0, 1), got " + std::to_string(options.rotation_tolerance));
  BESTPICK_CHECK_ARG(std::isfinite(options.touch_tolerance) && options.touch_tolerance >= 0,
                     "the touch tolerance must be finite and >= 0 [m], got " + std::to_string(options.touch_tolerance));
  if (mesh.empty()) throw InputError("the part has no triangles");
  const double size = mesh.bounds().diagonal().norm();
  if (mesh.bounds().sizes().maxCoeff() < options.step)
    throw InputError("the part is " + Millimetres(mesh.bounds().sizes().maxCoeff()) +
                     " mm across, smaller than the grid step of " + Millimetres(options.step) +
                     " mm: give a smaller step (or check the part's unit)");
  const TriangleMesh solid = PrepareSolid(mesh).solid;

  AutoWireframe result;
  std::vector<Segment> all;
  for (const TriangleMesh& part : GroupTouchingShells(solid, options.touch_tolerance)) {
    const PrincipalBox box = PrincipalBoxOf(part);
    SolidWireframe report;
    std::vector<WireframeMethod> tried;
    if (options.method == WireframeMethod::kAuto) {
      tried = {WireframeMethod::kRing, WireframeMethod::kPlate, WireframeMethod::kCurve};
    } else {
      tried = {options.method};
    }
    std::vector<Segment> segments;
    for (const WireframeMethod method : tried) {
      // A rotational solid longer than it is wide is a shaft or a pin: its curve skeleton is its axis.
      std::string why;
      SolidWireframe attempt;
      attempt.method = method;
      segments = Apply(method, part, box, options, attempt, why);
      if (segments.empty() && why.empty()) why = "it gave no segment";
      const double length = TotalLength(segments);
      if (why.empty() && length < box.extents(0) / 3)
        why = "its segments total " + Millimetres(length) + " mm, less than a third of the solid's " +
              Millimetres(box.extents(0)) + " mm";
      if (why.empty() && method == WireframeMethod::kRing && options.method == WireframeMethod::kAuto &&
          box.extents(0) > 1.5 * box.extents(1) + 1e-12 * size) {
        why = "it is rotational but longer than it is wide (a shaft: its axis is its curve skeleton)";
        report.notes.push_back("not ring: " + why);
        segments.clear();
        continue;
      }
      if (why.empty()) {
        attempt.notes.insert(attempt.notes.begin(), report.notes.begin(), report.notes.end());
        report = attempt;
        break;
      }
      if (options.method != WireframeMethod::kAuto)
        throw InputError(std::string("the ") + WireframeMethodName(method) +
                         " wire-frame method does not fit this part: " + why + "; try the automatic method");
      report.notes.push_back("not " + std::string(WireframeMethodName(method)) + ": " + why);
      segments.clear();
    }
    if (segments.empty()) {
      segments = PrincipalAxesSegments(box, options.step);
      report.method = WireframeMethod::kCurve;
      report.shape = "compact, " + Millimetres(box.extents(0)) + " mm across";
      report.notes.push_back("segments along the principal axes");
    }
    if (segments.empty())
      throw InputError("no wire-frame fits a solid of the part " + Millimetres(box.extents(0)) + " x " +
                       Millimetres(box.extents(1)) + " x " + Millimetres(box.extents(2)) +
                       " mm: every axis is shorter than two grid steps; give a smaller step or a wire-frame");
    report.first_segment = static_cast<int>(all.size());
    report.num_segments = static_cast<int>(segments.size());
    report.length = TotalLength(segments);
    all.insert(all.end(), segments.begin(), segments.end());
    result.solids.push_back(std::move(report));
  }
  result.wireframe = Wireframe(std::move(all));
  return result;
}

}  // namespace bestpick::mesh
