#include "bestpick/io/grasp_set_json.hpp"

#include <cctype>
#include <cmath>
#include <limits>
#include <string>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/core/units.hpp"
#include "bestpick/quality/generate.hpp"
#include "bestpick/quality/generate_options.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {
constexpr const char* kGraspSetFormat = "bestpick.grasps";
constexpr const char* kPosesFormat = "bestpick.grasp_poses";
constexpr int kGraspSetVersion = 1;

// Plausibility limits of a grasp file (documented in the README).
// A unit normal or quaternion written by bestpick is unit to ~1e-15; a hand-edited one may be rounded.
constexpr double kUnitTolerance = 1e-3;
// The friction cone's edges: each one is a wrench per contact, so a damaged count would size the quality's work.
// The angle steps' counts: a full turn in steps of 1e-4 rad is 62 832.
constexpr int kMaxAngleSteps = 1'000'000;
// A content hash, as quality::ContentHash() writes it: "fnv1a64:" and 16 lower-case hex digits.
constexpr const char* kHashPrefix = "fnv1a64:";
constexpr std::size_t kHashDigits = 16;

// A pose written by bestpick has a unit quaternion; one that is not is a damaged file.
Eigen::Isometry3d ParseUnitPose(const internal::JsonView& pose) {
  const internal::JsonView q = pose.field("quaternion");
  const double norm = q.vector(4).norm();
  if (std::abs(norm - 1) > 1e-6) q.Fail("a quaternion of unit norm (within 1e-6)", "norm " + std::to_string(norm));
  return pose.pose();
}

std::string ParseHash(const internal::JsonView& hash) {
  const std::string text = hash.string();
  bool ok = text.size() == std::char_traits<char>::length(kHashPrefix) + kHashDigits && text.rfind(kHashPrefix, 0) == 0;
  for (std::size_t i = std::char_traits<char>::length(kHashPrefix); ok && i < text.size(); ++i)
    ok = std::isdigit(static_cast<unsigned char>(text[i])) || (text[i] >= 'a' && text[i] <= 'f');
  // An empty hash would switch off the check that the set was made for this part and gripper.
  if (!ok) hash.Fail("a content hash \"fnv1a64:\" + 16 hex digits");
  return text;
}

Json MatrixRows(const quality::ContactMatrix& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(Json::array({m(i, 0), m(i, 1), m(i, 2)}));
  return rows;
}

// Rows [x, y, z] of contact points (coordinates in metres) or of unit normals.
quality::ContactMatrix ParseRows(const internal::JsonView& rows, bool normals) {
  const std::size_t n = rows.array(std::numeric_limits<std::size_t>::max());
  quality::ContactMatrix m(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    const internal::JsonView row = rows.at(i);
    const Eigen::Vector3d v = normals ? Eigen::Vector3d(row.vector(3)) : row.point();
    // A zero normal has no direction: the quality's friction cones would be NaN.
    if (normals && std::abs(v.norm() - 1) > kUnitTolerance)
      row.Fail("a unit normal (norm within 1e-3 of 1)", "norm " + std::to_string(v.norm()));
    m.row(static_cast<Eigen::Index>(i)) = v.transpose();
  }
  return m;
}

// The recorded generation parameters (quality::GenerateParameters(), in its order), then what was derived.
Json ParametersToJson(const quality::GraspParameters& p) {
  quality::GenerateOptions recorded;
  static_cast<quality::GenerationParameters&>(recorded) = p;
  Json j = Json::object();
  for (const quality::GenerateParameter& parameter : quality::GenerateParameters()) {
    if (!parameter.recorded) continue;
    const quality::ParameterValue value = parameter.Get(recorded);
    if (parameter.kind == quality::ParameterKind::kChoice)
      j[parameter.name] = std::get<std::string>(value);
    else if (parameter.kind == quality::ParameterKind::kInteger)
      j[parameter.name] = static_cast<int>(std::get<double>(value));
    else
      j[parameter.name] = std::get<double>(value);
  }
  j["r_avg"] = p.r_avg;
  j["delta_theta"] = p.delta_theta;
  j["delta_phi"] = p.delta_phi;
  j["n_theta"] = p.n_theta;
  j["n_phi"] = p.n_phi;
  j["center_of_mass"] = internal::VectorToJson(p.center_of_mass);
  j["rho"] = p.rho;
  j["s_min"] = p.s_min;
  j["q_max"] = p.q_max;
  j["r_max"] = p.r_max;
  return j;
}

