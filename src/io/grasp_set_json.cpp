#include "bestpick/io/grasp_set_json.hpp"

#include <cmath>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "core/json_internal.hpp"

namespace bestpick::io {

using internal::Json;

namespace {
constexpr const char* kFormat = "bestpick.grasps";
constexpr const char* kPosesFormat = "bestpick.grasp_poses";
constexpr int kVersion = 1;

// A pose written by bestpick has a unit quaternion; one that is not is a damaged file.
Eigen::Isometry3d ParseUnitPose(const Json& value, const std::string& where) {
  const Eigen::Vector4d q = internal::RequireVector(value, "quaternion", 4, where);
  if (std::abs(q.norm() - 1) > 1e-6)
    throw InputError(where + ": field 'quaternion' must have unit norm (within 1e-6), got norm " +
                     std::to_string(q.norm()));
  return internal::ParsePose(value, where);
}

Json MatrixRows(const quality::ContactMatrix& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(Json::array({m(i, 0), m(i, 1), m(i, 2)}));
  return rows;
}

quality::ContactMatrix ParseRows(const Json& object, const std::string& key, const std::string& where) {
  const Json& rows = internal::RequireField(object, key, where);
  if (!rows.is_array()) throw InputError(internal::FieldPath(where, key) + ": expected an array of [x, y, z]");
  quality::ContactMatrix m(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) {
    const Json wrapper = {{"row", rows[i]}};
    m.row(static_cast<Eigen::Index>(i)) =
        internal::RequireVector(wrapper, "row", 3, where + ": " + key + "[" + std::to_string(i) + "]").transpose();
  }
  return m;
}

Json ParametersToJson(const quality::GraspParameters& p) {
  return {{"step", p.step},
          {"epsilon", p.epsilon},
          {"contact_spacing", p.contact_spacing},
          {"contact_model", quality::ContactModelName(p.contact_model)},
          {"gamma", p.gamma},
          {"mu", p.mu},
          {"cone_edges", p.cone_edges},
          {"s_min_factor", p.s_min_factor},
          {"r_avg", p.r_avg},
          {"delta_theta", p.delta_theta},
          {"delta_phi", p.delta_phi},
          {"n_theta", p.n_theta},
          {"n_phi", p.n_phi},
          {"center_of_mass", internal::VectorToJson(p.center_of_mass)},
          {"rho", p.rho},
          {"s_min", p.s_min},
          {"q_max", p.q_max},
          {"r_max", p.r_max}};
}

quality::GraspParameters ParametersFromJson(const Json& j, const std::string& where) {
  quality::GraspParameters p;
  p.step = internal::RequirePositive(j, "step", where);
  p.epsilon = internal::RequireNumber(j, "epsilon", where);
  p.contact_spacing = internal::RequireNumber(j, "contact_spacing", where);
  // Optional: files written before the pad model existed used the plane.
  if (j.contains("contact_model"))
    p.contact_model = quality::ParseContactModel(internal::RequireString(j, "contact_model", where));
  p.gamma = internal::RequireNumber(j, "gamma", where);
  p.mu = internal::RequireNumber(j, "mu", where);
  p.cone_edges = internal::RequireInt(j, "cone_edges", where);
  p.s_min_factor = internal::RequirePositive(j, "s_min_factor", where);
  p.r_avg = internal::RequireNumber(j, "r_avg", where);
  p.delta_theta = internal::RequireNumber(j, "delta_theta", where);
  p.delta_phi = internal::RequireNumber(j, "delta_phi", where);
  p.n_theta = internal::RequireInt(j, "n_theta", where);
  p.n_phi = internal::RequireInt(j, "n_phi", where);
  p.center_of_mass = internal::RequireVector(j, "center_of_mass", 3, where);
  p.rho = internal::RequirePositive(j, "rho", where);
  p.s_min = internal::RequireNumber(j, "s_min", where);
  p.q_max = internal::RequireNumber(j, "q_max", where);
  p.r_max = internal::RequireNumber(j, "r_max", where);
  return p;
}

std::int64_t RequireCount(const Json& j, const std::string& key, const std::string& where) {
  const Json& v = internal::RequireField(j, key, where);
  if (!v.is_number_integer() || v.get<std::int64_t>() < 0)
    throw InputError(internal::FieldPath(where, key) + ": expected a count >= 0, got " + v.dump());
  return v.get<std::int64_t>();
}

Json StringsToJson(const std::vector<std::string>& lines) {
  Json list = Json::array();
  for (const std::string& line : lines) list.push_back(line);
  return list;
}

std::vector<std::string> StringsFromJson(const Json& object, const std::string& key, const std::string& where) {
  std::vector<std::string> lines;
  if (!object.contains(key)) return lines;
  const Json& list = object.at(key);
  if (!list.is_array()) throw InputError(internal::FieldPath(where, key) + ": expected an array of strings");
  for (size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_string())
      throw InputError(internal::FieldPath(where, key) + "[" + std::to_string(i) + "]: expected a string");
    lines.push_back(list[i].get<std::string>());
  }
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
  return j;
}

quality::GraspSetAnalysis AnalysisFromJson(const Json& j, const std::string& where) {
  quality::GraspSetAnalysis a;
  if (!j.is_object()) throw InputError(where + ": expected an object");
  a.preparation = StringsFromJson(j, "preparation", where);
  a.wireframe = StringsFromJson(j, "wireframe", where);
  if (j.contains("coverage")) {
    const Json& c = j.at("coverage");
    const std::string cw = where + ": coverage";
    quality::Coverage coverage;
    coverage.distance = internal::RequireNumber(c, "distance", cw);
    coverage.covered_fraction = internal::RequireNumber(c, "covered_fraction", cw);
    coverage.num_grasps = internal::RequireInt(c, "grasps", cw);
    const Json& regions = internal::RequireField(c, "uncovered", cw);
    if (!regions.is_array()) throw InputError(internal::FieldPath(cw, "uncovered") + ": expected an array");
    for (size_t i = 0; i < regions.size(); ++i) {
      const std::string rw = cw + ": uncovered[" + std::to_string(i) + "]";
      quality::UncoveredRegion r;
      r.area_fraction = internal::RequireNumber(regions[i], "area_fraction", rw);
      r.center_P = internal::RequireVector(regions[i], "center", 3, rw);
      const Json& bounds = internal::RequireField(regions[i], "bounds", rw);
      r.bounds_P = Eigen::AlignedBox3d(Eigen::Vector3d(internal::RequireVector(bounds, "min", 3, rw + ": bounds")),
                                       Eigen::Vector3d(internal::RequireVector(bounds, "max", 3, rw + ": bounds")));
      coverage.uncovered.push_back(r);
    }
    a.coverage = coverage;
  }
  if (j.contains("resting_poses")) {
    const Json& poses = j.at("resting_poses");
    if (!poses.is_array()) throw InputError(internal::FieldPath(where, "resting_poses") + ": expected an array");
    for (size_t i = 0; i < poses.size(); ++i) {
      const std::string pw = where + ": resting_poses[" + std::to_string(i) + "]";
      quality::RestingPoseSummary r;
      r.pose.probability = internal::RequireNumber(poses[i], "probability", pw);
      r.pose.down_P = internal::RequireVector(poses[i], "down", 3, pw);
      r.pose.height = internal::RequireNumber(poses[i], "height", pw);
      r.pose.margin = internal::RequireNumber(poses[i], "margin", pw);
      r.pose.X_TP = internal::ParsePose(internal::RequireField(poses[i], "table_from_part", pw), pw);
      r.pickable.pickable = internal::RequireInt(poses[i], "pickable", pw);
      r.pickable.best_Q = internal::RequireNumber(poses[i], "best_Q", pw);
      r.pickable.best_grasp = internal::RequireInt(poses[i], "best_grasp", pw);
      a.resting_poses.push_back(r);
    }
  }
  return a;
}

quality::GraspSet GraspSetFromValue(const Json& j, const std::string& where) {
  internal::RequireFormat(j, kFormat, kVersion, where);
  quality::GraspSet set;
  const Json& part = internal::RequireField(j, "part", where);
  set.part_name = internal::RequireString(part, "name", where + ": part");
  set.part_hash = internal::RequireString(part, "hash", where + ": part");
  // Optional: where the part came from (files written before they were recorded still load).
  if (part.contains("path")) set.part_path = internal::RequireString(part, "path", where + ": part");
  if (part.contains("unit")) set.part_unit = internal::RequireString(part, "unit", where + ": part");
  const Json& gripper = internal::RequireField(j, "gripper", where);
  set.gripper_name = internal::RequireString(gripper, "name", where + ": gripper");
  set.gripper_hash = internal::RequireString(gripper, "hash", where + ": gripper");
  set.parameters = ParametersFromJson(internal::RequireField(j, "parameters", where), where + ": parameters");
  const Json& funnel = internal::RequireField(j, "funnel", where);
  const std::string fw = where + ": funnel";
  set.funnel = {RequireCount(funnel, "samples", fw), RequireCount(funnel, "feasible", fw),
                RequireCount(funnel, "stable", fw), RequireCount(funnel, "robust", fw)};
  // Optional: files written before the analysis existed.
  if (j.contains("analysis")) set.analysis = AnalysisFromJson(j.at("analysis"), where + ": analysis");
  const Json& grasps = internal::RequireField(j, "grasps", where);
  if (!grasps.is_array()) throw InputError(internal::FieldPath(where, "grasps") + ": expected an array");
  set.grasps.reserve(grasps.size());
  for (size_t i = 0; i < grasps.size(); ++i) {
    const std::string at = where + ": grasps[" + std::to_string(i) + "]";
    const Json& g = grasps[i];
    quality::Grasp grasp;
    grasp.id = internal::RequireInt(g, "id", at);
    grasp.name = internal::RequireString(g, "name", at);
    const Json& grid = internal::RequireField(g, "grid", at);
    if (!grid.is_null()) {
      const Json wrapper = {{"grid", grid}};
      const Eigen::VectorXd v = internal::RequireVector(wrapper, "grid", 4, at);
      grasp.grid = grasp::GridIndex{static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
                                    static_cast<int>(v[3])};
    }
    grasp.X_PG = ParseUnitPose(internal::RequireField(g, "pose", at), at + ": pose");
    const Json& feasible = internal::RequireField(g, "feasible", at);
    if (!feasible.is_boolean()) throw InputError(internal::FieldPath(at, "feasible") + ": expected true or false");
    grasp.feasible = feasible.get<bool>();
    grasp.q = internal::RequireNumber(g, "q", at);
    grasp.r = internal::RequireNumber(g, "r", at);
    grasp.Q = internal::RequireNumber(g, "Q", at);
    const Json& contacts = internal::RequireField(g, "contacts", at);
    grasp.points = ParseRows(contacts, "points", at + ": contacts");
    grasp.normals = ParseRows(contacts, "normals", at + ": contacts");
    if (grasp.points.rows() != grasp.normals.rows())
      throw InputError(at + ": contacts: " + std::to_string(grasp.points.rows()) + " points but " +
                       std::to_string(grasp.normals.rows()) + " normals");
    set.grasps.push_back(std::move(grasp));
  }
  return set;
}

}  // namespace

