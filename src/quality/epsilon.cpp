#include "bestpick/quality/epsilon.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "bestpick/core/error.hpp"
#include "epsilon_internal.hpp"

namespace bestpick::quality {

namespace {

std::string RowText(const ContactMatrixRef& m, Eigen::Index i) {
  std::ostringstream s;
  s << "(" << m(i, 0) << ", " << m(i, 1) << ", " << m(i, 2) << ")";
  return s.str();
}

void CheckContacts(const ContactMatrixRef& points, const ContactMatrixRef& normals, const Eigen::Vector3d& center,
                   double rho, const EpsilonOptions& options) {
  BESTPICK_CHECK_ARG(points.rows() == normals.rows(),
                     "points and normals must have the same number of rows (N x 3 each), got " +
                         std::to_string(points.rows()) + " points and " + std::to_string(normals.rows()) + " normals");
  BESTPICK_CHECK_ARG(std::isfinite(rho) && rho > 0,
                     "rho (the torque radius) must be finite and > 0, got " + std::to_string(rho));
  BESTPICK_CHECK_ARG(std::isfinite(options.mu) && options.mu >= 0,
                     "options.mu (friction coefficient) must be finite and >= 0, got " + std::to_string(options.mu));
  BESTPICK_CHECK_ARG(options.cone_edges >= 3,
                     "options.cone_edges must be >= 3, got " + std::to_string(options.cone_edges));
  BESTPICK_CHECK_ARG(center.allFinite(), "center must be finite");
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    BESTPICK_CHECK_ARG(points.row(i).allFinite(),
                       "points row " + std::to_string(i) + " is not finite: " + RowText(points, i));
    BESTPICK_CHECK_ARG(normals.row(i).allFinite(),
                       "normals row " + std::to_string(i) + " is not finite: " + RowText(normals, i));
    BESTPICK_CHECK_ARG(normals.row(i).squaredNorm() > 0,
                       "normals row " + std::to_string(i) + " is zero; expected a non-zero outward normal");
  }
}

// Fills `w` (resized to 6 × N·m) with the wrenches of docs/concepts.md ("The offline stage: the grasp set"); the
// contacts are valid.
void BuildWrenches(const ContactMatrixRef& points, const ContactMatrixRef& normals, const Eigen::Vector3d& center,
                   double rho, const EpsilonOptions& options, std::vector<double>* cosines, std::vector<double>* sines,
                   WrenchMatrix* w) {
  const int m = options.cone_edges;
  if (static_cast<int>(cosines->size()) != m) {
    cosines->resize(m);
    sines->resize(m);
    for (int j = 0; j < m; ++j) {
      const double alpha = 2.0 * M_PI * j / m;
      (*cosines)[j] = std::cos(alpha);
      (*sines)[j] = std::sin(alpha);
    }
  }
  w->resize(6, points.rows() * m);
  const double inv_rho = 1.0 / rho;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d n = -normals.row(i).transpose().normalized();  // inward
    const Eigen::Vector3d k = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d t1 = n.cross(k).normalized();
    const Eigen::Vector3d t2 = n.cross(t1);
    const Eigen::Vector3d r = points.row(i).transpose() - center;
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d f = n + options.mu * ((*cosines)[j] * t1 + (*sines)[j] * t2);
      auto column = w->col(i * m + j);
      column.head<3>() = f;
      column.tail<3>() = r.cross(f) * inv_rho;
    }
  }
}

}  // namespace

namespace internal {

double WrenchScale(const WrenchesRef& w) { return w.cols() == 0 ? 0.0 : w.colwise().norm().maxCoeff(); }

bool HasFullAffineRank(const WrenchesRef& w, double tolerance,
                       Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>>* qr,
                       Eigen::Matrix<double, Eigen::Dynamic, 6>* centred) {
  if (w.cols() < 7) return false;
  const Wrench mean = w.rowwise().mean();
  *centred = (w.colwise() - mean).transpose();
  // σ of the centred set from its 6 × 6 triangular factor: as accurate as an SVD of the whole, far cheaper.
  qr->compute(*centred);
  const Eigen::Matrix<double, 6, 6> r = qr->matrixQR().topRows<6>().triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(r);
  return svd.singularValues()(5) > tolerance;
}

bool RemoveDuplicates(const WrenchesRef& w, double radius, std::vector<int>* order, WrenchMatrix* out) {
  const int count = static_cast<int>(w.cols());
  order->resize(count);
  for (int j = 0; j < count; ++j) (*order)[j] = j;
  std::sort(order->begin(), order->end(),
            [&](int a, int b) { return w(0, a) < w(0, b) || (w(0, a) == w(0, b) && a < b); });
  // Sweep in the order of the first coordinate: a copy lies within `radius` of it, so only a short window is
  // compared. Dropped columns are marked by −1 − index.
  bool any = false;
  for (int i = 0; i < count; ++i) {
    const int a = (*order)[i];
    for (int k = i - 1; k >= 0; --k) {
      const int b = (*order)[k] < 0 ? -1 - (*order)[k] : (*order)[k];
      if (w(0, a) - w(0, b) > radius) break;
      if ((*order)[k] >= 0 && ((w.col(a) - w.col(b)).cwiseAbs().array() <= radius).all()) {
        (*order)[i] = -1 - a;
        any = true;
        break;
      }
    }
  }
  if (!any) return false;
  std::vector<char> keep(count, 0);
  for (const int v : *order)
    if (v >= 0) keep[v] = 1;
  int kept = 0;
  for (int j = 0; j < count; ++j) kept += keep[j];
  out->resize(6, kept);
  for (int j = 0, n = 0; j < count; ++j)
    if (keep[j]) out->col(n++) = w.col(j);
  return true;
}

bool FindSeparatingDirection(const WrenchesRef& w, double tolerance, int max_steps) {
  // x stays in conv(w); u = −x/|x| separates when max_j u·w_j <= tolerance. The first try (x = the mean) already
  // rejects contacts all on one side; the steps approach the nearest point of the hull.
  Wrench x = w.rowwise().mean();
  for (int step = 0; step <= max_steps; ++step) {
    const double norm = x.norm();
    if (!(norm > 0)) return false;
    Eigen::Index lowest = 0;
    const double value = (x.transpose() * w).minCoeff(&lowest);
    if (-value / norm <= tolerance) return true;
    const Wrench d = w.col(lowest) - x;
    const double dd = d.squaredNorm();
    if (!(dd > 0)) return false;
    x += std::clamp(-x.dot(d) / dd, 0.0, 1.0) * d;
  }
  return false;
}

}  // namespace internal

