#pragma once
// JSON helpers shared by the modules' file formats (nlohmann::json stays out of the public headers).
// Every getter names the file and the field path in its InputError.

#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace bestpick::internal {

using Json = nlohmann::ordered_json;  // keeps fields in the order written

/// Parses JSON text; `where` names its origin (a path) in the error.
Json ParseJson(const std::string& text, const std::string& where);
/// Reads and parses a JSON file.
Json ReadJsonFile(const std::string& path);
/// Pretty-printed text with a final newline (doubles printed round-trip exactly).
std::string DumpJson(const Json& json);

/// `where.key`: the path of a field for error messages.
std::string FieldPath(const std::string& where, const std::string& key);

const Json& RequireField(const Json& object, const std::string& key, const std::string& where);
double RequireNumber(const Json& object, const std::string& key, const std::string& where);
/// A finite number > 0.
double RequirePositive(const Json& object, const std::string& key, const std::string& where);
int RequireInt(const Json& object, const std::string& key, const std::string& where);
std::string RequireString(const Json& object, const std::string& key, const std::string& where);
/// An array of exactly n finite numbers.
Eigen::VectorXd RequireVector(const Json& object, const std::string& key, int n, const std::string& where);
/// Checks `format` and `version` fields of a versioned file.
void RequireFormat(const Json& object, const std::string& format, int version, const std::string& where);

/// A pose object {"position": [3], "quaternion": [4]} (DESIGN §3).
Eigen::Isometry3d ParsePose(const Json& value, const std::string& where);
Json PoseToJsonValue(const Eigen::Isometry3d& pose);
Json VectorToJson(const Eigen::Vector3d& v);

}  // namespace bestpick::internal
