// Hostile JSON in every loader: numbers beyond a double, invalid UTF-8, deep nesting,
// huge arrays, wrong types, integers out of range and implausible values all give one InputError of one line
// that starts with the file's name and names the field (or the line and column).
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/gripper/gripper.hpp"
#include "bestpick/io/bop_camera.hpp"
#include "bestpick/io/grasp_set_json.hpp"
#include "bestpick/io/gripper_json.hpp"
#include "bestpick/io/scene_json.hpp"
#include "bestpick/io/wireframe_json.hpp"
#include "bestpick/quality/generate.hpp"
#include "test_util.hpp"

namespace bestpick::io {
// The test speaks the modules around this one.
using namespace bestpick::perception;
using namespace bestpick::pile;
namespace {

using Json = nlohmann::ordered_json;

// Expects `load` to throw an InputError of one line, starting with "<file>: " and containing `expected`, with none
// of nlohmann's own text.
void ExpectRefused(const std::function<void()>& load, const std::string& file, const std::string& expected) {
  try {
    load();
    ADD_FAILURE() << "accepted, expected a refusal with: " << expected;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind(file + ": ", 0), 0u) << m;
    EXPECT_NE(m.find(expected), std::string::npos) << m << "\ndoes not contain: " << expected;
    EXPECT_EQ(m.find("json.exception"), std::string::npos) << m;
    EXPECT_EQ(m.find("last read"), std::string::npos) << m;
  }
}

// `text` with the value at the JSON pointer replaced by `literal`, written as is ("1e999" is no double nlohmann
// could hold, so it is spliced into the text).
std::string With(const std::string& text, const std::string& pointer, const std::string& literal) {
  Json j = Json::parse(text);
  j[Json::json_pointer(pointer)] = "@@literal@@";
  std::string out = j.dump(1);
  return out.replace(out.find("\"@@literal@@\""), 13, literal);
}

std::string Without(const std::string& text, const std::string& pointer) {
  Json j = Json::parse(text);
  const Json::json_pointer p(pointer);
  j[p.parent_pointer()].erase(p.back());
  return j.dump(1);
}

const std::string kWireframe =
    R"({"format": "bestpick.wireframe", "version": 1, "segments": [{"a": [0, 0, 0], "b": [0, 0, 0.1]}]})";

std::string GripperText() { return GripperToJson(gripper::Gripper::Default()); }

std::string GraspSetText() {
  quality::GraspSet set;
  set.part_name = "box";
  set.part_hash = quality::ContentHash(testing::MakeBox(0.05, 0.05, 0.05));
  set.gripper_name = "default";
  set.gripper_hash = quality::ContentHash(gripper::Gripper::Default());
  set.parameters.rho = 0.05;
  quality::Grasp grasp;
  grasp.grid = grasp::GridIndex{0, 1, 2, 3};
  grasp.X_PG.translation() = Eigen::Vector3d(0.025, 0.025, 0.06);
  grasp.points = quality::ContactMatrix(2, 3);
  grasp.points << 0, 0.025, 0.025, 0.05, 0.025, 0.025;
  grasp.normals = quality::ContactMatrix(2, 3);
  grasp.normals << -1, 0, 0, 1, 0, 0;
  set.grasps = {grasp};
  return GraspSetToJson(set);
}

io::SceneDescription Scene() {
  io::SceneDescription scene;
  scene.camera = perception::StereoCamera::LookingDown(Eigen::Vector3d::Zero());
  io::SceneCandidate c;
  c.camera_from_part = Eigen::Translation3d(0, 0, 0.9) * Eigen::Isometry3d::Identity();
  scene.candidates = {c};
  return scene;
}

std::string SceneText() { return SceneToJson(Scene()); }

const std::string kBopCamera = R"({"0": {"cam_K": [600, 0, 320, 0, 600, 240, 0, 0, 1], "depth_scale": 1.0}})";

TEST(JsonInputs, TheBaseDocumentsLoad) {
  // The refusals below are of one change each to these.
  EXPECT_EQ(WireframeFromJson(kWireframe, "w.json").num_segments(), 1);
  EXPECT_NO_THROW(GripperFromJson(GripperText(), "g.json"));
  EXPECT_EQ(GraspSetFromJson(GraspSetText(), "grasps.json").grasps.size(), 1u);
  EXPECT_EQ(SceneFromJson(SceneText(), "scene.json").candidates.size(), 1u);
  testing::ScratchDir dir;
  dir.write("camera.json", kBopCamera);
  EXPECT_DOUBLE_EQ(LoadBopCamera(dir.file("camera.json")).intrinsics.fx, 600);
}

TEST(JsonInputs, NumbersBeyondADoubleNameTheirField) {
  const std::string w = "w.json", g = "g.json", s = "grasps.json", sc = "scene.json";
  ExpectRefused([&] { WireframeFromJson(With(kWireframe, "/segments/0/a/1", "1e999"), w); }, w,
                "w.json: segments[0].a[1]: expected a finite number, got 1e999");
  ExpectRefused([&] { WireframeFromJson(With(kWireframe, "/segments/0/b/2", "-1e999"), w); }, w,
                "segments[0].b[2]: expected a finite number, got -1e999");
  ExpectRefused([&] { GripperFromJson(With(GripperText(), "/finger/width", "1e999"), g); }, g,
                "g.json: finger.width: expected a finite number, got 1e999");
  ExpectRefused([&] { GripperFromJson(With(GripperText(), "/tip", "-1e999"), g); }, g,
                "g.json: tip: expected a finite number, got -1e999");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/grasps/0/pose/quaternion/2", "-1e999"), s); }, s,
                "grasps.json: grasps[0].pose.quaternion[2]: expected a finite number, got -1e999");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/parameters/mu", "1e999"), s); }, s,
                "grasps.json: parameters.mu: expected a finite number, got 1e999");
  ExpectRefused([&] { SceneFromJson(With(SceneText(), "/candidates/0/camera_from_part/position/2", "1e999"), sc); }, sc,
                "scene.json: candidates[0].camera_from_part.position[2]: expected a finite number, got 1e999");
  ExpectRefused([&] { SceneFromJson(With(SceneText(), "/camera/K/0/0", "-1e999"), sc); }, sc,
                "scene.json: camera.K[0][0]: expected a finite number, got -1e999");
  ExpectRefused([&] { PoseFromJson(R"({"position": [1e999, 0, 0], "quaternion": [0, 0, 0, 1]})", "cHp"); }, "cHp",
                "cHp: position[0]: expected a finite number, got 1e999");
  // A number that is the whole document has no field: its line and column instead.
  ExpectRefused([&] { PoseFromJson("\n  1e999", "cHp"); }, "cHp",
                "cHp: line 2, column 3: number 1e999 is beyond the range of a double");

  testing::ScratchDir dir;
  dir.write("poses.json", With(R"({"format": "bestpick.grasp_poses", "version": 1, "poses": [{"name": "top",
      "pose": {"position": [0, 0, 0.1], "quaternion": [0, 0, 0, 1]}}]})",
                               "/poses/0/pose/position/0", "1e999"));
  ExpectRefused([&] { LoadGraspPoses(dir.file("poses.json")); }, dir.file("poses.json"),
                "poses[0].pose.position[0]: expected a finite number, got 1e999");
  dir.write("camera.json", With(kBopCamera, "/0/cam_K/0", "1e999"));
  ExpectRefused([&] { LoadBopCamera(dir.file("camera.json")); }, dir.file("camera.json"),
                "[\"0\"].cam_K[0]: expected a finite number, got 1e999");
  dir.write("camera.json",
            With(R"({"fx": 600, "fy": 600, "cx": 320, "cy": 240, "width": 640, "height": 480})", "/cy", "-1e999"));
  ExpectRefused([&] { LoadBopCamera(dir.file("camera.json")); }, dir.file("camera.json"),
                "cy: expected a finite number, got -1e999");
}

