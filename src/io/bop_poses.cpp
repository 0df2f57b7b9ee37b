#include "bestpick/io/bop_poses.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string_view>

#include <Eigen/SVD>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {

// A results CSV holds every estimate of a whole dataset: tens of MB for the BOP test sets.
constexpr std::uintmax_t kMaxResultsBytes = std::uintmax_t{256} << 20;
constexpr const char* kResultsHeader = "scene_id,im_id,obj_id,score,R,t,time";

// R (row-major) and t [mm] as a pose in metres. `what_R` and `what_t` name the fields in messages.
Eigen::Isometry3d PoseFromBop(const Eigen::Matrix<double, 9, 1>& r, const Eigen::Vector3d& t_mm,
                              const std::string& what_R, const std::string& what_t) {
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.data());
  const double error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = R.determinant();
  if (!(error <= kBopRotationTolerance) || !(det > 0)) {
    throw InputError(what_R + ": expected a rotation (orthonormal within " +
                     internal::ShortNumber(kBopRotationTolerance) + ", determinant +1), got max |R^T R - I| = " +
                     internal::ShortNumber(error) + ", det = " + internal::ShortNumber(det));
  }
  if (t_mm.cwiseAbs().maxCoeff() < kBopMinTranslationMm) {
    throw InputError(what_t + ": t looks like metres (every component below " +
                     internal::ShortNumber(kBopMinTranslationMm) + " mm); BOP expects millimetres");
  }
  const Eigen::Vector3d t = 1e-3 * t_mm;
  if (!(t.cwiseAbs().maxCoeff() <= internal::kMaxCoordinate)) {
    throw InputError(what_t + ": expected a translation within 1 km (1e+06 mm), got a component of " +
                     internal::ShortNumber(t_mm.cwiseAbs().maxCoeff()) + " mm");
  }
  // The nearest rotation (polar decomposition), so that poses compose as rigid transforms downstream.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = svd.matrixU() * svd.matrixV().transpose();
  pose.translation() = t;
  return pose;
}

// An image id key: decimal digits (BOP writes "0", "12"; a padded "000012" is the same image).
int ImageId(const internal::JsonView& file, const std::string& key) {
  const bool digits = !key.empty() && key.size() <= 9 && key.find_first_not_of("0123456789") == std::string::npos;
  if (!digits)
    file.Fail("image ids (integers >= 0) as keys", Json(key).dump(-1, ' ', false, Json::error_handler_t::replace));
  return std::stoi(key);
}

// The root object of a per-image file, its entries in numeric order of id. A key given twice ("1" and "01") is
// one image given twice.
std::map<int, std::string> ImageKeys(const internal::JsonView& file) {
  if (!file.json().is_object()) file.Fail("an object of image ids");
  std::map<int, std::string> keys;
  for (auto it = file.json().begin(); it != file.json().end(); ++it) {
    const int id = ImageId(file, it.key());
    if (!keys.emplace(id, it.key()).second) file.Refuse("image id " + std::to_string(id) + " is given twice");
  }
  return keys;
}

// ---- the results CSV ----