quality::GraspSet GraspSetFromJson(const std::string& json_text, const std::string& where) {
  return GraspSetFromValue(internal::ParseJson(json_text, where), where);
}

quality::GraspSet LoadGraspSet(const std::string& path) { return GraspSetFromValue(internal::ReadJsonFile(path), path); }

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
                      {"contacts", {{"points", MatrixRows(g.points)}, {"normals", MatrixRows(g.normals)}}}});
  }
  const Json j = {{"format", kFormat},
                  {"version", kVersion},
                  {"part",
                   {{"name", set.part_name}, {"hash", set.part_hash}, {"path", set.part_path}, {"unit", set.part_unit}}},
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
  const Json j = internal::ReadJsonFile(path);
  internal::RequireFormat(j, kPosesFormat, kVersion, path);
  const Json& poses = internal::RequireField(j, "poses", path);
  if (!poses.is_array() || poses.empty())
    throw InputError(internal::FieldPath(path, "poses") + ": expected a non-empty array of {\"name\", \"pose\"}");
  std::vector<quality::GraspPose> out;
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::string at = path + ": poses[" + std::to_string(i) + "]";
    out.push_back({internal::RequireString(poses[i], "name", at),
                   internal::ParsePose(internal::RequireField(poses[i], "pose", at), at + ": pose")});
  }
  return out;
}

std::string GraspPosesToJson(const std::vector<quality::GraspPose>& poses) {
  Json list = Json::array();
  for (const auto& p : poses) list.push_back({{"name", p.name}, {"pose", internal::PoseToJsonValue(p.X_PG)}});
  return internal::DumpJson({{"format", kPosesFormat}, {"version", kVersion}, {"poses", list}});
}

void SaveGraspPoses(const std::vector<quality::GraspPose>& poses, const std::string& path) {
  WriteFileAtomic(path, GraspPosesToJson(poses));
}

}  // namespace bestpick::io