quality::GraspParameters ParametersFromJson(const internal::JsonView& j) {
  quality::GenerateOptions recorded;
  for (const quality::GenerateParameter& parameter : quality::GenerateParameters()) {
    if (!parameter.recorded) continue;
    // Optional: files written before the pad model existed used the plane (the default).
    if (parameter.name == "contact_model" && !j.has(parameter.name)) continue;
    const internal::JsonView field = j.field(parameter.name);
    const quality::ParameterValue value = parameter.kind == quality::ParameterKind::kChoice
                                              ? quality::ParameterValue(field.string())
                                              : quality::ParameterValue(field.number());
    if (!parameter.Accepts(value)) field.Fail(parameter.Expected());
    parameter.Set(recorded, value);
  }
  quality::GraspParameters p;
  static_cast<quality::GenerationParameters&>(p) = recorded;
  p.r_avg = j.field("r_avg").in_range(0, internal::kMaxCoordinate);
  p.delta_theta = j.field("delta_theta").in_range(0, 2 * M_PI);
  p.delta_phi = j.field("delta_phi").in_range(0, 2 * M_PI);
  p.n_theta = j.field("n_theta").integer(0, kMaxAngleSteps);
  p.n_phi = j.field("n_phi").integer(0, kMaxAngleSteps);
  p.center_of_mass = j.field("center_of_mass").point();
  p.rho = j.field("rho").length();
  p.s_min = j.field("s_min").number();
  p.q_max = j.field("q_max").number();
  p.r_max = j.field("r_max").number();
  return p;
}

Json StringsToJson(const std::vector<std::string>& lines) {
  Json list = Json::array();
  for (const std::string& line : lines) list.push_back(line);
  return list;
}

std::vector<std::string> StringsFromJson(const internal::JsonView& object, const std::string& key) {
  std::vector<std::string> lines;
  if (!object.has(key)) return lines;
  const internal::JsonView list = object.field(key);
  const std::size_t n = list.array(std::numeric_limits<std::size_t>::max());
  for (std::size_t i = 0; i < n; ++i) lines.push_back(list.at(i).string());
  return lines;
}

Json BoxToJson(const Eigen::AlignedBox3d& box) {
  return {{"min", internal::VectorToJson(box.min())}, {"max", internal::VectorToJson(box.max())}};
}

Json AnalysisToJson(const quality::GraspSetAnalysis& a) {
  Json j = {{"preparation", StringsToJson(a.preparation)}, {"wireframe", StringsToJson(a.wireframe)}};
  if (a.coverage) {
    Json regions = Json::array();
    for (const quality::UncoveredRegion& r : a.coverage->uncovered)
      regions.push_back({{"area_fraction", r.area_fraction},
                         {"center", internal::VectorToJson(r.center_P)},
                         {"bounds", BoxToJson(r.bounds_P)}});
    j["coverage"] = {{"distance", a.coverage->distance},
                     {"covered_fraction", a.coverage->covered_fraction},
                     {"grasps", a.coverage->num_grasps},
                     {"uncovered", regions}};
  }
  Json poses = Json::array();
  for (const quality::RestingPoseSummary& r : a.resting_poses)
    poses.push_back({{"probability", r.pose.probability},
                     {"down", internal::VectorToJson(r.pose.down_P)},
                     {"height", r.pose.height},
                     {"margin", r.pose.margin},
                     {"table_from_part", internal::PoseToJsonValue(r.pose.X_TP)},
                     {"pickable", r.pickable.pickable},
                     {"best_Q", r.pickable.best_Q},
                     {"best_grasp", r.pickable.best_grasp}});
  j["resting_poses"] = poses;
  if (!a.skipped.empty()) j["skipped"] = StringsToJson(a.skipped);
  return j;
}

