#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>
#include <system_error>
#include <utility>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"
#include "core/json_internal.hpp"

namespace bestpick::internal {

namespace {

// "%g" of a bound, for messages ("1000", "1e+06").
// "line L, column C" of a byte offset; the column counts characters (UTF-8 lead bytes), not bytes.
std::string Location(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's messages read "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error while
// parsing value - <problem>[; last read: '<token>'][; expected <token kind>]". The user needs the problem and what
// was expected, not the exception's name or the echo of the input (which may hold the very bytes that are not
// valid UTF-8).
std::string ShortReason(const std::string& what) {
  const std::size_t dash = what.find(" - ");
  if (dash == std::string::npos) return "not valid JSON";
  std::string rest = what.substr(dash + 3);
  // The "expected" part names one of nlohmann's token kinds; it is matched from the end, past any echoed token.
  std::string expected;
  const std::size_t e = rest.rfind("; expected ");
  const std::string kinds[] = {
      "true literal", "false literal", "null literal", "string literal", "number literal",        "'['", "'{'", "']'",
      "'}'",          "':'",           "','",          "end of input",   "'[', '{', or a literal"};
  for (const std::string& kind : kinds) {
    if (e != std::string::npos && rest.compare(e + 11, std::string::npos, kind) == 0) {
      expected = kind;
      rest.erase(e);
      break;
    }
  }
  std::string reason = rest.substr(0, rest.find("; last read"));
  if (reason.find("UTF-8") != std::string::npos) return "invalid UTF-8 in a string";
  if (reason.find("missing closing quote") != std::string::npos) return "unexpected end of file in a string";
  if (reason == "invalid literal") reason = "not a JSON value";
  if (!expected.empty()) reason += ", expected " + expected;
  for (std::size_t at; (at = reason.find("end of input")) != std::string::npos;) reason.replace(at, 12, "end of file");
  return reason;
}

// The first byte outside strings where arrays and objects nest deeper than kMaxJsonDepth, or npos. Checked before
// nlohmann sees the text. Exact for valid JSON; for invalid JSON it may flag a depth the parser would have refused
// anyway.
std::size_t TooDeep(const std::string& text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // an escaped character cannot end the string
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::string::npos;
}

std::string KeyPath(const std::string& path, const std::string& key) {
  bool plain = !key.empty() && !std::isdigit(static_cast<unsigned char>(key[0]));
  for (const char c : key) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  // An unusual key is written as a quoted string, so that the path stays one unambiguous line.
  if (!plain) return path + "[" + Json(key).dump(-1, ' ', false, Json::error_handler_t::replace) + "]";
  return path.empty() ? key : path + "." + key;
}

// nlohmann's SAX events building the value, as its own DOM parser does, while knowing where in the document each
// value goes: a number beyond a double is then refused with its field path, not a byte offset.
class Builder {
 public:
  explicit Builder(const std::string& text, const std::string& where) : text_(text), where_(where) {}

  Json root;
  std::string error;  // set when parsing failed

  bool null() { return Add(nullptr); }
  bool boolean(bool value) { return Add(value); }
  bool number_integer(Json::number_integer_t value) { return Add(value); }
  bool number_unsigned(Json::number_unsigned_t value) { return Add(value); }
  bool number_float(Json::number_float_t value, const std::string&) { return Add(value); }
  bool string(std::string& value) { return Add(std::move(value)); }
  bool binary(Json::binary_t&) { return false; }  // JSON text has no binary values
  bool start_object(std::size_t) { return Open(Json::object()); }
  bool key(std::string& key) {
    keys_.back() = std::move(key);
    return true;
  }
  bool end_object() { return Close(); }
  bool start_array(std::size_t) { return Open(Json::array()); }
  bool end_array() { return Close(); }

  bool parse_error(std::size_t position, const std::string& token, const Json::exception& e) {
    // `position` counts the bytes read, up to the end of the offending token.
    const std::size_t start = token.size() <= position ? position - token.size() : 0;
    const std::string path = Path();
    if (e.id == 406 && !path.empty()) {  // out_of_range.406: a number that overflows a double
      error = where_ + ": " + path + ": expected a finite number, got " + token;
    } else if (e.id == 406) {
      error = where_ + ": " + Location(text_, start) + ": number " + token + " is beyond the range of a double";
    } else {
      std::string reason = ShortReason(e.what());
      // A file cut inside a number or a literal ("0.", "tr") is truncated, whatever the lexer says of the token.
      if (position > text_.size() && reason.rfind("unexpected end of file", 0) != 0) reason = "unexpected end of file";
      // The place of the last byte read, but a misplaced string is shown where it starts. (nlohmann's token text
      // is that of the string alone, but may hold earlier bytes for other tokens.)
      const bool string_token = reason.rfind("unexpected string", 0) == 0 && !token.empty() && token[0] == '"';
      error = where_ + ": " + Location(text_, string_token ? start : (position > 0 ? position - 1 : 0)) + ": " + reason;
    }
    return false;
  }

 private:
  // Where the next value goes. The pointers stay valid: a container's parent gets no new member while it is open.
  Json* Slot() {
    if (open_.empty()) return &root;
    Json& parent = *open_.back();
    if (parent.is_array()) {
      parent.push_back(nullptr);
      return &parent.back();
    }
    return &parent[keys_.back()];
  }
  template <typename T>
  bool Add(T&& value) {
    *Slot() = std::forward<T>(value);
    return true;
  }
  bool Open(Json&& empty) {
    Json* slot = Slot();
    *slot = std::move(empty);
    open_.push_back(slot);
    keys_.emplace_back();
    return true;
  }
  bool Close() {
    open_.pop_back();
    keys_.pop_back();
    return true;
  }
  // The field path of the value being read.
  std::string Path() const {
    std::string path;
    for (std::size_t i = 0; i < open_.size(); ++i) {
      if (open_[i]->is_array()) {
        // An open child is already a member of its parent; the value being read is not yet.
        const std::size_t index = open_[i]->size() - (i + 1 < open_.size() ? 1 : 0);
        path += "[" + std::to_string(index) + "]";
      } else {
        path = KeyPath(path, keys_[i]);
      }
    }
    return path;
  }

  const std::string& text_;
  const std::string& where_;
  std::vector<Json*> open_;        // the open arrays and objects, innermost last
  std::vector<std::string> keys_;  // per open object, the key of the member being read
};

std::string Plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

Json ParseJson(const std::string& text, const std::string& where) {
  const std::size_t deep = TooDeep(text);
  if (deep != std::string::npos)
    throw InputError(where + ": " + Location(text, deep) + ": arrays and objects nested deeper than " +
                     std::to_string(kMaxJsonDepth) + " levels");
  Builder builder(text, where);
  try {
    if (!Json::sax_parse(text, &builder) && builder.error.empty()) builder.error = where + ": not valid JSON";
  } catch (const std::bad_alloc&) {
    // A file below kMaxJsonFileBytes should not get here; text given in memory may.
    throw InputError(where + ": too large to parse in memory (" + std::to_string(text.size()) + " bytes)");
  } catch (const Json::exception& e) {
    // sax_parse reports its errors through Builder::parse_error; anything else is still the text's fault.
    throw InputError(where + ": not valid JSON (" + ShortReason(e.what()) + ")");
  }
  if (!builder.error.empty()) throw InputError(builder.error);
  return std::move(builder.root);
}

Json ReadJsonFile(const std::string& path) {
  const std::string limit = "above the limit of " + std::to_string(kMaxJsonFileBytes >> 20) + " MiB for a JSON file";
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (!error && size > static_cast<std::uintmax_t>(kMaxJsonFileBytes))
    throw InputError(path + ": " + std::to_string(size) + " bytes, " + limit);
  // Not a regular file: ReadFile's messages for a missing file or a folder. A device or a pipe (/dev/zero,
  // <(...)) has no size to check first: it is read below, up to one byte more than the limit.
  if (error && !std::filesystem::exists(path, error)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, error)) throw InputError(path + ": is a directory, expected a file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw InputError(path + ": cannot open for reading: " + std::strerror(errno));
  std::string text;
  std::vector<char> buffer(1 << 20);
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), file.get())) > 0;) {
    text.append(buffer.data(), n);
    if (text.size() > static_cast<std::size_t>(kMaxJsonFileBytes)) throw InputError(path + ": " + limit);
  }
  if (std::ferror(file.get())) throw InputError(path + ": read failed");
  return ParseJson(text, path);
}