// A byte of a field as a message shows it: printable ASCII, anything else '?' (a message is one line of text).
std::string Shown(std::string_view text) {
  constexpr std::size_t kMaxShown = 32;
  std::string out;
  for (const char c : text.substr(0, kMaxShown)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return text.size() > kMaxShown ? out + "..." : out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// One line of the CSV, its fields named in messages "<file>: line L, <field>: ...".
class CsvLine {
 public:
  CsvLine(const std::string& file, int line) : prefix_(file + ": line " + std::to_string(line)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw InputError(prefix_ + ", " + field + ": " + message);
  }
  [[noreturn]] void Fail(const std::string& message) const { throw InputError(prefix_ + ": " + message); }
  std::string where(const std::string& field) const { return prefix_ + ", " + field; }

  // A finite number; "nan" and "inf", which from_chars reads, are named as such.
  double Number(std::string_view token, const std::string& field) const {
    token = Trim(token);
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    double value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (token.empty() || error != std::errc() || end != token.data() + token.size())
      Fail(field, "expected a number, got '" + Shown(token) + "'");
    if (!std::isfinite(value)) Fail(field, "expected a finite number, got '" + Shown(token) + "'");
    return value;
  }

  int Id(std::string_view token, const std::string& field) const {
    token = Trim(token);
    int value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (token.empty() || error != std::errc() || end != token.data() + token.size() || value < 0)
      Fail(field, "expected an integer >= 0, got '" + Shown(token) + "'");
    return value;
  }

  // Exactly n numbers separated by spaces.
  template <int n>
  Eigen::Matrix<double, n, 1> Numbers(std::string_view text, const std::string& field) const {
    Eigen::Matrix<double, n, 1> out;
    int count = 0;
    std::size_t at = 0;
    while (true) {
      while (at < text.size() && (text[at] == ' ' || text[at] == '\t' || text[at] == '\r')) ++at;
      if (at == text.size()) break;
      std::size_t end = at;
      while (end < text.size() && text[end] != ' ' && text[end] != '\t' && text[end] != '\r') ++end;
      if (count < n) out[count] = Number(text.substr(at, end - at), field + "[" + std::to_string(count) + "]");
      ++count;
      at = end;
    }
    if (count != n)
      Fail(field, "expected " + std::to_string(n) + " numbers separated by spaces, got " + std::to_string(count));
    return out;
  }

 private:
  std::string prefix_;
};

}  // namespace

BopGroundTruth LoadBopGroundTruth(const std::string& path) {
  const Json json = internal::ReadJsonFile(path);
  const internal::JsonView file(json, path);
  BopGroundTruth truth;
  for (const auto& [id, key] : ImageKeys(file)) {
    const internal::JsonView image = file.field(key);
    const std::size_t n = image.array(std::numeric_limits<std::size_t>::max());
    std::vector<BopPose>& poses = truth[id];
    for (std::size_t i = 0; i < n; ++i) {
      const internal::JsonView instance = image.at(i);
      BopPose pose;
      pose.obj_id = instance.field("obj_id").integer(0, std::numeric_limits<int>::max());
      const internal::JsonView R = instance.field("cam_R_m2c"), t = instance.field("cam_t_m2c");
      pose.camera_from_model = PoseFromBop(R.vector(9), t.vector(3), R.where(), t.where());
      poses.push_back(pose);
    }
  }
  return truth;
}

BopVisibleFractions LoadBopVisibleFractions(const std::string& path) {
  const Json json = internal::ReadJsonFile(path);
  const internal::JsonView file(json, path);
  BopVisibleFractions fractions;
  for (const auto& [id, key] : ImageKeys(file)) {
    const internal::JsonView image = file.field(key);
    const std::size_t n = image.array(std::numeric_limits<std::size_t>::max());
    std::vector<double>& image_fractions = fractions[id];
    for (std::size_t i = 0; i < n; ++i) image_fractions.push_back(image.at(i).field("visib_fract").in_range(0, 1));
  }
  return fractions;
}

std::vector<BopEstimate> LoadBopResults(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxResultsBytes)
    throw InputError(path + ": " + std::to_string(size) + " bytes, above the limit of 256 MiB for a results file");
  const std::string text = ReadFile(path);
  std::vector<BopEstimate> estimates;
  std::size_t start = 0;
  for (int line = 1; start < text.size(); ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view row = Trim(std::string_view(text).substr(start, end - start));
    start = end + 1;
    // BOP's writer puts the header first; a blank line (the last newline, a CR-LF file's) holds nothing.
    if (row.empty() || (line == 1 && row == kResultsHeader)) continue;
    const CsvLine csv(path, line);
    std::string_view fields[7];
    int count = 0;
    for (std::size_t at = 0;; ++count) {
      const std::size_t comma = std::min(row.find(',', at), row.size());
      if (count < 7) fields[count] = row.substr(at, comma - at);
      if (comma == row.size()) break;
      at = comma + 1;
    }
    if (++count != 7)
      csv.Fail("expected 7 comma-separated fields (" + std::string(kResultsHeader) + "), got " + std::to_string(count));
    BopEstimate estimate;
    estimate.line = line;
    estimate.scene_id = csv.Id(fields[0], "scene_id");
    estimate.im_id = csv.Id(fields[1], "im_id");
    estimate.pose.obj_id = csv.Id(fields[2], "obj_id");
    estimate.score = csv.Number(fields[3], "score");
    const Eigen::Matrix<double, 9, 1> R = csv.Numbers<9>(fields[4], "R");
    const Eigen::Vector3d t = csv.Numbers<3>(fields[5], "t");
    estimate.pose.camera_from_model = PoseFromBop(R, t, csv.where("R"), csv.where("t"));
    estimate.time = csv.Number(fields[6], "time");
    estimates.push_back(estimate);
  }
  return estimates;
}

}  // namespace bestpick::io