quality::GraspSetAnalysis AnalysisFromJson(const internal::JsonView& j) {
  constexpr auto kAny = std::numeric_limits<std::size_t>::max();  // arrays bounded by the file's size
  quality::GraspSetAnalysis a;
  if (j.missing() || !j.json().is_object()) j.Fail("an object");
  a.preparation = StringsFromJson(j, "preparation");
  a.wireframe = StringsFromJson(j, "wireframe");
  a.skipped = StringsFromJson(j, "skipped");
  if (j.has("coverage")) {
    const internal::JsonView c = j.field("coverage");
    quality::Coverage coverage;
    coverage.distance = c.field("distance").in_range(0, internal::kMaxCoordinate);
    coverage.covered_fraction = c.field("covered_fraction").number();
    coverage.num_grasps = c.field("grasps").integer(0, std::numeric_limits<int>::max());
    const internal::JsonView regions = c.field("uncovered");
    const std::size_t n = regions.array(kAny);
    for (std::size_t i = 0; i < n; ++i) {
      const internal::JsonView region = regions.at(i);
      quality::UncoveredRegion r;
      r.area_fraction = region.field("area_fraction").number();
      r.center_P = region.field("center").point();
      const internal::JsonView bounds = region.field("bounds");
      r.bounds_P = Eigen::AlignedBox3d(bounds.field("min").point(), bounds.field("max").point());
      coverage.uncovered.push_back(r);
    }
    a.coverage = coverage;
  }
  if (j.has("resting_poses")) {
    const internal::JsonView poses = j.field("resting_poses");
    const std::size_t n = poses.array(kAny);
    for (std::size_t i = 0; i < n; ++i) {
      const internal::JsonView pose = poses.at(i);
      quality::RestingPoseSummary r;
      r.pose.probability = pose.field("probability").number();
      r.pose.down_P = pose.field("down").vector(3);
      r.pose.height = pose.field("height").coordinate();
      r.pose.margin = pose.field("margin").coordinate();
      r.pose.X_TP = pose.field("table_from_part").pose();
      r.pickable.pickable = pose.field("pickable").integer(0, std::numeric_limits<int>::max());
      r.pickable.best_Q = pose.field("best_Q").number();
      r.pickable.best_grasp = pose.field("best_grasp").integer(-1, std::numeric_limits<int>::max());
      a.resting_poses.push_back(r);
    }
  }
  return a;
}

quality::GraspSet GraspSetFromValue(const Json& json, const std::string& where) {
  constexpr int kIntMin = std::numeric_limits<int>::min(), kIntMax = std::numeric_limits<int>::max();
  const internal::JsonView j(json, where);
  j.RequireFormat(kGraspSetFormat, kGraspSetVersion);
  quality::GraspSet set;
  const internal::JsonView part = j.field("part");
  set.part_name = part.field("name").string();
  set.part_hash = ParseHash(part.field("hash"));
  // Optional: where the part came from (files written before they were recorded still load).
  if (part.has("path")) set.part_path = part.field("path").string();
  if (part.has("unit")) {
    const internal::JsonView unit = part.field("unit");
    set.part_unit = unit.string();
    try {
      UnitScale(set.part_unit);  // tools reload the part with it
    } catch (const InputError&) {
      unit.Fail("one of \"m\", \"cm\", \"mm\", \"inch\"");
    }
  }
  const internal::JsonView gripper = j.field("gripper");
  set.gripper_name = gripper.field("name").string();
  set.gripper_hash = ParseHash(gripper.field("hash"));
  set.parameters = ParametersFromJson(j.field("parameters"));
  const internal::JsonView funnel = j.field("funnel");
  set.funnel = {funnel.field("samples").count(), funnel.field("feasible").count(), funnel.field("stable").count(),
                funnel.field("robust").count()};
  // Optional: files written before the analysis existed.
  if (j.has("analysis")) set.analysis = AnalysisFromJson(j.field("analysis"));
  const internal::JsonView grasps = j.field("grasps");
  // Every grasp is in memory already, parsed: the file's size (kMaxJsonFileBytes) bounds the count.
  const std::size_t n = grasps.array(std::numeric_limits<std::size_t>::max());
  set.grasps.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const internal::JsonView g = grasps.at(i);
    quality::Grasp grasp;
    grasp.id = g.field("id").integer(kIntMin, kIntMax);
    grasp.name = g.field("name").string();
    const internal::JsonView grid = g.field("grid");
    if (grid.missing() || !grid.json().is_null()) {
      grid.array(4, 4);
      grasp.grid = grasp::GridIndex{grid.at(0).integer(0, kIntMax), grid.at(1).integer(kIntMin, kIntMax),
                                    grid.at(2).integer(kIntMin, kIntMax), grid.at(3).integer(kIntMin, kIntMax)};
    }
    grasp.X_PG = ParseUnitPose(g.field("pose"));
    grasp.feasible = g.field("feasible").boolean();
    grasp.q = g.field("q").number();
    grasp.r = g.field("r").number();
    grasp.Q = g.field("Q").number();
    // Optional: files of an older version have no `robust` field; there a grasp with Q >= 0 counts as robust.
    grasp.robust = g.has("robust") ? g.field("robust").boolean() : grasp.Q >= 0;
    const internal::JsonView contacts = g.field("contacts");
    grasp.points = ParseRows(contacts.field("points"), /*normals=*/false);
    grasp.normals = ParseRows(contacts.field("normals"), /*normals=*/true);
    if (grasp.points.rows() != grasp.normals.rows())
      contacts.field("normals").Fail(std::to_string(grasp.points.rows()) + " normals, one per point",
                                     std::to_string(grasp.normals.rows()));
    set.grasps.push_back(std::move(grasp));
  }
  return set;
}

}  // namespace

