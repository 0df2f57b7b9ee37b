#include "bestpick/scene/stereo_calibration.hpp"

#include <cmath>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"

namespace bestpick::scene {
namespace {

// A calibration is a few matrices: a larger file is not one, and OpenCV's parser would read all of it.
constexpr std::uintmax_t kMaxCalibrationBytes = 1 << 20;

Eigen::MatrixXd Entry(const cv::FileStorage& fs, const char* name, int rows, int cols, const std::string& path) {
  const cv::FileNode node = fs[name];
  cv::Mat m;
  try {
    if (node.empty() || !node.isMap()) throw InputError(path + ": entry '" + std::string(name) + "' is missing");
    // The declared size first: OpenCV allocates rows × cols before it reads the data (the fuzzer's 17 GB).
    const cv::FileNode node_rows = node["rows"], node_cols = node["cols"];
    const int declared_rows = node_rows.isInt() ? static_cast<int>(node_rows) : -1;
    const int declared_cols = node_cols.isInt() ? static_cast<int>(node_cols) : -1;
    if (declared_rows < 1 || declared_cols < 1 || declared_rows > 16 || declared_cols > 16)
      throw InputError(path + ": entry '" + std::string(name) + "': expected a matrix of at most 16 x 16, got " +
                       std::to_string(declared_rows) + " x " + std::to_string(declared_cols));
    node >> m;
  } catch (const cv::Exception&) {
    throw InputError(path + ": entry '" + std::string(name) + "' is not an OpenCV matrix");
  }
  if (m.empty()) throw InputError(path + ": entry '" + std::string(name) + "' is not an OpenCV matrix");
  // Distortion is stored as 1×n or n×1; accept either for D.
  if (cols == 0) {
    if (m.rows != 1 && m.cols != 1) {
      throw InputError(path + ": entry '" + std::string(name) + "': expected a vector of distortion coefficients");
    }
    m = m.reshape(1, 1);
    cols = m.cols;
    rows = 1;
  }
  if (m.rows != rows || m.cols != cols) {
    throw InputError(path + ": entry '" + std::string(name) + "': expected a " + std::to_string(rows) + "x" +
                     std::to_string(cols) + " matrix, got " + std::to_string(m.rows) + "x" + std::to_string(m.cols));
  }
  Eigen::MatrixXd out;
  m.convertTo(m, CV_64F);
  cv::cv2eigen(m, out);
  if (!out.allFinite()) throw InputError(path + ": entry '" + std::string(name) + "' has non-finite values");
  return out;
}

std::string OneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

int SizeEntry(const cv::FileStorage& fs, const char* name, int fallback) {
  const cv::FileNode node = fs[name];
  if (node.empty() || !node.isInt()) return fallback;
  return static_cast<int>(node);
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

StereoCamera ReadCalibration(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such calibration file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxCalibrationBytes)
    throw InputError(path + ": " + std::to_string(size) + " bytes, more than a calibration file's limit of 1 MiB");
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw InputError(path + ": not an OpenCV FileStorage file");
  } catch (const cv::Exception& e) {
    // e.what() carries OpenCV's source file and function over several lines; e.err is the reason alone.
    throw InputError(path + ": not an OpenCV FileStorage file (" + OneLine(e.err) + ")");
  }
  StereoCamera camera;
  const bool has_k = !fs["K1"].empty();
  if (!has_k) {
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
      throw InputError(path + ": entry 'T': expected (−baseline, 0, 0) with the right camera to the left "
                              "camera's +x");
    }
    camera.intrinsics = PinholeCamera::FromK(K1, camera.intrinsics.width, camera.intrinsics.height,
                                                    path + ": entry 'K1'");
    camera.baseline = -T(0);
    // Q is redundant beside K1 and T, and rectification tools write both: one that disagrees is a broken file.
    if (!fs["Q"].empty()) {
      const StereoCamera from_q = StereoCamera::FromReprojectionQ(Entry(fs, "Q", 4, 4, path), camera.intrinsics.width,
                                                                  camera.intrinsics.height, path + ": entry 'Q'");
      const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), 1.0); };
      if (!close(from_q.intrinsics.fx, camera.intrinsics.fx) || !close(from_q.intrinsics.cx, camera.intrinsics.cx) ||
          !close(from_q.intrinsics.cy, camera.intrinsics.cy) || !close(from_q.baseline, camera.baseline))
        throw InputError(path + ": entry 'Q' disagrees with 'K1' and 'T' (its focal length, principal point or "
                                "baseline differ)");
    }
  }
  camera.intrinsics.width = SizeEntry(fs, "image_width", camera.intrinsics.width);
  camera.intrinsics.height = SizeEntry(fs, "image_height", camera.intrinsics.height);
  camera.Validate(path);
  return camera;
}

}  // namespace

StereoCamera LoadStereoCalibration(const std::string& path) {
  // OpenCV's parser throws more than cv::Exception on a damaged file (a std::length_error was seen by the fuzzer).
  try {
    return ReadCalibration(path);
  } catch (const InputError&) {
    throw;
  } catch (const cv::Exception& e) {
    throw InputError(path + ": not a readable OpenCV FileStorage file (" + OneLine(e.err) + ")");
  } catch (const std::exception&) {
    throw InputError(path + ": not a readable OpenCV FileStorage file");
  }
}

}  // namespace bestpick::scene
