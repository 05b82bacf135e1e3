// The twin's identity binding without DDS: which writer partitions may write which records.
#include "services/dds/partitions.hpp"
#include "twin/service/writer_partitions.hpp"

#include <gtest/gtest.h>

namespace sdds = swarmtwin::dds;
using swarmtwin::twin::WriterPartitionList;
using swarmtwin::twin::WriterPartitions;
using swarmtwin::twin::WriterRefusal;

namespace {
WriterPartitionList In(std::vector<std::string> partitions) { return partitions; }
}  // namespace

TEST(Partitions, NamesOfIdentitiesAndRobots) {
  EXPECT_EQ(sdds::RobotPartition(7), "robot/7");
  EXPECT_EQ(sdds::RobotOfPartition("robot/12"), 12u);
  EXPECT_FALSE(sdds::RobotOfPartition("robot/*"));
  EXPECT_FALSE(sdds::RobotOfPartition("robot/07"));
  EXPECT_FALSE(sdds::RobotOfPartition("robot/"));
  EXPECT_FALSE(sdds::RobotOfPartition("robots/1"));
  EXPECT_EQ(sdds::IdentityPartition("robot-3"), "robot/3");
  EXPECT_EQ(sdds::IdentityPartition("operator-2"), "operator");
  EXPECT_EQ(sdds::IdentityPartition("monitor-1"), "monitor");
  EXPECT_EQ(sdds::IdentityPartition("twin"), "");
  EXPECT_EQ(sdds::IdentityPartition("robot-x"), "");
}

TEST(WriterPartitions, ARobotWritesOnlyAsItself) {
  for (const bool required : {false, true}) {
    WriterPartitions check(required);
    EXPECT_FALSE(check.CheckSamples(In({"robot/5"}), 5, 10));
    const auto refusal = check.CheckSamples(In({"robot/3"}), 5, 10);
    ASSERT_TRUE(refusal);
    EXPECT_EQ(refusal->reason, WriterRefusal::kOtherRobot);
    EXPECT_EQ(refusal->message,
              "samples batch of robot 5 (10 samples): its writer is in partition robot/3; a writer in "
              "robot/N may write only robot N's records (expected robot/5)");
    EXPECT_EQ(check.samples_refused(), 10u);
    EXPECT_EQ(check.refused(WriterRefusal::kOtherRobot), 1u);
  }
}

TEST(WriterPartitions, AWriterInTwoRobotPartitionsIsRefused) {
  WriterPartitions check(false);
  const auto refusal = check.CheckState(In({"robot/5", "robot/6"}), 5);
  ASSERT_TRUE(refusal);
  EXPECT_EQ(refusal->reason, WriterRefusal::kOtherRobot);
  EXPECT_NE(refusal->message.find("partitions robot/5, robot/6"), std::string::npos) << refusal->message;
  ASSERT_TRUE(check.CheckReport(In({"robot/*"}), 5));
}

TEST(WriterPartitions, WithoutSecurityAWriterInNoPartitionIsAccepted) {
  WriterPartitions check(false);
  EXPECT_FALSE(check.CheckState(In({}), 5));
  EXPECT_FALSE(check.CheckSamples(std::nullopt, 5, 3));
  EXPECT_FALSE(check.CheckReport(In({"somewhere"}), 5));
  EXPECT_EQ(check.samples_refused(), 0u);
}

TEST(WriterPartitions, WithSecurityTheRobotPartitionIsRequired) {
  WriterPartitions check(true);
  const auto none = check.CheckState(In({}), 5);
  ASSERT_TRUE(none);
  EXPECT_EQ(none->reason, WriterRefusal::kNoRobotPartition);
  EXPECT_EQ(none->message,
            "state of robot 5: its writer is in the default partition; with DDS Security robot 5 must "
            "write in partition robot/5");
  const auto unknown = check.CheckSamples(std::nullopt, 5, 3);
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->reason, WriterRefusal::kUnknownWriter);
  EXPECT_NE(unknown->message.find("never discovered"), std::string::npos) << unknown->message;
  EXPECT_EQ(check.samples_refused(), 3u);
}

TEST(WriterPartitions, OnlyOperatorsCommand) {
  WriterPartitions open(false);
  EXPECT_FALSE(open.CheckCommand(In({})));
  EXPECT_FALSE(open.CheckCommand(In({"operator"})));
  const auto monitor = open.CheckCommand(In({"monitor"}));
  ASSERT_TRUE(monitor);
  EXPECT_EQ(monitor->reason, WriterRefusal::kNotOperator);
  EXPECT_EQ(monitor->message,
            "command from a writer in partition monitor: only operators (partition operator) may command");

  WriterPartitions secure(true);
  EXPECT_FALSE(secure.CheckCommand(In({"operator"})));
  EXPECT_TRUE(secure.CheckCommand(In({})));
  EXPECT_TRUE(secure.CheckCommand(std::nullopt));
  EXPECT_EQ(secure.refused(WriterRefusal::kNotOperator), 2u);
}

TEST(WriterPartitions, LogsTheFirstFewAndThenOneInAThousand) {
  EXPECT_TRUE(WriterPartitions::ShouldLog(1));
  EXPECT_TRUE(WriterPartitions::ShouldLog(5));
  EXPECT_FALSE(WriterPartitions::ShouldLog(6));
  EXPECT_TRUE(WriterPartitions::ShouldLog(2000));
}