TEST(JsonInputs, SyntaxErrorsGiveTheLineAndColumn) {
  const std::string w = "w.json";
  ExpectRefused([&] { WireframeFromJson("{\n  \"format\": tru\n}", w); }, w, "w.json: line 2, column ");
  ExpectRefused([&] { WireframeFromJson(kWireframe.substr(0, 32), w); }, w,
                "w.json: line 1, column 33: unexpected end of file, expected string literal");
  ExpectRefused([&] { WireframeFromJson(kWireframe.substr(0, 40), w); }, w,
                "w.json: line 1, column 41: unexpected end of file in a string");
  ExpectRefused([&] { WireframeFromJson("", w); }, w, "w.json: line 1, column 1: unexpected end of file");
  // Cut inside a number or a literal: still the end of the file, not "invalid number".
  ExpectRefused([&] { WireframeFromJson("{\"version\": 1.", w); }, w,
                "w.json: line 1, column 15: unexpected end of file");
  ExpectRefused([&] { WireframeFromJson("{\"version\": tr", w); }, w,
                "w.json: line 1, column 15: unexpected end of file");
  ExpectRefused([&] { WireframeFromJson(R"({"format" "bestpick.wireframe"})", w); }, w,
                "w.json: line 1, column 11: unexpected string literal, expected ':'");
  ExpectRefused([&] { WireframeFromJson("{\"format\": 1,}", w); }, w,
                "w.json: line 1, column 14: unexpected '}', expected string literal");
  ExpectRefused([&] { WireframeFromJson("{\"a\": 1} x", w); }, w,
                "w.json: line 1, column 10: not a JSON value, expected end of file");
}

