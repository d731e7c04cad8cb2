// The output recorder's file: a write that fails (disk full) ends the file's recording, is
// reported once with the file and the reason, and leaves what is kept in memory alone.
#include "drivers/sim/output_recorder.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace pb::sim {
namespace {

TEST(OutputRecorder, AFullDiskEndsTheFileAndIsReportedOnce) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  OutputRecorder rec;
  std::vector<std::string> errors;
  rec.set_error_handler([&](const std::string& why) { errors.push_back(why); });
  ASSERT_FALSE(rec.open("/dev/full", true));
  rec.keep_in_memory(false);
  ASSERT_TRUE(rec.wants_writes());
  // More than stdio buffers: the failure shows in a write, or at the latest in flush().
  for (int i = 0; i < 2000; ++i) rec.record(i * 0.001, "gauges", "servo.0", 1500 + i);
  rec.flush();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0],
            "cannot write the record file /dev/full: No space left on device; recording stopped, the panel keeps "
            "running (free space there, or give --record another file)");
  EXPECT_FALSE(rec.wants_writes()) << "nothing is kept: the devices stop reading the clock for it";
  for (int i = 0; i < 10; ++i) rec.record(3 + i * 0.001, "gauges", "servo.0", 1000);
  rec.flush();
  EXPECT_EQ(errors.size(), 1u) << "said once";
}

TEST(OutputRecorder, WhatIsKeptInMemoryGoesOnAfterTheFileFailed) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  OutputRecorder rec;
  int errors = 0;
  rec.set_error_handler([&](const std::string&) { ++errors; });
  ASSERT_FALSE(rec.open("/dev/full", true));
  rec.record(0, "gauges", "servo.0", 1500);
  rec.flush();
  EXPECT_EQ(errors, 1);
  rec.record(0.1, "gauges", "servo.0", 1510);
  ASSERT_EQ(rec.records().size(), 2u);
  EXPECT_EQ(rec.records().back().value, 1510);
  EXPECT_EQ(rec.lines().size(), 2u);
}

TEST(OutputRecorder, AFileThatTakesEveryLineReportsNothing) {
  const auto path = std::filesystem::temp_directory_path() / ("pb-rec-" + std::to_string(::getpid()) + ".jsonl");
  OutputRecorder rec;
  int errors = 0;
  rec.set_error_handler([&](const std::string&) { ++errors; });
  ASSERT_FALSE(rec.open(path.string(), true));
  for (int i = 0; i < 2000; ++i) rec.record(i * 0.001, "gauges", "servo.0", 1500);
  rec.flush();
  EXPECT_EQ(errors, 0);
  EXPECT_GT(std::filesystem::file_size(path), 2000u * 40);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pb::sim
