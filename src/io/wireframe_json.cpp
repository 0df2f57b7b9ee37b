#include "bestpick/io/wireframe_json.hpp"

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/core/units.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {
constexpr const char* kFormat = "bestpick.wireframe";
constexpr int kVersion = 1;

mesh::Wireframe WireframeFromValue(const Json& j, const std::string& where) {
  internal::RequireFormat(j, kFormat, kVersion, where);
  const Json& segments = internal::RequireField(j, "segments", where);
  if (!segments.is_array() || segments.empty())
    throw InputError(internal::FieldPath(where, "segments") + ": expected a non-empty array of {\"a\", \"b\"}");
  // "unit" is optional (metres by default), for wire-frames written by hand in the part's CAD unit.
  double scale = 1.0;
  if (j.contains("unit")) {
    try {
      scale = UnitScale(internal::RequireString(j, "unit", where));
    } catch (const InputError& e) {
      throw InputError(internal::FieldPath(where, "unit") + ": " + e.what());
    }
  }
  std::vector<mesh::Segment> out;
  for (size_t i = 0; i < segments.size(); ++i) {
    const std::string at = where + ": segments[" + std::to_string(i) + "]";
    out.push_back({scale * internal::RequireVector(segments[i], "a", 3, at),
                   scale * internal::RequireVector(segments[i], "b", 3, at)});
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
  return internal::DumpJson({{"format", kFormat}, {"version", kVersion}, {"unit", "m"}, {"segments", segments}});
}

void SaveWireframe(const mesh::Wireframe& wireframe, const std::string& path) {
  WriteFileAtomic(path, WireframeToJson(wireframe));
}

}  // namespace bestpick::io
