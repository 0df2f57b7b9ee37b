#include "bestpick/io/wireframe_json.hpp"

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/core/units.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {
constexpr const char* kWireframeFormat = "bestpick.wireframe";
constexpr int kWireframeVersion = 1;

mesh::Wireframe WireframeFromValue(const Json& json, const std::string& where) {
  const internal::JsonView j(json, where);
  j.RequireFormat(kWireframeFormat, kWireframeVersion);
  // "unit" is optional (metres by default), for wire-frames written by hand in the part's CAD unit.
  double scale = 1.0;
  if (j.has("unit")) {
    const internal::JsonView unit = j.field("unit");
    try {
      scale = UnitScale(unit.string());
    } catch (const InputError&) {
      unit.Fail("one of \"m\", \"cm\", \"mm\", \"inch\"");
    }
  }
  const internal::JsonView segments = j.field("segments");
  const std::size_t n = segments.array(static_cast<std::size_t>(mesh::kMaxWireframeSegments), 1);
  std::vector<mesh::Segment> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const internal::JsonView segment = segments.at(i);
    const mesh::Segment s{segment.field("a").point(scale), segment.field("b").point(scale)};
    // The Wireframe checks this too, but here the message can name the field.
    if (!(s.length() > 0)) segment.Fail("a segment of length > 0", "a = b");
    out.push_back(s);
  }
  try {
    return mesh::Wireframe(std::move(out));
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}
}  // namespace

mesh::Wireframe WireframeFromJson(const std::string& json_text, const std::string& where) {
  return WireframeFromValue(internal::ParseJson(json_text, where), where);
}

mesh::Wireframe LoadWireframe(const std::string& path) {
  return WireframeFromValue(internal::ReadJsonFile(path), path);
}

std::string WireframeToJson(const mesh::Wireframe& wireframe) {
  Json segments = Json::array();
  for (const auto& s : wireframe.segments())
    segments.push_back({{"a", internal::VectorToJson(s.a)}, {"b", internal::VectorToJson(s.b)}});
  return internal::DumpJson(
      {{"format", kWireframeFormat}, {"version", kWireframeVersion}, {"unit", "m"}, {"segments", segments}});
}

void SaveWireframe(const mesh::Wireframe& wireframe, const std::string& path) {
  WriteFileAtomic(path, WireframeToJson(wireframe));
}

}  // namespace bestpick::io