TEST(JsonInputs, InvalidUtf8IsRefusedWithItsPlace) {
  const std::string w = "w.json";
  // A byte 0xFF inside a string (the 21st character of line 2), a lone continuation byte, a truncated sequence
  // (seen at the byte after it).
  ExpectRefused([&] { WireframeFromJson("{\n \"format\": \"bestpick\xff\"}", w); }, w,
                "w.json: line 2, column 21: invalid UTF-8 in a string");
  ExpectRefused([&] { WireframeFromJson("{\"format\": \"\x80\"}", w); }, w, "line 1, column 13: invalid UTF-8");
  ExpectRefused([&] { WireframeFromJson("{\"format\": \"\xc3\"}", w); }, w, "line 1, column 14: invalid UTF-8");
  // Outside a string, the byte is no JSON value at all.
  ExpectRefused([&] { WireframeFromJson("{\"format\": \xff}", w); }, w, "line 1, column 12: not a JSON value");
  // The column counts characters: "é" is one.
  ExpectRefused([&] { WireframeFromJson("{\"é\": \"\xff\"}", w); }, w, "line 1, column 8: invalid UTF-8");
}

TEST(JsonInputs, DeepNestingIsRefusedWithItsPlace) {
  const std::string sc = "scene.json";
  std::string deep = std::string(100, '[') + std::string(100, ']');
  ExpectRefused([&] { SceneFromJson(With(SceneText(), "/generator", deep), sc); }, sc,
                "arrays and objects nested deeper than 64 levels");
  ExpectRefused([&] { PoseFromJson(std::string(1000000, '['), "cHp"); }, "cHp",
                "cHp: line 1, column 65: arrays and objects nested deeper than 64 levels");
  // Brackets in strings are no nesting; 60 levels are fine.
  const std::string shallow = std::string(59, '[') + "\"[[[[[[[[[[\"" + std::string(59, ']');
  const io::SceneDescription back = SceneFromJson(With(SceneText(), "/generator", shallow), sc);
  EXPECT_EQ(back.generator_json.size(), shallow.size());
}

