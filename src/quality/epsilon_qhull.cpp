// The reference epsilon quality: the full 6-D hull with reentrant qhull, never printing anything
// (docs/design-decisions.md, "The epsilon quality's fast path").
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bestpick/core/error.hpp"
#include "epsilon_internal.hpp"

// Last: qhull defines short macros (True, False, ...) that must not reach other headers.
#include <libqhull_r/qhull_ra.h>

namespace bestpick::quality::internal {

struct QhullEpsilon::Context {
  qhT qh;
  FILE* sink = nullptr;  // qhull's error and warning stream: /dev/null (or a scratch file), never stderr
};

QhullEpsilon::QhullEpsilon() : context_(new Context) {
  context_->sink = std::fopen("/dev/null", "w");
  if (!context_->sink) context_->sink = std::tmpfile();
  if (!context_->sink) {
    delete context_;
    BESTPICK_DEMAND(false, "cannot open /dev/null or a temporary file for qhull's messages");
  }
}

QhullEpsilon::~QhullEpsilon() {
  std::fclose(context_->sink);
  delete context_;
}

double QhullEpsilon::Evaluate(const WrenchesRef& w, double tolerance) {
  const int count = static_cast<int>(w.cols());
  points_.resize(6 * static_cast<size_t>(count));
  for (int j = 0; j < count; ++j)
    for (int k = 0; k < 6; ++k) points_[6 * j + k] = w(k, j);  // qhull may scale or reorder its input: a copy

  qhT* qh = &context_->qh;
  std::rewind(context_->sink);
  qh_zero(qh, context_->sink);
  char command[] = "qhull Qt";
  // outfile = NULL: no output is produced; qh_new_qhull traps qhull's errors itself (setjmp) and returns the code.
  const int code = qh_new_qhull(qh, 6, count, points_.data(), False, command, nullptr, context_->sink);
  double q = std::numeric_limits<double>::infinity();
  if (code == qh_ERRnone) {
    facetT* facet;
    FORALLfacets {
      const double distance = -facet->offset;  // outward unit normals: normal·x + offset = 0 on the facet
      if (!(distance > tolerance)) {
        q = -1;
        break;
      }
      q = std::min(q, distance);
    }
    if (!std::isfinite(q)) q = -1;
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, still_total = 0;
  qh_memfreeshort(qh, &still_long, &still_total);
  // Singular or imprecise input (flat, or nearly so beyond the rank test) is a degenerate grasp, not a failure.
  if (code == qh_ERRsingular || code == qh_ERRprec || code == qh_ERRtopology || code == qh_ERRwide) return -1;
  BESTPICK_DEMAND(code == qh_ERRnone, "qhull failed with exit code " + std::to_string(code));
  return q;
}

}  // namespace bestpick::quality::internal