std::string DumpJson(const Json& json) { return json.dump(2) + "\n"; }

Json VectorToJson(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json PoseToJsonValue(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  return Json{{"position", VectorToJson(pose.translation())},
              {"quaternion", Json::array({q.x(), q.y(), q.z(), q.w()})}};
}

std::string DescribeJson(const Json& value) {
  constexpr std::size_t kMaxShown = 40;  // characters of a string shown in a message
  switch (value.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return value.get<bool>() ? "true" : "false";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return value.dump();
    case Json::value_t::string: {
      std::string s = value.get<std::string>();
      if (s.size() > kMaxShown) s = s.substr(0, kMaxShown) + "...";
      // Escaped, so that a newline in the value cannot break the message's one line.
      return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
    }
    case Json::value_t::array: return "an array of " + std::to_string(value.size());
    case Json::value_t::object: return "an object";
    default: return "a binary value";
  }
}

// ---- JsonView ----

JsonView::JsonView(const Json& root, std::string file) : value_(&root), file_(std::move(file)) {}

JsonView::JsonView(const Json* value, std::string file, std::string path)
    : value_(value), file_(std::move(file)), path_(std::move(path)) {}

std::string JsonView::where() const { return path_.empty() ? file_ : file_ + ": " + path_; }

void JsonView::Fail(const std::string& expected) const {
  Fail(expected, missing() ? "nothing (the field is missing)" : DescribeJson(*value_));
}

void JsonView::Fail(const std::string& expected, const std::string& got) const {
  throw InputError(where() + ": expected " + expected + ", got " + got);
}

void JsonView::Refuse(const std::string& message) const { throw InputError(where() + ": " + message); }

JsonView JsonView::field(const std::string& key) const {
  if (missing() || !value_->is_object()) Fail("an object with a field '" + key + "'");
  const auto it = value_->find(key);
  return JsonView(it == value_->end() ? nullptr : &*it, file_, KeyPath(path_, key));
}

bool JsonView::has(const std::string& key) const { return !missing() && value_->is_object() && value_->contains(key); }

JsonView JsonView::at(std::size_t i) const {
  BESTPICK_DEMAND(!missing() && value_->is_array() && i < value_->size(), "JsonView::at out of range");
  return JsonView(&(*value_)[i], file_, path_ + "[" + std::to_string(i) + "]");
}

std::size_t JsonView::array(std::size_t max_size, std::size_t min_size) const {
  if (missing() || !value_->is_array()) Fail(min_size > 0 ? "a non-empty array" : "an array");
  const std::size_t n = value_->size();
  if (n >= min_size && n <= max_size) return n;
  if (n == 0) Fail("a non-empty array", "an empty one");
  if (min_size == max_size) Fail("an array of " + std::to_string(min_size), std::to_string(n));
  if (max_size == std::numeric_limits<std::size_t>::max())
    Fail("an array of at least " + std::to_string(min_size), std::to_string(n));
  Fail("an array of " + std::to_string(min_size) + " to " + std::to_string(max_size), std::to_string(n));
}

double JsonView::number() const {
  if (missing() || !value_->is_number()) Fail("a number");
  const double x = value_->get<double>();
  if (!std::isfinite(x)) Fail("a finite number");
  return x;
}

double JsonView::positive() const {
  if (missing() || !value_->is_number()) Fail("a number > 0");
  const double x = number();
  if (!(x > 0)) Fail("a number > 0");
  return x;
}

double JsonView::in_range(double lo, double hi) const {
  const std::string expected = "a number in [" + ShortNumber(lo) + ", " + ShortNumber(hi) + "]";
  if (missing() || !value_->is_number()) Fail(expected);
  const double x = number();
  if (!(x >= lo && x <= hi)) Fail(expected);
  return x;
}

double JsonView::length(double scale) const {
  // The bound in the file's unit, so that the message speaks the file's language.
  const std::string expected =
      "a length > 0 and at most " + ShortNumber(kMaxCoordinate / scale) + (scale == 1.0 ? " m" : " (1 km)");
  if (missing() || !value_->is_number()) Fail(expected);
  const double x = number() * scale;
  if (!(x > 0 && x <= kMaxCoordinate)) Fail(expected);
  return x;
}

double JsonView::coordinate(double scale) const {
  const std::string expected =
      "a coordinate within +-" + ShortNumber(kMaxCoordinate / scale) + (scale == 1.0 ? " m" : " (1 km)");
  if (missing() || !value_->is_number()) Fail(expected);
  const double x = number() * scale;
  if (!(std::abs(x) <= kMaxCoordinate)) Fail(expected);
  return x;
}

int JsonView::integer(int lo, int hi) const {
  const std::string expected = "an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
  // A literal beyond 64 bits is parsed as a float (2^64 = 1.8446744073709552e+19) and refused here as a non-integer.
  if (missing() || !value_->is_number_integer()) Fail(expected);
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi) || (lo > 0 && u < static_cast<std::uint64_t>(lo))) Fail(expected);
    return static_cast<int>(u);
  }
  const auto i = value_->get<std::int64_t>();
  if (i < lo || i > hi) Fail(expected);
  return static_cast<int>(i);
}

