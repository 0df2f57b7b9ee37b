#include "bestpick/mesh/wireframe.hpp"

#include <string>

#include "bestpick/core/error.hpp"

namespace bestpick::mesh {

Wireframe::Wireframe(std::vector<Segment> segments) : segments_(std::move(segments)) {
  if (segments_.size() > static_cast<size_t>(kMaxWireframeSegments))
    throw InputError("wire-frame: " + std::to_string(segments_.size()) + " segments, more than the limit of " +
                     std::to_string(kMaxWireframeSegments));
  for (size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (!s.a.allFinite() || !s.b.allFinite())
      throw InputError("wire-frame: segment " + std::to_string(i) + " has a non-finite end point");
    if (s.a.cwiseAbs().maxCoeff() > kMaxWireframeCoordinate || s.b.cwiseAbs().maxCoeff() > kMaxWireframeCoordinate)
      throw InputError("wire-frame: segment " + std::to_string(i) +
                       " has an end point farther than 1 km from the "
                       "part frame's origin (is the wire-frame in metres?)");
    if (!(s.length() > 0)) throw InputError("wire-frame: segment " + std::to_string(i) + " has zero length");
  }
}

double Wireframe::total_length() const {
  double total = 0;
  for (const Segment& s : segments_) total += s.length();
  return total;
}

}  // namespace bestpick::mesh
