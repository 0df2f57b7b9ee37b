#include "bestpick/io/stereo_calibration.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "core/child_process_internal.hpp"

namespace bestpick::io {
namespace {

// A calibration is a few matrices: a larger file is not one, and OpenCV's parser would read all of it.
constexpr std::uintmax_t kMaxCalibrationBytes = 1 << 20;
constexpr int kMaxMatrixSide = 16;
constexpr std::size_t kRememberedCalibrations = 16;
// OpenCV's FileStorage parser is not hardened (a damaged file made it dereference null under the fuzzer), so it runs
// in a child process (core/child_process_internal.hpp) that sends back the entries as plain numbers; every check
// runs here, in the caller's process. A 1 MiB file parses in milliseconds and a few megabytes.
constexpr unsigned kParseSeconds = 10;
constexpr unsigned long kParseMemoryBytes = 1ul << 30;
const char* const kMatrixNames[] = {"K1", "D1", "K2", "D2", "R", "T", "Q"};
const char* const kSizeNames[] = {"image_width", "image_height"};

std::string OneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

/// One entry of the file as the child saw it.
struct ParsedEntry {
  enum State : char {
    kAbsent = 'a',
    kNotAMatrix = 'n',
    kTooLarge = 'l',
    kMatrix = 'm',
    kInteger = 'i',
    kNotAnInteger = 'x'
  };
  State state = kAbsent;
  int rows = 0, cols = 0;      // the matrix's, or the declared size when too large
  std::vector<double> values;  // row-major; an integer's value alone
};

/// The file's entries by name, in the order of kMatrixNames then kSizeNames.
using ParsedFile = std::vector<ParsedEntry>;

// The wire format (child to parent): kParsed, then per entry its state byte, then for a matrix or a too-large one
// two int32 (rows, cols), then for a matrix rows × cols doubles; for an integer one int32. Or kRefused and a message.
constexpr char kParsed = 'P', kRefused = 'E';

template <typename T>
void Append(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// Runs in the child.
std::string ParseToBytes(const std::string& path) {
  try {
    cv::FileStorage fs;
    if (!fs.open(path, cv::FileStorage::READ)) return kRefused + path + ": not an OpenCV FileStorage file";
    std::string out(1, kParsed);
    for (const char* name : kMatrixNames) {
      const cv::FileNode node = fs[name];
      if (node.empty()) {
        out += ParsedEntry::kAbsent;
        continue;
      }
      // The declared size first: OpenCV allocates rows × cols before it reads the data (the fuzzer's 17 GB).
      const cv::FileNode node_rows = node.isMap() ? node["rows"] : cv::FileNode(),
                         node_cols = node.isMap() ? node["cols"] : cv::FileNode();
      const int rows = node_rows.isInt() ? static_cast<int>(node_rows) : -1;
      const int cols = node_cols.isInt() ? static_cast<int>(node_cols) : -1;
      if (!node.isMap()) {
        out += ParsedEntry::kNotAMatrix;
        continue;
      }
      if (rows < 1 || cols < 1 || rows > kMaxMatrixSide || cols > kMaxMatrixSide) {
        out += ParsedEntry::kTooLarge;
        Append<std::int32_t>(out, rows);
        Append<std::int32_t>(out, cols);
        continue;
      }
      cv::Mat m;
      try {
        node >> m;
      } catch (const cv::Exception&) {
        m = cv::Mat();
      }
      if (m.empty() || m.channels() != 1 || m.rows > kMaxMatrixSide || m.cols > kMaxMatrixSide) {
        out += ParsedEntry::kNotAMatrix;
        continue;
      }
      m.convertTo(m, CV_64F);
      out += ParsedEntry::kMatrix;
      Append<std::int32_t>(out, m.rows);
      Append<std::int32_t>(out, m.cols);
      for (int r = 0; r < m.rows; ++r)
        for (int c = 0; c < m.cols; ++c) Append<double>(out, m.at<double>(r, c));
    }
    for (const char* name : kSizeNames) {
      const cv::FileNode node = fs[name];
      if (node.empty()) {
        out += ParsedEntry::kAbsent;
        continue;
      }
      if (!node.isInt()) {  // present but not a number of pixels: a typing error, never the scene's size instead
        out += ParsedEntry::kNotAnInteger;
        continue;
      }
      out += ParsedEntry::kInteger;
      Append<std::int32_t>(out, static_cast<int>(node));
    }
    return out;
  } catch (const cv::Exception& e) {
    // e.what() carries OpenCV's source file and function over several lines; e.err is the reason alone.
    return kRefused + path + ": not a readable OpenCV FileStorage file (" + OneLine(e.err) + ")";
  } catch (const std::exception&) {
    // OpenCV's parser throws more than cv::Exception on a damaged file (a std::length_error was seen by the fuzzer).
    return kRefused + path + ": not a readable OpenCV FileStorage file";
  }
}

// Reads the child's answer; it comes from our own code, but its sizes are still checked before they are used.
class AnswerReader {
 public:
  explicit AnswerReader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T Next() {
    T value{};
    if (position_ + sizeof value > bytes_.size()) throw std::out_of_range("the answer was cut short");
    std::memcpy(&value, bytes_.data() + position_, sizeof value);
    position_ += sizeof value;
    return value;
  }
  bool AtEnd() const { return position_ == bytes_.size(); }

 private:
  const std::string& bytes_;
  size_t position_ = 1;  // after the status byte
};

ParsedFile ParseInChild(const std::string& path) {
  const std::string unreadable = path + ": not a readable OpenCV FileStorage file: OpenCV could not parse it: ";
  const internal::ChildLimits limits{kParseSeconds, kParseMemoryBytes, 1 << 16};
  const internal::ChildOutcome outcome = internal::RunInChild([&] { return ParseToBytes(path); }, limits, path);
  if (!outcome.answered || outcome.answer.empty()) throw InputError(unreadable + outcome.failure);
  if (outcome.answer[0] == kRefused) throw InputError(outcome.answer.substr(1));
  try {
    if (outcome.answer[0] != kParsed) throw std::out_of_range("unknown answer");
    AnswerReader reader(outcome.answer);
    ParsedFile file(std::size(kMatrixNames) + std::size(kSizeNames));
    for (ParsedEntry& entry : file) {
      entry.state = static_cast<ParsedEntry::State>(reader.Next<char>());
      if (entry.state == ParsedEntry::kTooLarge || entry.state == ParsedEntry::kMatrix) {
        entry.rows = reader.Next<std::int32_t>();
        entry.cols = reader.Next<std::int32_t>();
      }
      if (entry.state == ParsedEntry::kMatrix) {
        if (entry.rows < 1 || entry.cols < 1 || entry.rows > kMaxMatrixSide || entry.cols > kMaxMatrixSide)
          throw std::out_of_range("a bad matrix size");
        for (int i = 0; i < entry.rows * entry.cols; ++i) entry.values.push_back(reader.Next<double>());
      } else if (entry.state == ParsedEntry::kInteger) {
        entry.values.push_back(reader.Next<std::int32_t>());
      }
    }
    if (!reader.AtEnd()) throw std::out_of_range("the answer is too long");
    return file;
  } catch (const std::out_of_range& e) {
    throw InputError(unreadable + "answered badly (" + e.what() + ")");
  }
}

const ParsedEntry& Find(const ParsedFile& file, const std::string& name) {
  for (size_t i = 0; i < std::size(kMatrixNames); ++i)
    if (name == kMatrixNames[i]) return file[i];
  for (size_t i = 0; i < std::size(kSizeNames); ++i)
    if (name == kSizeNames[i]) return file[std::size(kMatrixNames) + i];
  throw std::logic_error("no calibration entry " + name);
}

bool Has(const ParsedFile& file, const char* name) { return Find(file, name).state != ParsedEntry::kAbsent; }

// A matrix entry of the expected size; cols = 0 asks for a vector of any length (distortion, 1×n or n×1).
Eigen::MatrixXd Entry(const ParsedFile& file, const char* name, int rows, int cols, const std::string& path) {
  const ParsedEntry& entry = Find(file, name);
  const std::string where = path + ": entry '" + name + "'";
  switch (entry.state) {
    case ParsedEntry::kAbsent: throw InputError(where + " is missing");
    case ParsedEntry::kTooLarge:
      throw InputError(where + ": expected a matrix of at most " + std::to_string(kMaxMatrixSide) + " x " +
                       std::to_string(kMaxMatrixSide) + ", got " + std::to_string(entry.rows) + " x " +
                       std::to_string(entry.cols));
    case ParsedEntry::kMatrix: break;
    default: throw InputError(where + " is not an OpenCV matrix");
  }
  int got_rows = entry.rows, got_cols = entry.cols;
  if (cols == 0) {
    if (got_rows != 1 && got_cols != 1) throw InputError(where + ": expected a vector of distortion coefficients");
    got_cols = got_rows * got_cols;
    got_rows = 1;
    rows = 1;
    cols = got_cols;
  }
  if (got_rows != rows || got_cols != cols) {
    throw InputError(where + ": expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix, got " +
                     std::to_string(entry.rows) + "x" + std::to_string(entry.cols));
  }
  Eigen::MatrixXd out(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) out(r, c) = entry.values[static_cast<size_t>(r * cols + c)];
  if (!out.allFinite()) throw InputError(where + " has non-finite values");
  return out;
}

int SizeEntry(const ParsedFile& file, const char* name, int fallback, const std::string& path) {
  const ParsedEntry& entry = Find(file, name);
  if (entry.state == ParsedEntry::kNotAnInteger)
    throw InputError(path + ": entry '" + name + "': expected an integer number of pixels");
  return entry.state == ParsedEntry::kInteger ? static_cast<int>(entry.values[0]) : fallback;
}

}  // namespace

void SaveStereoCalibration(const StereoCamera& camera, const std::string& path) {
  camera.Validate("calibration");
  // FileStorage picks its format by the extension: YAML whatever the target is called.
  std::string temporary = TemporaryPathBeside(path);
  const auto extension = std::filesystem::path(temporary).extension();
  if (extension != ".yml" && extension != ".yaml") temporary += ".yml";
  const Eigen::Matrix3d K = camera.intrinsics.K();
  cv::Mat k, q;
  cv::eigen2cv(K, k);
  cv::eigen2cv(Eigen::Matrix4d(camera.ReprojectionQ()), q);
  const cv::Mat d = cv::Mat::zeros(1, 5, CV_64F);
  const cv::Mat r = cv::Mat::eye(3, 3, CV_64F);
  const cv::Mat t = (cv::Mat_<double>(3, 1) << -camera.baseline, 0, 0);
  try {
    cv::FileStorage fs(temporary, cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw Error(path + ": cannot open for writing");
    fs << "image_width" << camera.intrinsics.width << "image_height" << camera.intrinsics.height;
    fs << "K1" << k << "D1" << d << "K2" << k << "D2" << d << "R" << r << "T" << t << "Q" << q;
    fs.release();
  } catch (const cv::Exception& e) {
    std::filesystem::remove(temporary);
    throw Error(path + ": cannot write the calibration (" + e.what() + ")");
  }
  CommitTemporaryFile(temporary, path);
}

namespace {

StereoCamera CameraOf(const ParsedFile& fs, const std::string& path) {
  StereoCamera camera;
  if (!Has(fs, "K1")) {
    camera = StereoCamera::FromReprojectionQ(Entry(fs, "Q", 4, 4, path), camera.intrinsics.width,
                                             camera.intrinsics.height, path + ": entry 'Q'");
  } else {
    const Eigen::MatrixXd K1 = Entry(fs, "K1", 3, 3, path), K2 = Entry(fs, "K2", 3, 3, path);
    const Eigen::MatrixXd D1 = Entry(fs, "D1", 1, 0, path), D2 = Entry(fs, "D2", 1, 0, path);
    const Eigen::MatrixXd R = Entry(fs, "R", 3, 3, path), T = Entry(fs, "T", 3, 1, path);
    if (D1.cwiseAbs().maxCoeff() > 1e-12 || D2.cwiseAbs().maxCoeff() > 1e-12) {
      throw InputError(path + ": entries 'D1'/'D2': expected a rectified pair (zero distortion)");
    }
    if ((R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9) {
      throw InputError(path + ": entry 'R': expected a rectified pair (R = identity)");
    }
    if ((K1 - K2).cwiseAbs().maxCoeff() > 1e-9) {
      throw InputError(path + ": entries 'K1'/'K2': expected a rectified pair (equal intrinsics)");
    }
    if (!(T(0) < 0) || std::abs(T(1)) > 1e-9 * std::abs(T(0)) || std::abs(T(2)) > 1e-9 * std::abs(T(0))) {
      throw InputError(path +
                       ": entry 'T': expected (−baseline, 0, 0) with the right camera to the left "
                       "camera's +x");
    }
    camera.intrinsics =
        PinholeCamera::FromK(K1, camera.intrinsics.width, camera.intrinsics.height, path + ": entry 'K1'");
    camera.baseline = -T(0);
    // Q is redundant beside K1 and T, and rectification tools write both: one that disagrees is a broken file.
    if (Has(fs, "Q")) {
      const StereoCamera from_q = StereoCamera::FromReprojectionQ(Entry(fs, "Q", 4, 4, path), camera.intrinsics.width,
                                                                  camera.intrinsics.height, path + ": entry 'Q'");
      const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), 1.0); };
      if (!close(from_q.intrinsics.fx, camera.intrinsics.fx) || !close(from_q.intrinsics.cx, camera.intrinsics.cx) ||
          !close(from_q.intrinsics.cy, camera.intrinsics.cy) || !close(from_q.baseline, camera.baseline))
        throw InputError(path +
                         ": entry 'Q' disagrees with 'K1' and 'T' (its focal length, principal point or "
                         "baseline differ)");
    }
  }
  camera.intrinsics.width = SizeEntry(fs, "image_width", camera.intrinsics.width, path);
  camera.intrinsics.height = SizeEntry(fs, "image_height", camera.intrinsics.height, path);
  camera.Validate(path);
  return camera;
}

}  // namespace

StereoCamera LoadStereoCalibration(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such calibration file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxCalibrationBytes)
    throw InputError(path + ": " + std::to_string(size) + " bytes, more than a calibration file's limit of 1 MiB");
  // A cell reads the same calibration every cycle: a file whose path and bytes were parsed before is not parsed
  // again (the child process costs a millisecond or two). Its bytes are compared before and after the parse, so a
  // file rewritten meanwhile is not remembered with the other one's parse.
  static std::mutex mutex;
  static std::map<std::pair<std::string, std::string>, StereoCamera> parsed;
  const std::string before = ReadFile(path);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto found = parsed.find({path, before});
    if (found != parsed.end()) return found->second;
  }
  StereoCamera camera = CameraOf(ParseInChild(path), path);
  if (ReadFile(path) == before) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (parsed.size() >= kRememberedCalibrations) parsed.clear();
    parsed.emplace(std::make_pair(path, before), camera);
  }
  return camera;
}

}  // namespace bestpick::io
