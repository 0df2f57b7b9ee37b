// The child process that runs unhardened third-party parsers (core/child_process_internal.hpp): whatever the work
// does, the caller gets its answer or the reason there is none, and survives.
#include <csignal>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/child_process_internal.hpp"

namespace bestpick::internal {
namespace {

TEST(RunInChild, ReturnsTheChildsAnswerByteForByte) {
  const std::string bytes("a\0b\xff", 4);
  const ChildOutcome outcome = RunInChild([&] { return bytes; }, ChildLimits{}, "test");
  EXPECT_TRUE(outcome.answered);
  EXPECT_FALSE(outcome.too_large);
  EXPECT_EQ(outcome.answer, bytes);
  EXPECT_TRUE(outcome.failure.empty());
}

TEST(RunInChild, ACrashIsReportedAndTheParentLivesOn) {
  const ChildOutcome outcome = RunInChild(
      [] {
        std::raise(SIGSEGV);
        return std::string("unreachable");
      },
      ChildLimits{}, "test");
  EXPECT_FALSE(outcome.answered);
  EXPECT_TRUE(outcome.answer.empty());
  EXPECT_EQ(outcome.failure, "it crashed (Segmentation fault)");
}

TEST(RunInChild, AHangEndsAtTheTimeLimit) {
  ChildLimits limits;
  limits.seconds = 1;
  const ChildOutcome outcome = RunInChild(
      [] {
        for (volatile unsigned long i = 0;; i = i + 1) {
        }
        return std::string();
      },
      limits, "test");
  EXPECT_FALSE(outcome.answered);
  EXPECT_EQ(outcome.failure, "it did not finish within 1 s");
}

TEST(RunInChild, AnAnswerPastTheLimitIsCutAndReported) {
  ChildLimits limits;
  limits.max_answer_bytes = 1000;
  const ChildOutcome outcome = RunInChild([] { return std::string(1 << 20, 'x'); }, limits, "test");
  EXPECT_FALSE(outcome.answered);
  EXPECT_TRUE(outcome.too_large);
  EXPECT_TRUE(outcome.answer.empty());
  EXPECT_EQ(outcome.failure, "its answer was larger than 1000 bytes");
}

TEST(RunInChild, AnEscapedExceptionIsAFailure) {
  const ChildOutcome outcome =
      RunInChild([]() -> std::string { throw std::runtime_error("parser gave up"); }, ChildLimits{}, "test");
  EXPECT_FALSE(outcome.answered);
  EXPECT_EQ(outcome.failure, "it failed (an unexpected exception)");
}

TEST(RunInChild, ThreadsCallingAtOnceEachGetTheirOwnAnswer) {
  std::vector<std::string> answers(8);
  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i)
    threads.emplace_back([&answers, i] {
      answers[i] = RunInChild([i] { return std::to_string(i * i); }, ChildLimits{}, "test").answer;
    });
  for (std::thread& thread : threads) thread.join();
  for (int i = 0; i < 8; ++i) EXPECT_EQ(answers[i], std::to_string(i * i));
}

}  // namespace
}  // namespace bestpick::internal