quality::GraspSet GraspSetFromJson(const std::string& json_text, const std::string& where) {
  return GraspSetFromValue(internal::ParseJson(json_text, where), where);
}

quality::GraspSet LoadGraspSet(const std::string& path) {
  return GraspSetFromValue(internal::ReadJsonFile(path), path);
}

std::string GraspSetToJson(const quality::GraspSet& set) {
  Json grasps = Json::array();
  for (const quality::Grasp& g : set.grasps) {
    Json grid = nullptr;
    if (g.grid) grid = Json::array({g.grid->segment, g.grid->m, g.grid->k, g.grid->j});
    grasps.push_back({{"id", g.id},
                      {"name", g.name},
                      {"grid", grid},
                      {"pose", internal::PoseToJsonValue(g.X_PG)},
                      {"feasible", g.feasible},
                      {"q", g.q},
                      {"r", g.r},
                      {"Q", g.Q},
                      {"robust", g.robust},
                      {"contacts", {{"points", MatrixRows(g.points)}, {"normals", MatrixRows(g.normals)}}}});
  }
  const Json j = {
      {"format", kGraspSetFormat},
      {"version", kGraspSetVersion},
      {"part", {{"name", set.part_name}, {"hash", set.part_hash}, {"path", set.part_path}, {"unit", set.part_unit}}},
      {"gripper", {{"name", set.gripper_name}, {"hash", set.gripper_hash}}},
      {"parameters", ParametersToJson(set.parameters)},
      {"funnel",
       {{"samples", set.funnel.samples},
        {"feasible", set.funnel.feasible},
        {"stable", set.funnel.stable},
        {"robust", set.funnel.robust}}},
      {"analysis", AnalysisToJson(set.analysis)},
      {"grasps", grasps}};
  return j.dump(1) + "\n";
}

void SaveGraspSet(const quality::GraspSet& set, const std::string& path) { WriteFileAtomic(path, GraspSetToJson(set)); }

std::vector<quality::GraspPose> LoadGraspPoses(const std::string& path) {
  const Json json = internal::ReadJsonFile(path);
  const internal::JsonView j(json, path);
  j.RequireFormat(kPosesFormat, kGraspSetVersion);
  const internal::JsonView poses = j.field("poses");
  const std::size_t n = poses.array(std::numeric_limits<std::size_t>::max(), 1);
  std::vector<quality::GraspPose> out;
  for (std::size_t i = 0; i < n; ++i) {
    const internal::JsonView pose = poses.at(i);
    out.push_back({pose.field("name").string(), pose.field("pose").pose()});
  }
  return out;
}

std::string GraspPosesToJson(const std::vector<quality::GraspPose>& poses) {
  Json list = Json::array();
  for (const auto& p : poses) list.push_back({{"name", p.name}, {"pose", internal::PoseToJsonValue(p.X_PG)}});
  return internal::DumpJson({{"format", kPosesFormat}, {"version", kGraspSetVersion}, {"poses", list}});
}

void SaveGraspPoses(const std::vector<quality::GraspPose>& poses, const std::string& path) {
  WriteFileAtomic(path, GraspPosesToJson(poses));
}

}  // namespace bestpick::io
