#include <cmath>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/core/pose.hpp"
#include "core/json_internal.hpp"

namespace bestpick::internal {

Json ParseJson(const std::string& text, const std::string& where) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(where + ": not valid JSON (" + e.what() + ")");
  }
}

Json ReadJsonFile(const std::string& path) { return ParseJson(ReadFile(path), path); }

std::string DumpJson(const Json& json) { return json.dump(2) + "\n"; }

std::string FieldPath(const std::string& where, const std::string& key) { return where + ": field '" + key + "'"; }

const Json& RequireField(const Json& object, const std::string& key, const std::string& where) {
  if (!object.is_object()) throw InputError(where + ": expected a JSON object, got " + object.type_name());
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(FieldPath(where, key) + " is missing");
  return *it;
}

double RequireNumber(const Json& object, const std::string& key, const std::string& where) {
  const Json& value = RequireField(object, key, where);
  if (!value.is_number()) throw InputError(FieldPath(where, key) + ": expected a number, got " + value.type_name());
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw InputError(FieldPath(where, key) + ": expected a finite number");
  return x;
}

double RequirePositive(const Json& object, const std::string& key, const std::string& where) {
  const double x = RequireNumber(object, key, where);
  if (!(x > 0)) throw InputError(FieldPath(where, key) + ": expected a number > 0, got " + std::to_string(x));
  return x;
}

int RequireInt(const Json& object, const std::string& key, const std::string& where) {
  const Json& value = RequireField(object, key, where);
  if (!value.is_number_integer())
    throw InputError(FieldPath(where, key) + ": expected an integer, got " + value.dump());
  return value.get<int>();
}

std::string RequireString(const Json& object, const std::string& key, const std::string& where) {
  const Json& value = RequireField(object, key, where);
  if (!value.is_string()) throw InputError(FieldPath(where, key) + ": expected a string, got " + value.type_name());
  return value.get<std::string>();
}

Eigen::VectorXd RequireVector(const Json& object, const std::string& key, int n, const std::string& where) {
  const Json& value = RequireField(object, key, where);
  const std::string expected = "expected an array of " + std::to_string(n) + " finite numbers";
  if (!value.is_array() || static_cast<int>(value.size()) != n)
    throw InputError(FieldPath(where, key) + ": " + expected + ", got " + value.dump());
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    if (!value[i].is_number()) throw InputError(FieldPath(where, key) + ": " + expected + ", got " + value.dump());
    v[i] = value[i].get<double>();
    if (!std::isfinite(v[i])) throw InputError(FieldPath(where, key) + ": " + expected);
  }
  return v;
}

void RequireFormat(const Json& object, const std::string& format, int version, const std::string& where) {
  const std::string got = RequireString(object, "format", where);
  if (got != format) throw InputError(FieldPath(where, "format") + ": expected '" + format + "', got '" + got + "'");
  const int got_version = RequireInt(object, "version", where);
  if (got_version != version)
    throw InputError(FieldPath(where, "version") + ": this bestpick reads version " + std::to_string(version) +
                     ", the file has version " + std::to_string(got_version));
}

Eigen::Isometry3d ParsePose(const Json& value, const std::string& where) {
  const Eigen::Vector3d position = RequireVector(value, "position", 3, where);
  const Eigen::Vector4d quaternion = RequireVector(value, "quaternion", 4, where);
  return PoseFromPositionQuaternion(position, quaternion, where);
}

Json VectorToJson(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json PoseToJsonValue(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  return Json{{"position", VectorToJson(pose.translation())}, {"quaternion", Json::array({q.x(), q.y(), q.z(), q.w()})}};
}

}  // namespace bestpick::internal
