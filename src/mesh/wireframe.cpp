#include "bestpick/mesh/wireframe.hpp"

#include <string>

#include "bestpick/core/error.hpp"

namespace bestpick::mesh {

Wireframe::Wireframe(std::vector<Segment> segments) : segments_(std::move(segments)) {
  for (size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (!s.a.allFinite() || !s.b.allFinite())
      throw InputError("wire-frame: segment " + std::to_string(i) + " has a non-finite end point");
    if (!(s.length() > 0)) throw InputError("wire-frame: segment " + std::to_string(i) + " has zero length");
  }
}

double Wireframe::total_length() const {
  double total = 0;
  for (const Segment& s : segments_) total += s.length();
  return total;
}

}  // namespace bestpick::mesh
