// The 3-D convex hull through reentrant qhull, never printing anything (as the reference epsilon quality does).
#include <cstdio>
#include <string>

#include "bestpick/core/error.hpp"
#include "convex_hull_internal.hpp"

// Last: qhull defines short macros (True, False, ...) that must not reach other headers.
#include <libqhull_r/qhull_ra.h>

namespace bestpick::mesh::internal {

std::vector<HullTriangle> ConvexHullTriangles(const std::vector<Eigen::Vector3d>& points, const char* what) {
  const std::string flat = std::string(what) + ": the part is flat (its vertices span no volume), expected a solid";
  if (points.size() < 4) throw InputError(flat);
  std::vector<coordT> coordinates(3 * points.size());
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) coordinates[3 * i + k] = points[i](k);

  // qhull reports errors on this stream; /dev/null (or a scratch file) keeps stderr clean.
  FILE* sink = std::fopen("/dev/null", "w");
  if (!sink) sink = std::tmpfile();
  BESTPICK_DEMAND(sink != nullptr, "cannot open /dev/null or a temporary file for qhull's messages");

  qhT context;
  qhT* qh = &context;
  qh_zero(qh, sink);
  char command[] = "qhull Qt";
  // outfile = NULL: nothing is printed; qh_new_qhull traps qhull's errors (setjmp) and returns the code.
  const int code =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False, command, nullptr, sink);
  std::vector<HullTriangle> triangles;
  if (code == qh_ERRnone) {
    facetT* facet;
    FORALLfacets {
      HullTriangle t;
      int n = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        if (n < 3) t.corners[n] = qh_pointid(qh, vertex->point);
        ++n;
      }
      if (n != 3) {  // "Qt" leaves only triangles; anything else is a qhull surprise, reported below
        triangles.clear();
        break;
      }
      for (int k = 0; k < 3; ++k) t.normal(k) = facet->normal[k];
      t.offset = -facet->offset;  // qhull's plane: normal · x + offset = 0
      triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, still_total = 0;
  qh_memfreeshort(qh, &still_long, &still_total);
  std::fclose(sink);

  // A flat or nearly flat point set (within qhull's roundoff) is the user's input, not a bug.
  if (code == qh_ERRsingular || code == qh_ERRprec || code == qh_ERRtopology || code == qh_ERRwide)
    throw InputError(flat);
  BESTPICK_DEMAND(code == qh_ERRnone, "qhull failed with exit code " + std::to_string(code));
  BESTPICK_DEMAND(triangles.size() >= 4, "qhull returned a hull that is not a closed triangulation");
  return triangles;
}

}  // namespace bestpick::mesh::internal
