#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bestpick/core/content_hash.hpp"
#include "bestpick/core/error.hpp"
#include "bestpick/gripper/content_hash.hpp"
#include "bestpick/gripper/gripper.hpp"
#include "bestpick/io/gripper_json.hpp"
#include "test_util.hpp"

namespace bestpick::gripper {
namespace {

TEST(Gripper, DefaultGeometryFollowsDesign) {
  const Gripper g = Gripper::Default();
  EXPECT_DOUBLE_EQ(g.opening(), 0.08);
  const Box right = g.Finger(+1), left = g.Finger(-1), palm = g.Palm();
  // Inner faces at x = ±w/2, tips at z = +tip.
  EXPECT_DOUBLE_EQ(right.X_GB.translation().x() - right.size.x() / 2, 0.04);
  EXPECT_DOUBLE_EQ(left.X_GB.translation().x() + left.size.x() / 2, -0.04);
  EXPECT_NEAR(right.X_GB.translation().z() + right.size.z() / 2, g.params().tip, 1e-15);
  // The palm sits right behind the fingers.
  EXPECT_NEAR(palm.X_GB.translation().z() + palm.size.z() / 2, right.X_GB.translation().z() - right.size.z() / 2,
              1e-15);
  EXPECT_EQ(g.Bodies().size(), 3u);
  EXPECT_EQ(g.psi_half_extents(), Eigen::Vector2d(0.04, 0.01));
}

// The hash comes from the parameters, in the frozen text of gripper file version 1: for a version-1 file it is the
// hash of the file's own text, as grasp files written before the hash moved to the gripper module recorded it.
TEST(Gripper, ContentHashIsTheHashOfTheVersionOneFileText) {
  ParallelGripperParams odd;
  odd.name = "odd \"name\" \u00e9";
  odd.opening = 0.0731;
  odd.finger_thickness = 1.0 / 3.0 * 0.01;
  odd.finger_width = 0.0125;
  odd.finger_length = 0.0451;
  odd.tip = 0.002;
  odd.palm_size = {0.1, 0.0333, 1.5e-3};
  for (const Gripper& g : {Gripper::Default(), Gripper::Parallel(odd)}) {
    EXPECT_EQ(ComputeContentHash(g), ContentHashOfBytes(io::GripperToJson(g))) << g.name();
  }
  EXPECT_EQ(ComputeContentHash(Gripper::Default()), "fnv1a64:5da8548251f4324f");  // data/grippers/default.json's
  EXPECT_NE(ComputeContentHash(Gripper::Default()), ComputeContentHash(Gripper::Parallel(odd)));
}

// The flange-to-TCP offset is read and written, and changes no grasp: it is not part of the hash.
TEST(Gripper, FlangeFromTcpRoundTripsAndLeavesTheHash) {
  ParallelGripperParams p;
  p.flange_from_tcp = Eigen::Translation3d(0, 0.01, 0.12) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  const Gripper mounted = Gripper::Parallel(p);
  const Gripper back = io::GripperFromJson(io::GripperToJson(mounted), "g.json");
  ASSERT_TRUE(back.params().flange_from_tcp.has_value());
  EXPECT_TRUE(back.params().flange_from_tcp->isApprox(*p.flange_from_tcp, 1e-12));
  EXPECT_FALSE(io::GripperFromJson(io::GripperToJson(Gripper::Default()), "g.json").params().flange_from_tcp);
  ParallelGripperParams bare = p;
  bare.flange_from_tcp.reset();
  EXPECT_EQ(ComputeContentHash(mounted), ComputeContentHash(Gripper::Parallel(bare)));
  std::string broken = io::GripperToJson(mounted);
  broken.replace(broken.find("\"quaternion\""), 12, "\"quaternium\"");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(broken, "g.json"), InputError, "g.json: flange_from_tcp");
}

TEST(Gripper, ClearanceLevelsScaleFingersAboutTheirCentres) {
  const Gripper g = Gripper::Default();
  const Box base = g.Finger(+1);
  const Box level3 = g.Finger(+1, Clearance::Level(3));
  EXPECT_EQ(level3.X_GB.translation(), base.X_GB.translation());
  EXPECT_NEAR(level3.size.x(), 1.4 * base.size.x(), 1e-15);
  EXPECT_NEAR(level3.size.y(), 1.4 * base.size.y(), 1e-15);
  EXPECT_NEAR(level3.size.z(), 1.07 * base.size.z(), 1e-15);
  const Box level2 = g.Finger(-1, Clearance::Level(2));
  EXPECT_NEAR(level2.size.z(), 1.035 * base.size.z(), 1e-15);
  const Box margin = g.Finger(+1, Clearance::Margin(0.002));
  EXPECT_NEAR(margin.size.x(), base.size.x() + 0.004, 1e-15);
  // The palm is never enlarged.
  EXPECT_EQ(g.Bodies(Clearance::Level(3))[2].size, g.Palm().size);
  BESTPICK_EXPECT_THROWS_MESSAGE(Clearance::Level(4), InputError, "clearance level: expected 1, 2 or 3, got 4");
  BESTPICK_EXPECT_THROWS_MESSAGE(Clearance::Margin(-1), InputError, "margin must be finite and >= 0");
}

TEST(Gripper, BadDimensions) {
  ParallelGripperParams p;
  p.opening = -0.01;
  BESTPICK_EXPECT_THROWS_MESSAGE(Gripper::Parallel(p), InputError,
                                 "opening must be between 0.1 mm and 10 m, got -10 mm");
  p = {};
  p.palm_size.x() = 0.05;
  BESTPICK_EXPECT_THROWS_MESSAGE(Gripper::Parallel(p), InputError, "palm size x .* must span the open fingers");
  p = {};
  p.tip = p.finger_length;
  BESTPICK_EXPECT_THROWS_MESSAGE(Gripper::Parallel(p), InputError,
                                 "tip must be at least 0.1 mm and shorter than the finger");
}

// The hostile-input campaign's grippers: 1e6 m and 1e-12 m fingers and palms were accepted, and a finger width of
// 2^64 or 1e30 made generation loop for ever.
TEST(Gripper, ImplausibleDimensionsAreRefusedNamingTheDimension) {
  const struct {
    double value;
    const char* found;
  } cases[] = {{1e6, "1e\\+06 m"}, {1e-12, "1e-09 mm"}, {18446744073709551616.0, "1.845e\\+19 m"}, {1e30, "1e\\+30 m"}};
  for (const auto& c : cases) {
    ParallelGripperParams p;
    p.finger_width = c.value;
    BESTPICK_EXPECT_THROWS_MESSAGE(
        Gripper::Parallel(p), InputError,
        std::string("gripper: finger width must be between 0.1 mm and 10 m, got ") + c.found);
    p = {};
    p.palm_size.z() = c.value;
    BESTPICK_EXPECT_THROWS_MESSAGE(Gripper::Parallel(p), InputError, "gripper: palm size z must be between");
  }
  ParallelGripperParams p;
  p.tip = 0;  // the pads would touch the part only at their very edge
  BESTPICK_EXPECT_THROWS_MESSAGE(Gripper::Parallel(p), InputError, "gripper: tip must be at least 0.1 mm");
  // The limits themselves are accepted.
  p = {};
  p.finger_thickness = kMinDimension;
  p.tip = kMinDimension;
  EXPECT_NO_THROW(Gripper::Parallel(p));
  p.opening = 1.0;
  p.palm_size = {kMaxDimension, 0.1, 0.1};
  EXPECT_NO_THROW(Gripper::Parallel(p));
}

TEST(GripperJson, RoundTripAndShippedDefault) {
  testing::ScratchDir dir;
  const Gripper g = Gripper::Default();
  io::SaveGripper(g, dir.file("g.json"));
  EXPECT_EQ(io::GripperToJson(io::LoadGripper(dir.file("g.json"))), io::GripperToJson(g));
  // data/grippers/default.json is Gripper::Default() written out.
  EXPECT_EQ(io::GripperToJson(io::LoadGripper(testing::ProjectData("grippers/default.json"))), io::GripperToJson(g));
}

TEST(GripperJson, BadFiles) {
  testing::ScratchDir dir;
  BESTPICK_EXPECT_THROWS_MESSAGE(io::LoadGripper(dir.file("none.json")), InputError, "none.json: no such file");
  dir.write("bad.json", "{\"format\": \"bestpick.gripper\", ");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::LoadGripper(dir.file("bad.json")), InputError,
                                 "bad.json: line 1, column 32: unexpected end of file");
  std::string text = io::GripperToJson(Gripper::Default());
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(replaced("\"version\": 1", "\"version\": 9"), "g.json"),
                                 InputError,
                                 "g.json: version: expected 1 \\(the version this bestpick reads\\), got 9");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(replaced("\"opening\": 0.08", "\"opening\": \"wide\""), "g.json"),
                                 InputError, "g.json: opening: expected a length > 0 and at most 1000 m, got \"wide\"");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(replaced("\"opening\": 0.08", "\"opening\": -0.08"), "g.json"),
                                 InputError, "g.json: opening: expected a length > 0 and at most 1000 m, got -0.08");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(replaced("\"opening\": 0.08,", ""), "g.json"), InputError,
                                 "g.json: opening: expected a length .*, got nothing \\(the field is missing\\)");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(replaced("\"parallel\"", "\"vacuum\""), "g.json"), InputError,
                                 "g.json: type: expected \"parallel\", got \"vacuum\"");
  // Implausible dimensions are named by their field, in the file's terms.
  const nlohmann::json good = nlohmann::json::parse(text);
  const auto with = [&](const nlohmann::json::json_pointer& field, double value) {
    nlohmann::json j = good;
    j[field] = value;
    return j.dump();
  };
  using Pointer = nlohmann::json::json_pointer;
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(with(Pointer("/finger/width"), 1e-6), "g.json"), InputError,
                                 "^g.json: finger.width: expected a length of 0.1 mm to 10 m, got 0.001 mm$");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(with(Pointer("/palm/size/2"), 100), "g.json"), InputError,
                                 "^g.json: palm.size\\[2\\]: expected a length of 0.1 mm to 10 m, got 100 m$");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(with(Pointer("/tip"), 0), "g.json"), InputError,
                                 "^g.json: tip: expected at least 0.1 mm and shorter than finger.length \\(.* mm\\), "
                                 "got 0 mm$");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GripperFromJson(with(Pointer("/palm/size/0"), 0.05), "g.json"), InputError,
                                 "^g.json: palm.size\\[0\\]: expected at least opening \\+ 2 × finger.thickness = "
                                 ".* mm \\(the palm spans the open fingers\\), got 50 mm$");
}

}  // namespace
}  // namespace bestpick::gripper
