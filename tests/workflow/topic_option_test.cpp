#include "resotherm/workflow/topic_option.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "resotherm/io/data_error.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "support/cli.hpp"
#include "support/error_message.hpp"

namespace {

using resotherm::test::error_of;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

TEST(TopicOption, AUlogNeedsATopicAndACsvNone) {
  const auto dir = scratch_dir();
  write_file(dir / "b.ulg", "not read: the name says ULog");
  write_file(dir / "a.csv", "time_s,x\n0,1\n");
  const std::string log = (dir / "b.ulg").string(), csv = (dir / "a.csv").string();
  EXPECT_TRUE(resotherm::workflow::ulog_topic_input(log, "probe"));
  EXPECT_FALSE(resotherm::workflow::ulog_topic_input(csv, ""));
  EXPECT_EQ(error_of([&] { (void)resotherm::workflow::ulog_topic_input(log, ""); }),
            log + " is a ULog: give --topic NAME[:INSTANCE] (the topics: resotherm inspect " + log + ")");
  EXPECT_EQ(error_of([&] { (void)resotherm::workflow::ulog_topic_input(csv, "probe"); }),
            "--topic is for a ULog input (FILE.ulg); " + csv + " is not one");
  EXPECT_THROW((void)resotherm::workflow::ulog_topic_input(csv, "probe"), resotherm::workflow::RequestError);
  EXPECT_THROW((void)resotherm::workflow::ulog_topic_input(log, ""), resotherm::io::DataError);
}

// Several inputs (report's chamber and run): the topic is for those that
// are ULogs; a CSV beside a ULog is read as a CSV.
TEST(TopicOption, OfSeveralInputsTheUlogsTakeTheTopic) {
  const auto dir = scratch_dir();
  write_file(dir / "b.ulg", "not read: the name says ULog");
  write_file(dir / "a.csv", "time_s,x\n0,1\n");
  const std::string log = (dir / "b.ulg").string(), csv = (dir / "a.csv").string();
  using resotherm::workflow::ulog_topic_inputs;
  EXPECT_EQ(ulog_topic_inputs({csv, log}, "probe", "none"), (std::vector<bool>{false, true}));
  EXPECT_EQ(ulog_topic_inputs({"", csv}, "", "none"), (std::vector<bool>{false, false}));
  EXPECT_EQ(error_of([&] { (void)ulog_topic_inputs({csv, ""}, "probe", "no ULog here"); }), "no ULog here");
  EXPECT_THROW((void)ulog_topic_inputs({csv, ""}, "probe", "x"), resotherm::workflow::RequestError);
  EXPECT_EQ(error_of([&] { (void)ulog_topic_inputs({csv, log}, "", "none"); }),
            log + " is a ULog: give --topic NAME[:INSTANCE] (the topics: resotherm inspect " + log + ")");
  EXPECT_THROW((void)ulog_topic_inputs({"", log}, "", "x"), resotherm::io::DataError);
}

TEST(TopicOption, ANameAndAnInstance) {
  std::string name;
  unsigned instance = 9;
  resotherm::workflow::parse_topic_option("sensor_gyro", name, instance);
  EXPECT_EQ(name, "sensor_gyro");
  EXPECT_EQ(instance, 0u);
  resotherm::workflow::parse_topic_option("sensor_gyro:2", name, instance);
  EXPECT_EQ(instance, 2u);
  EXPECT_EQ(error_of([&] { resotherm::workflow::parse_topic_option("sensor_gyro:256", name, instance); }),
            "--topic 'sensor_gyro:256': expected NAME or NAME:INSTANCE (instance 0..255)");
}

TEST(TopicOption, WhatAUlogWithoutATopicIsTold) {
  EXPECT_EQ(resotherm::workflow::topic_needed("a b.ulg", "topic='NAME[:INSTANCE]'"),
            "a b.ulg is a ULog: give topic='NAME[:INSTANCE]' (the topics: resotherm inspect a b.ulg)");
}

}  // namespace