TEST(JsonInputs, ArraysOfTheWrongSizeAndHugeFiles) {
  const std::string w = "w.json", sc = "scene.json";
  Json million = Json::array();
  for (int i = 0; i < 1000000; ++i) million.push_back(0);
  ExpectRefused([&] { WireframeFromJson(With(kWireframe, "/segments/0/a", million.dump()), w); }, w,
                "w.json: segments[0].a: expected 3 coordinates, got 1000000");
  ExpectRefused([&] { WireframeFromJson(With(kWireframe, "/segments", "[]"), w); }, w,
                "w.json: segments: expected a non-empty array, got an empty one");
  Json candidates = Json::parse(SceneText())["candidates"];
  while (candidates.size() <= 500) candidates.push_back(candidates[0]);
  ExpectRefused([&] { SceneFromJson(With(SceneText(), "/candidates", candidates.dump()), sc); }, sc,
                "scene.json: candidates: expected an array of 1 to 500, got 501");
  ExpectRefused([&] { SceneFromJson(With(SceneText(), "/camera/K", "[[1, 0, 0], [0, 1, 0]]"), sc); }, sc,
                "scene.json: camera.K: expected an array of 3, got 2");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/grasps/0/pose/quaternion", "[0, 0, 1]"), "s.json"); },
                "s.json", "s.json: grasps[0].pose.quaternion: expected 4 numbers, got 3");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/grasps/0/contacts/normals", "[[1, 0, 0]]"), "s.json"); },
                "s.json", "s.json: grasps[0].contacts.normals: expected 2 normals, one per point, got 1");
  // A file above the limit is refused by its size, before a byte is read (a sparse file: no disk used).
  testing::ScratchDir dir;
  const std::string big = dir.file("big.json");
  std::ofstream(big).put('{');
  std::filesystem::resize_file(big, (std::uintmax_t{256} << 20) + 1);
  ExpectRefused([&] { LoadWireframe(big); }, big, "above the limit of 256 MiB for a JSON file");
  // A device has no size: it is read up to the limit, not without end.
  ExpectRefused([&] { LoadWireframe("/dev/zero"); }, "/dev/zero", "/dev/zero: above the limit of 256 MiB");
  ExpectRefused([&] { LoadWireframe(dir.file("none.json")); }, dir.file("none.json"), "none.json: no such file");
  ExpectRefused([&] { LoadWireframe(dir.path_string()); }, dir.path_string(), "is a directory, expected a file");
}

TEST(JsonInputs, WrongTypesAndMissingFields) {
  const std::string g = "g.json", s = "s.json";
  ExpectRefused([&] { GripperFromJson(With(GripperText(), "/opening", "\"0.08\""), g); }, g,
                "g.json: opening: expected a length > 0 and at most 1000 m, got \"0.08\"");
  ExpectRefused([&] { GripperFromJson(Without(GripperText(), "/finger/width"), g); }, g,
                "g.json: finger.width: expected a length > 0 and at most 1000 m, got nothing (the field is missing)");
  ExpectRefused([&] { GripperFromJson(With(GripperText(), "/finger", "[1, 2]"), g); }, g,
                "g.json: finger: expected an object with a field 'thickness', got an array of 2");
  ExpectRefused([&] { GripperFromJson("[]", g); }, g, "g.json: expected an object with a field 'format', got an array");
  ExpectRefused([&] { GripperFromJson(With(GripperText(), "/version", "2"), g); }, g,
                "g.json: version: expected 1 (the version this bestpick reads), got 2");
  ExpectRefused([&] { GripperFromJson(With(GripperText(), "/format", "\"bestpick.grasps\""), g); }, g,
                "g.json: format: expected \"bestpick.gripper\", got \"bestpick.grasps\"");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/grasps", "{}"), s); }, s,
                "s.json: grasps: expected an array, got an object");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/grasps/0/feasible", "1"), s); }, s,
                "s.json: grasps[0].feasible: expected true or false, got 1");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/grasps/0/grid", "[0, 1.5, 2, 3]"), s); }, s,
                "s.json: grasps[0].grid[1]: expected an integer");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/part/name", "null"), s); }, s,
                "s.json: part.name: expected a string, got null");
  // A long or multi-line string is shown short and escaped: the message stays one line.
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/grasps/0/q", "\"a\\nb\""), s); }, s,
                "s.json: grasps[0].q: expected a number, got \"a\\nb\"");
}

TEST(JsonInputs, IntegersOutOfRangeNameTheirField) {
  const std::string s = "s.json", sc = "scene.json";
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/parameters/cone_edges", "18446744073709551616"), s); }, s,
                "s.json: parameters.cone_edges: expected an integer in 3..32, got 1.8446744073709552e+19");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/parameters/cone_edges", "2147483648"), s); }, s,
                "parameters.cone_edges: expected an integer in 3..32, got 2147483648");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/funnel/samples", "-1"), s); }, s,
                "s.json: funnel.samples: expected a count (an integer >= 0), got -1");
  ExpectRefused([&] { GraspSetFromJson(With(GraspSetText(), "/grasps/0/id", "99999999999999999999"), s); }, s,
                "grasps[0].id: expected an integer in -2147483648..2147483647, got 1e+20");
  ExpectRefused([&] { SceneFromJson(With(SceneText(), "/candidates/0/id", "99999999999999999999"), sc); }, sc,
                "scene.json: candidates[0].id: expected an integer");
  ExpectRefused([&] { SceneFromJson(With(SceneText(), "/camera/width", "9223372036854775808"), sc); }, sc,
                "scene.json: camera.width: expected an integer in 1..20000, got 9223372036854775808");
  ExpectRefused([&] { SceneFromJson(With(SceneText(), "/stereo/p1", "-9223372036854775809"), sc); }, sc,
                "scene.json: stereo.p1: expected an integer");
}

