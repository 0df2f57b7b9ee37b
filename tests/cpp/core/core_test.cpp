#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/core/pose.hpp"
#include "bestpick/core/progress.hpp"
#include "bestpick/core/units.hpp"
#include "test_util.hpp"

namespace bestpick {
namespace {

TEST(Errors, InputErrorIsAnErrorIsARuntimeError) {
  try {
    BESTPICK_CHECK_ARG(1 + 1 == 3, "expected arithmetic");
    FAIL();
  } catch (const InputError& e) {
    const std::runtime_error& base = e;
    EXPECT_NE(std::string(base.what()).find("expected arithmetic"), std::string::npos);
  }
  EXPECT_THROW(BESTPICK_DEMAND(false, "bug"), Error);
  try {
    BESTPICK_DEMAND(false, "bug");
  } catch (const InputError&) {
    FAIL() << "an internal error is not an input error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("internal error"), std::string::npos);
  }
}

TEST(Units, KnownAndUnknown) {
  EXPECT_EQ(UnitScale("m"), 1.0);
  EXPECT_EQ(UnitScale("mm"), 0.001);
  EXPECT_EQ(UnitScale("inch"), 0.0254);
  BESTPICK_EXPECT_THROWS_MESSAGE(UnitScale("furlong"), InputError,
                                 "unit: expected one of m, cm, mm, inch; got 'furlong'");
}

TEST(Pose, JsonRoundTrip) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.1, -0.25, 1.5);
  const Eigen::Isometry3d back = PoseFromJson(PoseToJson(pose));
  EXPECT_LT((back.matrix() - pose.matrix()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Pose, QuaternionIsRosOrderAndNormalised) {
  // 90° about z, given unnormalised (x, y, z, w) = 2 · (0, 0, sin 45°, cos 45°).
  const Eigen::Isometry3d pose =
      PoseFromJson(R"({"position": [1, 2, 3], "quaternion": [0, 0, 1.4142135623730951, 1.4142135623730951]})");
  EXPECT_NEAR((pose.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  EXPECT_EQ(pose.translation(), Eigen::Vector3d(1, 2, 3));
}

TEST(Pose, BadInputs) {
  BESTPICK_EXPECT_THROWS_MESSAGE(PoseFromJson("{", "cHp"), InputError, "cHp: line 1, column 2: unexpected end of file");
  BESTPICK_EXPECT_THROWS_MESSAGE(PoseFromJson(R"({"position": [1, 2]})", "cHp"), InputError,
                                 "cHp: position: expected 3 coordinates, got 2");
  BESTPICK_EXPECT_THROWS_MESSAGE(PoseFromJson(R"({"position": [1, 2, 3]})", "cHp"), InputError,
                                 "cHp: quaternion: expected 4 numbers, got nothing \\(the field is missing\\)");
  BESTPICK_EXPECT_THROWS_MESSAGE(PoseFromJson(R"({"position": [1, 2, 3], "quaternion": [0, 0, 0, 0]})", "cHp"),
                                 InputError, "zero norm");
  BESTPICK_EXPECT_THROWS_MESSAGE(
      PoseFromPositionQuaternion(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector4d(0, 0, 0, 1), "cHp"), InputError,
      "cHp: position must be finite");
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 1) = 0.01;  // not orthonormal
  BESTPICK_EXPECT_THROWS_MESSAGE(PoseFromMatrix(m, "pHg"), InputError, "pHg: rotation is not orthonormal");
  m = Eigen::Matrix4d::Identity();
  m(0, 0) = -1;  // a reflection
  BESTPICK_EXPECT_THROWS_MESSAGE(PoseFromMatrix(m, "pHg"), InputError, "determinant");
  m = Eigen::Matrix4d::Identity();
  m(3, 0) = 1;
  BESTPICK_EXPECT_THROWS_MESSAGE(PoseFromMatrix(m, "pHg"), InputError, "last row");
  m = Eigen::Matrix4d::Identity();
  m(0, 0) = 1 + 1e-8;  // within the tolerance
  EXPECT_NO_THROW(PoseFromMatrix(m, "pHg"));
}

TEST(FileIo, AtomicWriteAndErrors) {
  testing::ScratchDir dir;
  WriteFileAtomic(dir.file("a.txt"), "hello");
  EXPECT_EQ(ReadFile(dir.file("a.txt")), "hello");
  EXPECT_EQ(dir.num_entries(), 1);  // no temporary left behind
  BESTPICK_EXPECT_THROWS_MESSAGE(ReadFile(dir.file("missing.txt")), InputError, "missing.txt: no such file");
  BESTPICK_EXPECT_THROWS_MESSAGE(WriteFileAtomic(dir.file("no/such/folder/b.txt"), "x"), InputError, "b.txt");
  EXPECT_EQ(dir.num_entries(), 1);
}

TEST(Log, HandlerAndThreshold) {
  std::vector<std::string> seen;
  SetLogHandler([&](LogLevel, const std::string& message) { seen.push_back(message); });
  LogInfo("dropped below the default threshold");
  LogWarning("kept");
  SetLogThreshold(LogLevel::kInfo);
  LogInfo("kept too");
  SetLogThreshold(LogLevel::kWarning);
  SetLogHandler(nullptr);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], "kept");
  EXPECT_EQ(seen[1], "kept too");
}

TEST(Progress, ReportsFromOwnerThreadOnlyAndEndsAtTotal) {
  std::vector<std::int64_t> done_seen;
  const auto owner = std::this_thread::get_id();
  bool foreign_call = false;
  SetProgressHandler([&](const std::string& stage, std::int64_t done, std::int64_t total) {
    EXPECT_EQ(stage, "work");
    EXPECT_EQ(total, 1000);
    if (std::this_thread::get_id() != owner) foreign_call = true;
    done_seen.push_back(done);
  });
  {
    ProgressReporter progress("work", 1000);
    std::thread worker([&] {
      for (int i = 0; i < 500; ++i) progress.Advance();
    });
    for (int i = 0; i < 500; ++i) progress.Advance();
    worker.join();
    EXPECT_EQ(progress.done(), 1000);
  }
  SetProgressHandler(nullptr);
  EXPECT_FALSE(foreign_call);
  ASSERT_GE(done_seen.size(), 2u);
  EXPECT_EQ(done_seen.front(), 0);
  EXPECT_EQ(done_seen.back(), 1000);
}

TEST(Progress, AStepCutShortByAnExceptionIsNotReportedDone) {
  std::vector<std::int64_t> done_seen;
  SetProgressHandler([&](const std::string&, std::int64_t done, std::int64_t) { done_seen.push_back(done); });
  try {
    ProgressReporter progress("work", 10);
    progress.Advance(3);
    throw std::runtime_error("bad input");
  } catch (const std::runtime_error&) {
  }
  {
    ProgressReporter progress("work", 10);
  }  // ended normally: reported done
  SetProgressHandler(nullptr);
  EXPECT_EQ(done_seen, (std::vector<std::int64_t>{0, 0, 10}));
}

TEST(Progress, RunWhileReportingKeepsTheStepReportingAndPassesResultsAndErrors) {
  int reports = 0;
  SetProgressHandler([&](const std::string&, std::int64_t, std::int64_t) { ++reports; });
  const std::thread::id caller = std::this_thread::get_id();
  {
    ProgressReporter progress("library call", 1);
    const std::thread::id ran_on = RunWhileReporting(progress, [] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      return std::this_thread::get_id();
    });
    EXPECT_NE(ran_on, caller);
    // With the caller's number of threads.
    SetNumThreads(1);
    EXPECT_EQ(RunWhileReporting(progress, [] { return GetNumThreads(); }), 1);
    SetNumThreads(0);
    EXPECT_GE(reports, 1 + 3);  // the start, then about one every 50 ms while the step ran
    EXPECT_EQ(progress.done(), 0);
    EXPECT_THROW(RunWhileReporting(progress, []() -> int { throw InputError("bad mesh"); }), InputError);
  }
  SetProgressHandler(nullptr);
}

TEST(Progress, FailingHandlerIsRemovedNotFatal) {
  int calls = 0;
  SetProgressHandler([&](const std::string&, std::int64_t, std::int64_t) {
    ++calls;
    throw std::runtime_error("terminal closed");
  });
  SetLogHandler([](LogLevel, const std::string&) {});
  {
    ProgressReporter progress("work", 10);
    progress.Advance(10);
  }
  SetLogHandler(nullptr);
  EXPECT_EQ(calls, 1);
  SetProgressHandler(nullptr);
}

}  // namespace
}  // namespace bestpick
