// LoadBopCamera on the three shapes BOP datasets ship (a per-image scene_camera.json, one entry alone, a dataset
// camera.json), with the values read back and the entry chosen.
#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/io/bop_camera.hpp"
#include "test_util.hpp"

namespace bestpick::io {
// The test speaks the modules around this one.
namespace {

class BopCameraFiles : public ::testing::Test {
 protected:
  testing::ScratchDir dir;
};

TEST_F(BopCameraFiles, APerImageFileGivesTheLowestIdOrTheOneAskedFor) {
  // Ids in numeric order, not text order: "9" comes before "10".
  dir.write("scene_camera.json", R"({
    "10": {"cam_K": [1100, 0, 1030.5, 0, 1101, 770.25, 0, 0, 1], "depth_scale": 0.1},
    "9":  {"cam_K": [1075.5, 0, 1031, 0, 1076, 771, 0, 0, 1], "depth_scale": 0.25, "cam_R_w2c": [1, 0, 0, 0, 1, 0, 0, 0, 1]}
  })");
  const BopCamera lowest = LoadBopCamera(dir.file("scene_camera.json"));
  EXPECT_DOUBLE_EQ(lowest.intrinsics.fx, 1075.5);
  EXPECT_DOUBLE_EQ(lowest.intrinsics.fy, 1076);
  EXPECT_DOUBLE_EQ(lowest.intrinsics.cx, 1031);
  EXPECT_DOUBLE_EQ(lowest.intrinsics.cy, 771);
  EXPECT_DOUBLE_EQ(lowest.depth_metres_per_count, 0.25e-3);
  EXPECT_EQ(lowest.intrinsics.width, 0);  // no size in the file: the depth image gives it
  EXPECT_EQ(lowest.intrinsics.height, 0);
  const BopCamera ten = LoadBopCamera(dir.file("scene_camera.json"), "10");
  EXPECT_DOUBLE_EQ(ten.intrinsics.fx, 1100);
  EXPECT_DOUBLE_EQ(ten.intrinsics.cy, 770.25);
  EXPECT_DOUBLE_EQ(ten.depth_metres_per_count, 0.1e-3);
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadBopCamera(dir.file("scene_camera.json"), "11"), InputError,
                                 "scene_camera.json: expected an entry for image id '11', got none$");
}

TEST_F(BopCameraFiles, OneEntryAloneAndADatasetCameraFile) {
  dir.write("entry.json", R"({"cam_K": [600, 0, 320, 0, 610, 240, 0, 0, 1]})");
  const BopCamera entry = LoadBopCamera(dir.file("entry.json"));
  EXPECT_DOUBLE_EQ(entry.intrinsics.fy, 610);
  EXPECT_DOUBLE_EQ(entry.depth_metres_per_count, 1e-3);  // no depth_scale: 1 mm a count
  dir.write(
      "camera.json",
      R"({"fx": 1122.5, "fy": 1123, "cx": 1031.5, "cy": 771.5, "width": 2064, "height": 1544, "depth_scale": 0.1})");
  const BopCamera dataset = LoadBopCamera(dir.file("camera.json"));
  EXPECT_DOUBLE_EQ(dataset.intrinsics.fx, 1122.5);
  EXPECT_DOUBLE_EQ(dataset.intrinsics.cx, 1031.5);
  EXPECT_EQ(dataset.intrinsics.width, 2064);
  EXPECT_EQ(dataset.intrinsics.height, 1544);
  EXPECT_DOUBLE_EQ(dataset.depth_metres_per_count, 0.1e-3);
}

TEST_F(BopCameraFiles, RefusesWhatIsNoCameraFile) {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {R"([1, 2, 3])", "c.json: expected an object"},
      {R"({"0": 5, "note": "x"})", "c.json: expected 'cam_K' or per-image entries with 'cam_K', got neither$"},
      {R"({"0": {"depth_scale": 1}})", "c.json: \\[\"0\"\\]: expected an object with 'cam_K' \\(or fx, fy, cx, cy\\)"},
      {R"({"cam_K": [600, 0, 320, 0, 600, 240, 0, 0, 1], "depth_scale": 2000})",
       "c.json: depth_scale: expected a depth scale > 0 and at most 1000 mm per count"},
      {R"({"fx": 600, "fy": 600, "cx": 320, "cy": 240, "width": 640})", "c.json: height: expected"},
  };
  for (const auto& c : cases) {
    dir.write("c.json", c.text);
    BESTPICK_EXPECT_THROWS_MESSAGE(LoadBopCamera(dir.file("c.json")), InputError, c.expected);
  }
}

}  // namespace
}  // namespace bestpick::io