TEST(JsonInputs, ImplausibleGraspSetsAreRefused) {
  const std::string s = "s.json";
  const std::string text = GraspSetText();
  ExpectRefused([&] { GraspSetFromJson(With(text, "/part/unit", "\"furlong\""), s); }, s,
                "s.json: part.unit: expected one of \"m\", \"cm\", \"mm\", \"inch\", got \"furlong\"");
  ExpectRefused([&] { GraspSetFromJson(With(text, "/grasps/0/contacts/normals/1", "[0, 0, 0]"), s); }, s,
                "s.json: grasps[0].contacts.normals[1]: expected a unit normal");
  ExpectRefused([&] { GraspSetFromJson(With(text, "/grasps/0/pose/position/0", "1e300"), s); }, s,
                "s.json: grasps[0].pose.position[0]: expected a coordinate within +-1000 m, got 1e+300");
  ExpectRefused([&] { GraspSetFromJson(With(text, "/grasps/0/contacts/points/0/2", "-2000"), s); }, s,
                "s.json: grasps[0].contacts.points[0][2]: expected a coordinate within +-1000 m, got -2000");
  // An empty or malformed hash would switch off the check that the set was made for this part and gripper.
  ExpectRefused([&] { GraspSetFromJson(With(text, "/part/hash", "\"\""), s); }, s,
                "s.json: part.hash: expected a content hash \"fnv1a64:\" + 16 hex digits, got \"\"");
  ExpectRefused([&] { GraspSetFromJson(With(text, "/gripper/hash", "\"\""), s); }, s, "s.json: gripper.hash: ");
  ExpectRefused([&] { GraspSetFromJson(With(text, "/gripper/hash", "\"fnv1a64:0123456789abcdeg\""), s); }, s,
                "s.json: gripper.hash: expected a content hash");
  ExpectRefused([&] { GraspSetFromJson(With(text, "/gripper/hash", "\"fnv1a64:0123\""), s); }, s, "gripper.hash");
  ExpectRefused([&] { GraspSetFromJson(Without(text, "/part/hash"), s); }, s,
                "part.hash: expected a string, got nothing (the field is missing)");
  ExpectRefused([&] { GraspSetFromJson(With(text, "/parameters/step", "0"), s); }, s, "s.json: parameters.step: ");
  ExpectRefused([&] { GraspSetFromJson(With(text, "/parameters/contact_model", "\"finger\""), s); }, s,
                "s.json: parameters.contact_model: expected \"plane\" or \"pad\", got \"finger\"");
  // The hash of a set written by bestpick reads back.
  EXPECT_EQ(GraspSetFromJson(text, s).gripper_hash, quality::ContentHash(gripper::Gripper::Default()));
}

TEST(JsonInputs, ImplausibleWireframesAndGrippersAreRefused) {
  const std::string w = "w.json", g = "g.json";
  ExpectRefused([&] { WireframeFromJson(With(kWireframe, "/segments/0/b/0", "1e300"), w); }, w,
                "w.json: segments[0].b[0]: expected a coordinate within +-1000 m, got 1e+300");
  // The limit is 1 km in the file's own unit.
  const std::string in_mm = With(kWireframe, "/unit", "\"mm\"");
  EXPECT_NO_THROW(WireframeFromJson(With(in_mm, "/segments/0/b/0", "900000"), w));
  ExpectRefused([&] { WireframeFromJson(With(in_mm, "/segments/0/b/0", "2e6"), w); }, w,
                "w.json: segments[0].b[0]: expected a coordinate within +-1e+06 (1 km), got 2000000");
  ExpectRefused([&] { WireframeFromJson(With(kWireframe, "/unit", "\"furlong\""), w); }, w,
                "w.json: unit: expected one of \"m\", \"cm\", \"mm\", \"inch\", got \"furlong\"");
  ExpectRefused([&] { GripperFromJson(With(GripperText(), "/finger/width", "18446744073709551616"), g); }, g,
                "g.json: finger.width: expected a length > 0 and at most 1000 m, got 1.8446744073709552e+19");
  ExpectRefused([&] { GripperFromJson(With(GripperText(), "/palm/size/1", "1e30"), g); }, g,
                "g.json: palm.size[1]: expected a length > 0 and at most 1000 m, got 1e+30");
  ExpectRefused([&] { GripperFromJson(With(GripperText(), "/opening", "-0.08"), g); }, g, "g.json: opening: ");
}