std::int64_t JsonView::count() const {
  const std::string expected = "a count (an integer >= 0)";
  if (missing() || !value_->is_number_integer()) Fail(expected);
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) Fail(expected);
    return static_cast<std::int64_t>(u);
  }
  const auto i = value_->get<std::int64_t>();
  if (i < 0) Fail(expected);
  return i;
}

bool JsonView::boolean() const {
  if (missing() || !value_->is_boolean()) Fail("true or false");
  return value_->get<bool>();
}

std::string JsonView::string() const {
  if (missing() || !value_->is_string()) Fail("a string");
  return value_->get<std::string>();
}

Eigen::VectorXd JsonView::vector(int n) const {
  const std::string expected = Plural(static_cast<std::size_t>(n), "number", "numbers");
  if (missing() || !value_->is_array()) Fail(expected);
  if (value_->size() != static_cast<std::size_t>(n)) Fail(expected, std::to_string(value_->size()));
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = at(static_cast<std::size_t>(i)).number();
  return v;
}

Eigen::Vector3d JsonView::point(double scale) const {
  if (missing() || !value_->is_array()) Fail("3 coordinates");
  if (value_->size() != 3) Fail("3 coordinates", std::to_string(value_->size()));
  return {at(0).coordinate(scale), at(1).coordinate(scale), at(2).coordinate(scale)};
}

Eigen::Isometry3d JsonView::pose() const {
  const Eigen::Vector3d position = field("position").point();
  const JsonView q = field("quaternion");
  const Eigen::Vector4d quaternion = q.vector(4);
  if (quaternion.norm() < 1e-6)
    q.Fail("a quaternion [x, y, z, w] of non-zero norm", "norm " + ShortNumber(quaternion.norm()));
  return PoseFromPositionQuaternion(position, quaternion, where());
}

void JsonView::RequireFormat(const std::string& format, int version) const {
  const JsonView f = field("format");
  if (f.string() != format) f.Fail("\"" + format + "\"");
  const JsonView v = field("version");
  if (v.missing() || !v.json().is_number_integer() || v.json() != version)
    v.Fail(std::to_string(version) + " (the version this bestpick reads)");
}

}  // namespace bestpick::internal
