// The sensor models on top of the ray caster: the active-stereo pair (projected speckle, shading, shadows, noise)
// and the structured-light / ToF depth sensor (dropouts, depth noise). Noise is counter-based — a hash of
// (seed, stream, pixel) — so that every image is the same for any thread count or schedule.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/synth/render.hpp"

namespace bestpick::synth {

using namespace perception;

namespace {

// SplitMix64's finaliser: a bijective 64-bit mix whose outputs pass BigCrush as a counter-based generator.
inline std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Independent streams of one seed: the pattern and each image's noise.
enum Stream : std::uint64_t { kPatternStream = 1, kLeftNoise = 2, kRightNoise = 3, kDepthNoise = 4 };

inline std::uint64_t Hash(std::uint64_t seed, Stream stream, std::uint64_t index) {
  return Mix(Mix(Mix(seed) ^ stream) ^ index);
}

// Uniform in (0, 1) from the top 53 bits.
inline double Uniform(std::uint64_t h) { return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53; }

// A standard normal variate of (seed, stream, index) by Box–Muller.
inline double Gaussian(std::uint64_t seed, Stream stream, std::uint64_t index) {
  const double u1 = Uniform(Hash(seed, stream, 2 * index)), u2 = Uniform(Hash(seed, stream, 2 * index + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// A random texture on the projector's image plane (z = 1 in the projector frame): texels of uniform values in
// [0, 1], interpolated bilinearly, dark outside.
class SpecklePattern {
 public:
  SpecklePattern(const StereoCamera& camera, const StereoRenderOptions& options) {
    const PinholeCamera& c = camera.intrinsics;
    // A point seen at tangent x/z by the left (right) camera lies at x/z −(+) b/(2z) for the projector: cover
    // both fields of view from 0.2 m on, plus two texels.
    constexpr double kNearest = 0.2;
    step_ = options.speckle_size / c.fx;
    const double margin_x = 0.5 * camera.baseline / kNearest + 2 * step_;
    x0_ = (-0.5 - c.cx) / c.fx - margin_x;
    y0_ = (-0.5 - c.cy) / c.fy - 2 * step_;
    const double x1 = (c.width - 0.5 - c.cx) / c.fx + margin_x, y1 = (c.height - 0.5 - c.cy) / c.fy + 2 * step_;
    nx_ = static_cast<int>(std::ceil((x1 - x0_) / step_)) + 1;
    ny_ = static_cast<int>(std::ceil((y1 - y0_) / step_)) + 1;
    values_.resize(static_cast<std::size_t>(nx_) * ny_);
    for (std::size_t i = 0; i < values_.size(); ++i) {
      values_[i] = static_cast<float>(Uniform(Hash(options.pattern_seed, kPatternStream, i)));
    }
  }

  /// The pattern's intensity at projector-frame point q (0 behind the projector or outside the pattern).
  double Sample(const Eigen::Vector3d& q) const {
    if (q.z() <= 0) return 0;
    const double fx = (q.x() / q.z() - x0_) / step_, fy = (q.y() / q.z() - y0_) / step_;
    if (!(fx >= 0 && fy >= 0 && fx < nx_ - 1 && fy < ny_ - 1)) return 0;
    const int i = static_cast<int>(fx), j = static_cast<int>(fy);
    const double a = fx - i, b = fy - j;
    const float* row0 = &values_[static_cast<std::size_t>(j) * nx_ + i];
    const float* row1 = row0 + nx_;
    return (1 - b) * ((1 - a) * row0[0] + a * row0[1]) + b * ((1 - a) * row1[0] + a * row1[1]);
  }

 private:
  double step_, x0_, y0_;
  int nx_, ny_;
  std::vector<float> values_;
};

// Cosine of the incidence of light from `source` at the hit, 0 when the surface (its side facing the viewer along
// `view_dir`) faces away from the source or something lies between them (a shadow ray from the source: the first
// surface it meets must be this one, to 1 µm per metre).
double SourceCosine(const RenderScene& scene, const Eigen::Vector3d& source, const Eigen::Vector3d& view_dir,
                    const SceneHit& hit) {
  const Eigen::Vector3d n = hit.normal.dot(view_dir) > 0 ? Eigen::Vector3d(-hit.normal) : hit.normal;
  const Eigen::Vector3d to_source = source - hit.point;
  const double cosine = n.dot(to_source) / to_source.norm();
  if (!(cosine > 0)) return 0;
  SceneHit blocker;
  if (scene.Raycast(source, hit.point - source, 1.0 - 1e-6, blocker)) return 0;
  return cosine;
}

void CheckPose(const Eigen::Isometry3d& pose, const std::string& what) { PoseFromMatrix(pose.matrix(), what); }

// One grey image of the active-stereo head: n × n sub-pixel rays, Lambertian shading under the projector.
ImageU8 ShadeImage(const RenderScene& scene, const PinholeCamera& camera, const Eigen::Isometry3d& world_from_camera,
                   const Eigen::Isometry3d& world_from_projector, const SpecklePattern& pattern,
                   const StereoRenderOptions& options, Stream noise_stream) {
  ImageU8 image(camera.height, camera.width);
  const Eigen::Matrix3d R = world_from_camera.linear();
  const Eigen::Vector3d origin = world_from_camera.translation();
  const Eigen::Isometry3d projector_from_world = world_from_projector.inverse();
  const Eigen::Vector3d source = world_from_projector.translation();
  const int n = options.supersampling;
  std::vector<double> offsets(n);
  for (int k = 0; k < n; ++k) offsets[k] = (k + 0.5) / n - 0.5;
  const double inf = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < camera.height; ++v) {
    SceneHit hit;
    for (int u = 0; u < camera.width; ++u) {
      double sum = 0;
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          const Eigen::Vector3d dir = R * camera.PixelRay(u + offsets[sx], v + offsets[sy]);
          if (!scene.Raycast(origin, dir, inf, hit)) continue;  // the background is black
          double light = options.ambient;
          const double cosine = SourceCosine(scene, source, dir, hit);
          if (cosine > 0) {
            // Irradiance falls with the squared distance, 1 at 1 m.
            const double speckle = pattern.Sample(projector_from_world * hit.point);
            light += options.projector_power * speckle * cosine / (hit.point - source).squaredNorm();
          }
          sum += options.albedo * light;
        }
      }
      const std::uint64_t index = static_cast<std::uint64_t>(v) * camera.width + u;
      const double grey =
          255.0 * sum / (n * n) + options.noise_sigma * Gaussian(options.noise_seed, noise_stream, index);
      image(v, u) = static_cast<std::uint8_t>(std::clamp(std::round(grey), 0.0, 255.0));
    }
  }
  return image;
}

void CheckRange(bool ok, const std::string& field, const std::string& expected, double value) {
  if (!ok) throw InputError(field + ": expected " + expected + ", got " + std::to_string(value));
}

}  // namespace

void StereoRenderOptions::Validate() const {
  CheckRange(supersampling >= 1 && supersampling <= 16, "StereoRenderOptions.supersampling",
             "sub-samples per pixel axis in [1, 16]", supersampling);
  CheckRange(std::isfinite(speckle_size) && speckle_size > 0, "StereoRenderOptions.speckle_size",
             "a positive speckle size in pixels", speckle_size);
  CheckRange(albedo >= 0 && albedo <= 1, "StereoRenderOptions.albedo", "a reflectance in [0, 1]", albedo);
  CheckRange(std::isfinite(projector_power) && projector_power >= 0, "StereoRenderOptions.projector_power",
             "a finite power >= 0", projector_power);
  CheckRange(std::isfinite(ambient) && ambient >= 0, "StereoRenderOptions.ambient", "a finite ambient level >= 0",
             ambient);
  CheckRange(std::isfinite(noise_sigma) && noise_sigma >= 0, "StereoRenderOptions.noise_sigma",
             "a finite noise level >= 0 (grey levels)", noise_sigma);
}

void DepthSensorOptions::Validate() const {
  CheckRange(max_incidence > 0 && max_incidence <= M_PI / 2, "DepthSensorOptions.max_incidence",
             "an angle in (0, pi/2] radians", max_incidence);
  CheckRange(std::isfinite(edge_jump) && edge_jump > 0, "DepthSensorOptions.edge_jump",
             "a positive depth jump in metres", edge_jump);
  CheckRange(edge_dilation >= 0 && edge_dilation <= 64, "DepthSensorOptions.edge_dilation",
             "a dilation in [0, 64] pixels", edge_dilation);
  CheckRange(std::isfinite(projector_baseline), "DepthSensorOptions.projector_baseline", "a finite offset in metres",
             projector_baseline);
  CheckRange(std::isfinite(sigma_1m) && sigma_1m >= 0, "DepthSensorOptions.sigma_1m",
             "a finite noise level >= 0 in metres", sigma_1m);
}

StereoView RenderStereo(const RenderScene& scene, const StereoCamera& camera, const StereoRenderOptions& options) {
  options.Validate();
  camera.Validate("camera");
  CheckPose(camera.world_from_left, "camera.world_from_left");
  StereoView view;
  DepthView truth = RenderDepth(scene, camera.intrinsics, camera.world_from_left);
  view.depth = std::move(truth.depth);
  view.instance = std::move(truth.instance);
  const SpecklePattern pattern(camera, options);
  const Eigen::Isometry3d projector = camera.world_from_middle();
  view.left = ShadeImage(scene, camera.intrinsics, camera.world_from_left, projector, pattern, options, kLeftNoise);
  view.right =
      ShadeImage(scene, camera.intrinsics, camera.world_from_right(), projector, pattern, options, kRightNoise);
  return view;
}

ImageF RenderDepthSensor(const RenderScene& scene, const PinholeCamera& camera,
                         const Eigen::Isometry3d& world_from_camera, const DepthSensorOptions& options) {
  options.Validate();
  const ImageF truth = RenderDepth(scene, camera, world_from_camera).depth;
  const int H = camera.height, W = camera.width;
  const Eigen::Matrix3d R = world_from_camera.linear();
  const Eigen::Vector3d origin = world_from_camera.translation();
  const Eigen::Vector3d source = world_from_camera * Eigen::Vector3d(options.projector_baseline, 0, 0);
  const double cos_max = std::cos(options.max_incidence);
  const double inf = std::numeric_limits<double>::infinity();

  // Depth edges: a jump to a 4-neighbour (or a neighbour without depth) marks the pixel.
  Mask edge = Mask::Zero(H, W);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const float d = truth(v, u);
      if (d <= 0) continue;
      auto jumps = [&](int vv, int uu) {
        if (vv < 0 || uu < 0 || vv >= H || uu >= W) return false;
        const float e = truth(vv, uu);
        return e <= 0 || std::abs(e - d) > options.edge_jump;
      };
      if (jumps(v - 1, u) || jumps(v + 1, u) || jumps(v, u - 1) || jumps(v, u + 1)) edge(v, u) = 1;
    }
  }

  ImageF depth = ImageF::Zero(H, W);
  const int r = options.edge_dilation;
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < H; ++v) {
    SceneHit hit;
    for (int u = 0; u < W; ++u) {
      const double z = truth(v, u);
      if (z <= 0) continue;
      bool near_edge = false;
      for (int vv = std::max(0, v - r); vv <= std::min(H - 1, v + r) && !near_edge; ++vv) {
        for (int uu = std::max(0, u - r); uu <= std::min(W - 1, u + r); ++uu) near_edge = near_edge || edge(vv, uu);
      }
      if (near_edge) continue;
      const Eigen::Vector3d dir = R * camera.PixelRay(u, v);
      if (!scene.Raycast(origin, dir, inf, hit)) continue;
      if (std::abs(hit.normal.dot(dir)) / dir.norm() < cos_max) continue;                           // grazing
      if (options.projector_baseline != 0 && SourceCosine(scene, source, dir, hit) <= 0) continue;  // shadow
      const std::uint64_t index = static_cast<std::uint64_t>(v) * W + u;
      const double noisy = z + options.sigma_1m * z * z * Gaussian(options.noise_seed, kDepthNoise, index);
      depth(v, u) = static_cast<float>(std::max(noisy, 0.0));
    }
  }
  return depth;
}

}  // namespace bestpick::synth