TEST(JsonInputs, ImplausibleScenesAndCamerasAreRefused) {
  const std::string sc = "scene.json";
  const std::string text = SceneText();
  ExpectRefused([&] { SceneFromJson(With(text, "/candidates", "[]"), sc); }, sc,
                "scene.json: candidates: expected a non-empty array, got an empty one");
  ExpectRefused([&] { SceneFromJson(With(text, "/camera/K/0/0", "1e-300"), sc); }, sc,
                "scene.json: camera.K[0][0]: expected a number in [1, 1e+06], got 1e-300");
  ExpectRefused([&] { SceneFromJson(With(text, "/camera/K/1/1", "1e300"), sc); }, sc,
                "scene.json: camera.K[1][1]: expected a number in [1, 1e+06], got 1e+300");
  ExpectRefused([&] { SceneFromJson(With(text, "/camera/K/1/2", "1e300"), sc); }, sc, "scene.json: camera.K[1][2]: ");
  ExpectRefused([&] { SceneFromJson(With(text, "/camera/width", "0"), sc); }, sc,
                "scene.json: camera.width: expected an integer in 1..20000, got 0");
  ExpectRefused([&] { SceneFromJson(With(text, "/camera/height", "20001"), sc); }, sc,
                "scene.json: camera.height: expected an integer in 1..20000, got 20001");
  ExpectRefused([&] { SceneFromJson(With(text, "/candidates/0/camera_from_part/position/0", "1e300"), sc); }, sc,
                "scene.json: candidates[0].camera_from_part.position[0]: expected a coordinate within +-1000 m");
  ExpectRefused([&] { SceneFromJson(With(text, "/camera/baseline", "0"), sc); }, sc, "scene.json: camera.baseline: ");
  ExpectRefused([&] { SceneFromJson(With(text, "/stereo/num_disparities", "1000000"), sc); }, sc,
                "scene.json: stereo.num_disparities: expected an integer in 1..20000");
  ExpectRefused([&] { SceneFromJson(With(text, "/candidates/0/part_index", "0"), sc); }, sc,
                "scene.json: candidates[0].part_index: expected no part index (ground_truth has no parts), got 0");
  ExpectRefused([&] { SceneFromJson(With(text, "/part", R"({"path": "p.ply", "unit": "furlong"})"), sc); }, sc,
                "scene.json: part.unit: expected one of");

  testing::ScratchDir dir;
  const std::string camera = dir.file("camera.json");
  dir.write("camera.json", With(kBopCamera, "/0/cam_K/0", "1e300"));
  ExpectRefused([&] { LoadBopCamera(camera); }, camera,
                "[\"0\"].cam_K[0]: expected a number in [1, 1e+06], got 1e+300");
  dir.write("camera.json", With(kBopCamera, "/0/cam_K/4", "1e-300"));
  ExpectRefused([&] { LoadBopCamera(camera); }, camera, "[\"0\"].cam_K[4]: expected a number in [1, 1e+06]");
  dir.write("camera.json", R"({"fx": 600, "fy": 600, "cx": 320, "cy": 240, "width": 0, "height": 480})");
  ExpectRefused([&] { LoadBopCamera(camera); }, camera, "width: expected an integer in 1..20000, got 0");
  dir.write("camera.json", R"({"fx": 1e300, "fy": 600, "cx": 320, "cy": 240})");
  ExpectRefused([&] { LoadBopCamera(camera); }, camera, "fx: expected a number in [1, 1e+06], got 1e+300");
  dir.write("camera.json", With(kBopCamera, "/0/depth_scale", "1e9"));
  ExpectRefused([&] { LoadBopCamera(camera); }, camera, "[\"0\"].depth_scale: expected a depth scale");
  ExpectRefused([&] { LoadBopCamera(camera, "7"); }, camera, "expected an entry for image id '7', got none");
}

}  // namespace
}  // namespace bestpick::io