struct EpsilonEvaluator::Scratch {
  WrenchMatrix wrenches, unique;
  std::vector<int> order;
  std::vector<double> cosines, sines;
  Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>> qr;
  Eigen::Matrix<double, Eigen::Dynamic, 6> centred;
  internal::ExpandingPolytope polytope;
  std::unique_ptr<internal::QhullEpsilon> qhull;  // created on first use
  EpsilonStats stats;

  double Qhull(const internal::WrenchesRef& w, double tolerance) {
    if (!qhull) qhull = std::make_unique<internal::QhullEpsilon>();
    ++stats.qhull_hulls;
    return qhull->Evaluate(w, tolerance);
  }

  double Run(const internal::WrenchesRef& w, EpsilonMethod method) {
    ++stats.evaluations;
    if (w.cols() < 7) {
      ++stats.too_few;
      return -1;
    }
    const double scale = internal::WrenchScale(w);
    const double tolerance = internal::kBoundaryTolerance * scale;
    if (!internal::HasFullAffineRank(w, tolerance, &qr, &centred)) {
      ++stats.rank_deficient;
      return -1;
    }
    if (method == EpsilonMethod::kFast && internal::FindSeparatingDirection(w, tolerance, 12)) {
      ++stats.separated;
      return -1;
    }
    if (internal::RemoveDuplicates(w, internal::kDuplicateTolerance * scale, &order, &unique)) {
      ++stats.deduplicated;
      return Hull(unique, method, scale, tolerance);
    }
    return Hull(w, method, scale, tolerance);
  }

  double Hull(const internal::WrenchesRef& w, EpsilonMethod method, double scale, double tolerance) {
    if (method == EpsilonMethod::kQhull) return Qhull(w, tolerance);
    ++stats.polytopes;
    double q = -1;
    const internal::PolytopeOutcome outcome = polytope.Run(w, scale, &q);
    stats.polytope_points += polytope.num_points();
    switch (outcome) {
      case internal::PolytopeOutcome::kClosed: return q > tolerance ? q : -1.0;
      case internal::PolytopeOutcome::kNotClosed: return -1;
      case internal::PolytopeOutcome::kInconsistent: break;
    }
    ++stats.fallbacks;
    return Qhull(w, tolerance);
  }
};

EpsilonEvaluator::EpsilonEvaluator() : scratch_(std::make_unique<Scratch>()) {}
EpsilonEvaluator::~EpsilonEvaluator() = default;
EpsilonEvaluator::EpsilonEvaluator(EpsilonEvaluator&&) noexcept = default;
EpsilonEvaluator& EpsilonEvaluator::operator=(EpsilonEvaluator&&) noexcept = default;

const EpsilonStats& EpsilonEvaluator::stats() const { return scratch_->stats; }
void EpsilonEvaluator::ResetStats() { scratch_->stats = EpsilonStats{}; }

double EpsilonEvaluator::Evaluate(const ContactMatrixRef& points, const ContactMatrixRef& normals,
                                  const Eigen::Vector3d& center, double rho, const EpsilonOptions& options) {
  CheckContacts(points, normals, center, rho, options);
  if (points.rows() < 2) {
    ++scratch_->stats.evaluations;
    ++scratch_->stats.too_few;
    return -1;
  }
  BuildWrenches(points, normals, center, rho, options, &scratch_->cosines, &scratch_->sines, &scratch_->wrenches);
  return scratch_->Run(scratch_->wrenches, options.method);
}

double EpsilonEvaluator::EvaluateWrenches(const Eigen::Ref<const WrenchMatrix>& wrenches, EpsilonMethod method) {
  BESTPICK_CHECK_ARG(wrenches.allFinite(), "wrenches must be finite");
  return scratch_->Run(wrenches, method);
}

WrenchMatrix ContactWrenches(const ContactMatrixRef& points, const ContactMatrixRef& normals,
                             const Eigen::Vector3d& center, double rho, const EpsilonOptions& options) {
  CheckContacts(points, normals, center, rho, options);
  std::vector<double> cosines, sines;
  WrenchMatrix w;
  BuildWrenches(points, normals, center, rho, options, &cosines, &sines, &w);
  return w;
}

double EpsilonQuality(const ContactMatrixRef& points, const ContactMatrixRef& normals, const Eigen::Vector3d& center,
                      double rho, const EpsilonOptions& options) {
  EpsilonEvaluator evaluator;
  return evaluator.Evaluate(points, normals, center, rho, options);
}

}  // namespace bestpick::quality
