#pragma once
// JSON for the modules' file formats (nlohmann::json stays out of the public headers).
//
// Reading has two halves. ParseJson/ReadJsonFile turn text into a Json value, and every way that can fail (a syntax
// error, invalid UTF-8, a number beyond a double, nesting, size) into an InputError
// "<file>: line L, column C: <reason>" (or "<file>: <path>: ..." where the field is known). JsonView then walks the
// value: it carries the file and the field path, and every getter checks type, size and range first, so that every
// message has one form, "<file>: <path>: expected <what>, got <what was found>", e.g.
// "grasps.json: grasps[3].pose.quaternion: expected 4 numbers, got 3".

#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/short_number_internal.hpp"

namespace bestpick::internal {

using Json = nlohmann::ordered_json;  // keeps fields in the order written

/// Deepest nesting of arrays and objects in a file. bestpick's formats need 6 levels; the limit keeps code that
/// recurses over a value (dump, copy, destruction) far from the end of the stack.
inline constexpr int kMaxJsonDepth = 64;
/// Largest JSON file read, 256 MiB: a grasp set of 100 000 grasps is about 150 MB. The parsed value takes up to ~10
/// times the text's size in memory, so a larger file is refused before it is parsed.
inline constexpr std::int64_t kMaxJsonFileBytes = std::int64_t{256} << 20;
/// Largest coordinate or length a file may hold: 1 km, in metres after the file's unit. A bin-picking cell is a few
/// metres across; beyond this a value is a typo or a fuzzed file, and it would size grids and images downstream.
inline constexpr double kMaxCoordinate = 1e3;

/// Parses JSON text; `where` names its origin (a path) in the error.
/// \throws InputError "<where>: line L, column C: <reason>" for a syntax error or invalid UTF-8, nesting deeper
///         than kMaxJsonDepth, or a number beyond a double (named by its field path)
Json ParseJson(const std::string& text, const std::string& where);
/// Reads and parses a JSON file. \throws InputError as ParseJson, or for a file above kMaxJsonFileBytes
Json ReadJsonFile(const std::string& path);
/// Pretty-printed text with a final newline (doubles printed round-trip exactly).
std::string DumpJson(const Json& json);

Json PoseToJsonValue(const Eigen::Isometry3d& pose);
Json VectorToJson(const Eigen::Vector3d& v);

/// A JSON value with its file and field path. A view of a missing field is valid: its getters say so.
/// The Json it views must outlive it.
class JsonView {
 public:
  /// The root of a document; `file` names it in messages.
  JsonView(const Json& root, std::string file);

  /// The member `key` of this object (possibly missing). \throws InputError unless this is an object
  JsonView field(const std::string& key) const;
  /// True when this is an object with the member `key`.
  bool has(const std::string& key) const;
  /// Element i of this array (the caller checked the size with array()).
  JsonView at(std::size_t i) const;
  /// Checks that this is an array of min_size..max_size elements and returns its size.
  std::size_t array(std::size_t max_size, std::size_t min_size = 0) const;

  double number() const;                        ///< a finite number
  double positive() const;                      ///< a finite number > 0
  double in_range(double lo, double hi) const;  ///< a number in [lo, hi]
  /// A length > 0 of at most kMaxCoordinate metres, the file's value times `scale` (metres per file unit).
  double length(double scale = 1.0) const;
  /// A coordinate of magnitude at most kMaxCoordinate metres, the file's value times `scale`.
  double coordinate(double scale = 1.0) const;
  int integer(int lo, int hi) const;  ///< an integer in lo..hi
  std::int64_t count() const;         ///< an integer >= 0
  bool boolean() const;
  std::string string() const;
  /// An array of exactly n finite numbers.
  Eigen::VectorXd vector(int n) const;
  /// An array of 3 coordinates (see coordinate()), in metres.
  Eigen::Vector3d point(double scale = 1.0) const;
  /// A pose {"position": [3], "quaternion": [x, y, z, w]} (docs/concepts.md, "Frames and poses"), the position
  /// within kMaxCoordinate.
  Eigen::Isometry3d pose() const;
  /// Checks the `format` and `version` fields of a versioned file.
  void RequireFormat(const std::string& format, int version) const;

  bool missing() const { return value_ == nullptr; }
  /// The value (missing() must be false).
  const Json& json() const { return *value_; }
  const std::string& file() const { return file_; }
  /// "grasps[3].pose"; "" at the root.
  const std::string& path() const { return path_; }

  /// Throws "<file>: <path>: expected <expected>, got <this value>".
  [[noreturn]] void Fail(const std::string& expected) const;
  /// Throws "<file>: <path>: expected <expected>, got <got>".
  [[noreturn]] void Fail(const std::string& expected, const std::string& got) const;
  /// Throws "<file>: <path>: <message>" (for refusals that do not fit "expected …, got …").
  [[noreturn]] void Refuse(const std::string& message) const;
  /// "<file>: <path>", the prefix of this value's messages.
  std::string where() const;

 private:
  JsonView(const Json* value, std::string file, std::string path);

  const Json* value_;  // null: a missing field
  std::string file_;
  std::string path_;
};

/// A short, one-line description of a value for "got …" ("3", "\"abc\"", "an array of 2", "an object", …).
std::string DescribeJson(const Json& value);

}  // namespace bestpick::internal
