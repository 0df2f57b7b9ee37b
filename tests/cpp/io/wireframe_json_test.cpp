#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/io/wireframe_json.hpp"
#include "test_util.hpp"

namespace bestpick::io {
// The test speaks the modules around this one.
namespace {

TEST(WireframeJson, RoundTripIsExact) {
  testing::ScratchDir dir;
  const mesh::Wireframe w({{Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.1, 0.2, 0.7)},
                           {Eigen::Vector3d(1.0 / 3, 0, 0), Eigen::Vector3d(0, 2.0 / 3, 0)}});
  SaveWireframe(w, dir.file("w.json"));
  const mesh::Wireframe back = LoadWireframe(dir.file("w.json"));
  ASSERT_EQ(back.num_segments(), 2);
  EXPECT_EQ(back.segments()[1].a, w.segments()[1].a);
  EXPECT_EQ(back.segments()[1].b, w.segments()[1].b);
  EXPECT_NEAR(back.total_length(), 0.4 + std::sqrt(5.0) / 3, 1e-15);
}

TEST(WireframeJson, OptionalUnitScalesToMetres) {
  const mesh::Wireframe w = WireframeFromJson(
      R"({"format": "bestpick.wireframe", "version": 1, "unit": "mm", "segments": [{"a": [0, 0, 0], "b": [0, 0, 25]}]})");
  EXPECT_DOUBLE_EQ(w.segments()[0].b.z(), 0.025);
  BESTPICK_EXPECT_THROWS_MESSAGE(
      WireframeFromJson(
          R"({"format": "bestpick.wireframe", "version": 1, "unit": "ft", "segments": [{"a": [0, 0, 0], "b": [0, 0, 1]}]})",
          "w.json"),
      InputError, "w.json: unit: expected one of \"m\", \"cm\", \"mm\", \"inch\", got \"ft\"");
}

TEST(WireframeJson, BadFiles) {
  const std::string head = R"({"format": "bestpick.wireframe", "version": 1, "segments": )";
  BESTPICK_EXPECT_THROWS_MESSAGE(WireframeFromJson(head + "[]}", "w.json"), InputError,
                                 "w.json: segments: expected a non-empty array, got an empty one");
  BESTPICK_EXPECT_THROWS_MESSAGE(WireframeFromJson(head + R"([{"a": [0, 0, 0], "b": [0, 0]}]})", "w.json"), InputError,
                                 "w.json: segments\\[0\\].b: expected 3 coordinates, got 2");
  BESTPICK_EXPECT_THROWS_MESSAGE(WireframeFromJson(head + R"([{"a": [0, 0, 0], "b": [0, 0, 0]}]})", "w.json"),
                                 InputError, "^w.json: segments\\[0\\]: expected a segment of length > 0, got a = b$");
  std::string many = head + "[";
  for (int i = 0; i <= mesh::kMaxWireframeSegments; ++i)
    many += std::string(i ? ", " : "") + R"({"a": [0, 0, 0], "b": [0, 0, 0.01]})";
  BESTPICK_EXPECT_THROWS_MESSAGE(WireframeFromJson(many + "]}", "w.json"), InputError,
                                 "^w.json: segments: expected an array of 1 to 1000, got 1001$");
  BESTPICK_EXPECT_THROWS_MESSAGE(WireframeFromJson(R"({"format": "bestpick.gripper", "version": 1})", "w.json"),
                                 InputError,
                                 "w.json: format: expected \"bestpick.wireframe\", got \"bestpick.gripper\"");
  BESTPICK_EXPECT_THROWS_MESSAGE(WireframeFromJson(head + R"([{"a": [0, 0, 0], "b": [0, 0, 1]})", "w.json"), InputError,
                                 "w.json: line 1, column [0-9]+: unexpected end of file");  // truncated
}

}  // namespace
}  // namespace bestpick::io
