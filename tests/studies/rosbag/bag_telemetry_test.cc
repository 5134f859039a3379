// The ROS bag reader (studies/rosbag/bag_telemetry.h) on bags written with rosbag::Bag: a log
// in the column contract written as a bag reads back as the same log (both frames, both time
// sources, one or six joint-state messages per sample); the frame conventions against hand
// values; and every malformed bag an error naming the topic and the message.
#include "studies/rosbag/bag_telemetry.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "studies/io/telemetry_input.h"
#include "tests/scratch_dir.h"
#include "tests/studies/rosbag/bag_writer.h"

namespace roverhm {
namespace {

using ::testing::HasSubstr;
using testing::BagWriteOptions;
using testing::WriteBagFromSeries;
namespace fs = std::filesystem;

// Headings pass through π/2 − ψ and a quaternion twice: a few ulps of π.
constexpr double kHeadingTolerance = 1e-14;
// ros::Time holds nanoseconds: a time in a bag is the double's nearest nanosecond.
constexpr double kTimeTolerance = 1e-9;

// A log of the contract: `rows` rows at 50 Hz from t = 100 s, random values of the right kind.
TimeSeries ContractLog(long rows, uint64_t seed = 3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TimeSeries s;
  std::vector<std::string> names = {"t", "heading_meas", "speed_meas", "yaw_rate_meas", "accel_meas", "x_meas",
                                    "y_meas", "v_left", "v_right", "target_index", "heading_cmd", "velocity_command"};
  for (int w = 0; w < kWheelCount; ++w) {
    names.push_back(std::string("omega_meas_") + WheelName(w));
    names.push_back(std::string("current_meas_") + WheelName(w));
  }
  for (const std::string& n : names) s.AddColumn(n, "");
  for (long r = 0; r < rows; ++r) {
    double* p = s.AppendRow();
    for (int c = 0; c < s.ColumnCount(); ++c) p[c] = 5 * u(rng);
    p[0] = 100.0 + 0.02 * static_cast<double>(r);
    p[s.Find("heading_meas")] = WrapAngle(3 * u(rng));
    p[s.Find("heading_cmd")] = WrapAngle(3 * u(rng));
    p[s.Find("target_index")] = static_cast<double>(r / 50);
  }
  return s;
}

BagTopicMap WithCommands() {
  BagTopicMap m;
  m.heading_cmd_index = 2;
  m.velocity_command_index = 3;
  return m;
}

TelemetryLogOptions Grid() {
  TelemetryLogOptions o;
  o.nominal_period_s = 0.02;
  return o;
}

class BagTelemetryTest : public ScratchDirTest {
 protected:
  fs::path ScratchPath(const ::testing::TestInfo& info) const override {
    return fs::temp_directory_path() / ("roverhm_bag_" + std::string(info.name()) + "_" + std::to_string(::getpid()));
  }
  // Every contract column of `read` equals that of `log`, times shifted by `dt`.
  void ExpectSameLog(const TimeSeries& log, const TimeSeries& read, double dt = 0.0) const {
    ASSERT_EQ(read.RowCount(), log.RowCount());
    for (const std::string& name : log.names()) {
      ASSERT_GE(read.Find(name), 0) << name;
      const auto a = log.Column(name), b = read.Column(name);
      const bool angle = name == "heading_meas" || name == "heading_cmd";
      for (size_t r = 0; r < a.size(); ++r) {
        if (name == "t") {
          EXPECT_NEAR(b[r], a[r] + dt, kTimeTolerance) << "row " << r;
        } else if (angle) {
          EXPECT_NEAR(WrapAngle(b[r] - a[r]), 0.0, kHeadingTolerance) << name << " row " << r;
        } else {
          EXPECT_EQ(b[r], a[r]) << name << " row " << r;  // copied, negated or swapped: exact
        }
      }
    }
  }
};

TEST_F(BagTelemetryTest, AContractLogReadsBackInBothFramesAndTimeSources) {
  const TimeSeries log = ContractLog(120);
  for (BagFrame frame : {BagFrame::kEnu, BagFrame::kNed}) {
    for (BagStamp stamp : {BagStamp::kHeader, BagStamp::kReceive}) {
      SCOPED_TRACE(std::string(ToString(frame)) + ", " + ToString(stamp));
      BagWriteOptions o;
      o.map = WithCommands();
      o.map.frame = frame;
      o.latency_s = 0.004;  // the receive time lags the stamp by 4 ms
      const std::string bag = Path(std::string(ToString(frame)) + ToString(stamp) + ".bag");
      WriteBagFromSeries(log, bag, o);
      BagTopicMap map = o.map;
      map.stamp = stamp;
      const MergedTelemetry m = ReadBagTelemetry(bag, map, Grid());
      EXPECT_EQ(m.skipped_leading_rows, 0);
      EXPECT_EQ(m.removed_trailing_rows, 0);
      EXPECT_TRUE(m.stream_gaps.empty());
      // The clock is the command topic, which has no header: its receive time under either.
      ExpectSameLog(log, m.series, 0.004);
    }
  }
}

TEST_F(BagTelemetryTest, JointStatesMayComeOneWheelPerMessageWithOwnNamesScalesAndSigns) {
  const TimeSeries log = ContractLog(60);
  BagWriteOptions o;
  o.map = WithCommands();
  o.joint_message_per_wheel = true;
  for (int w = 0; w < kWheelCount; ++w) o.map.wheel_joints[static_cast<size_t>(w)] = "j" + std::to_string(5 - w);
  o.map.invert = {true, true, true, false, false, false};
  o.map.velocity_scale_rad_s = 0.5;  // the writer divides by the scales, the reader multiplies
  o.map.effort_scale_A = 0.25;       // (powers of two: exact)
  o.map.voltage_scale_V = 2.0;
  WriteBagFromSeries(log, Path("j.bag"), o);
  ExpectSameLog(log, ReadBagTelemetry(Path("j.bag"), o.map, Grid()).series);
}

// The conventions of core/sim/bag_topics.h on hand values, one row.
TEST_F(BagTelemetryTest, EnuMessagesAreConvertedToNedByTheDocumentedRules) {
  BagTopicMap map;
  {
    rosbag::Bag bag(Path("hand.bag"), rosbag::bagmode::Write);
    for (int k = 0; k < 3; ++k) {
      const ros::Time t(10.0 + 0.02 * k);
      std_msgs::Float64MultiArray cmd;
      cmd.data = {3.0, 4.0};
      bag.write(map.command_topic, t, cmd);
      sensor_msgs::Imu imu;
      imu.header.stamp = t;
      imu.angular_velocity.z = 0.1;  // turning left (counter-clockwise seen from above)
      imu.linear_acceleration.x = 0.3;
      bag.write(map.imu_topic, t, imu);
      nav_msgs::Odometry od;
      od.header.stamp = t;
      od.pose.pose.position.x = 1.0;  // 1 m east
      od.pose.pose.position.y = 2.0;  // 2 m north
      od.pose.pose.orientation = testing::YawQuaternion(0.0);  // facing east
      od.twist.twist.linear.x = 0.25;
      bag.write(map.odometry_topic, t, od);
      sensor_msgs::JointState js;
      js.header.stamp = t;
      js.name = {"unrelated_joint"};
      js.velocity = {9.0};
      js.effort = {9.0};
      for (int w = 0; w < kWheelCount; ++w) {
        js.name.push_back(WheelName(w));
        js.velocity.push_back(w + 1.0);
        js.effort.push_back(0.1 * w);
      }
      bag.write(map.joint_states_topic, t, js);
      std_msgs::Int32 target;
      target.data = 1;
      bag.write(map.target_topic, t, target);
    }
  }
  const TimeSeries s = ReadBagTelemetry(Path("hand.bag"), map, Grid()).series;
  ASSERT_EQ(s.RowCount(), 3);
  EXPECT_DOUBLE_EQ(s.Column("yaw_rate_meas")[0], -0.1);  // NED yaw rate: positive clockwise
  EXPECT_DOUBLE_EQ(s.Column("accel_meas")[0], 0.3);
  EXPECT_DOUBLE_EQ(s.Column("x_meas")[0], 2.0);  // north
  EXPECT_DOUBLE_EQ(s.Column("y_meas")[0], 1.0);  // east
  EXPECT_NEAR(s.Column("heading_meas")[0], M_PI / 2, kHeadingTolerance);  // east = +90° in NED
  EXPECT_DOUBLE_EQ(s.Column("speed_meas")[0], 0.25);
  EXPECT_DOUBLE_EQ(s.Column("v_left")[0], 3.0);
  EXPECT_DOUBLE_EQ(s.Column("v_right")[0], 4.0);
  EXPECT_DOUBLE_EQ(s.Column("omega_meas_rear-right")[0], 6.0);
  EXPECT_DOUBLE_EQ(s.Column("current_meas_middle-left")[0], 0.1);
  EXPECT_DOUBLE_EQ(s.Column("target_index")[0], 1.0);
  EXPECT_DOUBLE_EQ(s.Column("t")[0], 10.0);
  EXPECT_LT(s.Find("velocity_command"), 0);  // not mapped: the observer's own command stands in
  // The IMU's orientation as the heading, and the bag taken as NED already.
  map.heading = BagHeadingSource::kImu;
  map.frame = BagFrame::kNed;
  const TimeSeries ned = ReadBagTelemetry(Path("hand.bag"), map, Grid()).series;
  EXPECT_DOUBLE_EQ(ned.Column("yaw_rate_meas")[0], 0.1);
  EXPECT_DOUBLE_EQ(ned.Column("x_meas")[0], 1.0);
  EXPECT_NEAR(ned.Column("heading_meas")[0], 0.0, kHeadingTolerance);  // the IMU's zero orientation
}

TEST_F(BagTelemetryTest, AVelocityCommandTwistIsRead) {
  const TimeSeries log = ContractLog(30);
  BagWriteOptions o;
  o.map.heading_cmd_index = 2;
  o.map.velocity_command_topic = "/cmd_vel";
  WriteBagFromSeries(log, Path("tw.bag"), o);
  const TimeSeries s = ReadBagTelemetry(Path("tw.bag"), o.map, Grid()).series;
  EXPECT_EQ(s.Column("velocity_command"), log.Column("velocity_command"));
}

// A slower odometry is held, a faster IMU gives its newest sample of the instant; an IMU that
// starts late moves t_0 to the first row where every topic has published.
TEST_F(BagTelemetryTest, TopicsAtOtherRatesAreHeldOrDecimatedOnTheClock) {
  const TimeSeries log = ContractLog(100);
  BagWriteOptions o;
  o.write_imu = o.write_odometry = false;
  WriteBagFromSeries(log, Path("rates.bag"), o);
  {
    rosbag::Bag bag(Path("rates.bag"), rosbag::bagmode::Append);
    for (int k = 0; k < 400; ++k) {  // IMU at 200 Hz from t = 100.201 s, value = its index
      const double t = 100.201 + 0.005 * k;
      sensor_msgs::Imu imu;
      imu.header.stamp = ros::Time(t);
      imu.linear_acceleration.x = k;
      bag.write(o.map.imu_topic, ros::Time(t), imu);
    }
    for (int k = 0; k < 20; ++k) {  // odometry at 10 Hz from 100 s
      const double t = 100.0 + 0.1 * k;
      nav_msgs::Odometry od;
      od.header.stamp = ros::Time(t);
      od.twist.twist.linear.x = k;
      bag.write(o.map.odometry_topic, ros::Time(t), od);
    }
  }
  const MergedTelemetry m = ReadBagTelemetry(Path("rates.bag"), o.map, Grid());
  EXPECT_EQ(m.skipped_leading_rows, 10);  // 100.0 … 100.18 s: no IMU yet
  const auto t = m.series.Column("t"), accel = m.series.Column("accel_meas"), speed = m.series.Column("speed_meas");
  ASSERT_EQ(t.size(), 90u);
  EXPECT_DOUBLE_EQ(t[0], 100.2);
  for (size_t r = 0; r < t.size(); ++r) {
    // Row r at 100.2 + 0.02 r: IMU message j is 0.001 + 0.005 j after t_0, on instant
    // round(0.05 + j/4), so the newest on or before instant r is j = 4r + 1; odometry message
    // m (at 100 + 0.1 m) is the newest while m ≤ (t − 100)/0.1.
    const double k = std::round((t[r] - 100.2) / 0.02);
    EXPECT_DOUBLE_EQ(accel[r], 4 * k + 1) << "row " << r;
    EXPECT_DOUBLE_EQ(speed[r], std::floor((t[r] - 100.0) / 0.1 + 1e-9)) << "row " << r;
  }
}

TEST_F(BagTelemetryTest, ATopicSilentLongerThanGapSLeavesAGapInTheLog) {
  const TimeSeries log = ContractLog(200);
  BagWriteOptions o;
  o.write_imu = false;
  WriteBagFromSeries(log, Path("gap.bag"), o);
  {
    rosbag::Bag bag(Path("gap.bag"), rosbag::bagmode::Append);
    for (long r = 0; r < log.RowCount(); ++r) {
      const double t = log.At(r, 0);
      if (t > 101.0 + 1e-9 && t < 101.3 - 1e-9) continue;  // 0.3 s without IMU
      sensor_msgs::Imu imu;
      imu.header.stamp = ros::Time(t);
      bag.write(o.map.imu_topic, ros::Time(t), imu);
    }
  }
  const MergedTelemetry m = ReadBagTelemetry(Path("gap.bag"), o.map, Grid());
  ASSERT_EQ(m.stream_gaps.size(), 1u);
  EXPECT_THAT(m.stream_gaps[0].stream, HasSubstr("/imu/data"));
  EXPECT_NEAR(m.stream_gaps[0].t_before_s, 101.0, kTimeTolerance);
  EXPECT_NEAR(m.stream_gaps[0].t_after_s, 101.3, kTimeTolerance);
  EXPECT_EQ(m.stream_gaps[0].rows_removed, 14);
  // The telemetry log sees a gap there, as a CSV log with those rows missing.
  const TelemetryLog tl = ReadTelemetryLog(m.series, {}, Grid(), "gap.bag");
  ASSERT_EQ(tl.grid.gaps.size(), 1u);
  EXPECT_NEAR(tl.grid.gaps[0].t_before_s, 101.0, kTimeTolerance);
  EXPECT_EQ(tl.grid.gaps[0].samples, 14);
  EXPECT_EQ(tl.LastSample(), 199);
}

class MalformedBag : public BagTelemetryTest {
 protected:
  std::string Error(const std::string& bag, const BagTopicMap& map = BagTopicMap()) const {
    try {
      ReadBagTelemetry(bag, map, Grid());
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    ADD_FAILURE() << bag << ": read without an error";
    return "";
  }
  std::string Written(const std::string& name, const std::function<void(BagWriteOptions&)>& edit) const {
    BagWriteOptions o;
    edit(o);
    WriteBagFromSeries(ContractLog(20), Path(name), o);
    return Path(name);
  }
};

TEST_F(MalformedBag, AMissingTopicIsNamedWithTheBagsTopics) {
  const std::string e = Error(Written("no_odom.bag", [](BagWriteOptions& o) { o.write_odometry = false; }));
  EXPECT_THAT(e, HasSubstr("no topic '/odom' (log.topics.odometry)"));
  EXPECT_THAT(e, HasSubstr("/imu/data (sensor_msgs/Imu)"));
}

TEST_F(MalformedBag, ATopicOfAnotherTypeIsNamed) {
  const std::string bag = Written("type.bag", [](BagWriteOptions&) {});
  BagTopicMap map;
  map.odometry_topic = map.imu_topic;
  EXPECT_THAT(Error(bag, map), HasSubstr("topic '/imu/data' (log.topics.odometry) is sensor_msgs/Imu, expected nav_msgs/Odometry"));
}

TEST_F(MalformedBag, AnEmptyBagIsNamed) {
  { rosbag::Bag bag(Path("empty.bag"), rosbag::bagmode::Write); }
  EXPECT_THAT(Error(Path("empty.bag")), HasSubstr("the bag has no topics (an empty bag)"));
}

TEST_F(MalformedBag, AFileThatIsNoBagIsNamed) {
  std::ofstream(Path("text.bag")) << "t,x\n0,1\n";
  EXPECT_THAT(Error(Path("text.bag")), HasSubstr("not a readable ROS 1 bag"));
  EXPECT_THAT(Error("/dev/null"), HasSubstr("not a regular file"));
  ASSERT_EQ(::mkfifo(Path("fifo.bag").c_str(), 0600), 0);  // would block an open
  EXPECT_THAT(Error(Path("fifo.bag")), HasSubstr("not a regular file"));
  // A bag cut off before its index was written (the end of a crashed recording).
  const std::string whole = Written("whole.bag", [](BagWriteOptions&) {});
  const auto size = fs::file_size(whole);
  fs::copy_file(whole, Path("cut.bag"));
  fs::resize_file(Path("cut.bag"), size / 2);
  EXPECT_THAT(Error(Path("cut.bag")), ::testing::AnyOf(HasSubstr("not indexed"), HasSubstr("not a readable ROS 1 bag")));
}

TEST_F(MalformedBag, AWheelJointNoMessageNamesIsNamed) {
  BagTopicMap map;
  map.wheel_joints[2] = "rear_left_joint";
  EXPECT_THAT(Error(Written("joint.bag", [](BagWriteOptions&) {}), map),
              HasSubstr("no message names the joint 'rear_left_joint' of the rear-left wheel "
                        "(log.topics.joint_states.wheels.rear-left)"));
}

TEST_F(MalformedBag, ACommandArrayTooShortIsNamedWithItsMessage) {
  BagTopicMap map;
  map.velocity_command_index = 5;
  EXPECT_THAT(Error(Written("short.bag", [](BagWriteOptions&) {}), map),
              HasSubstr("topic '/roverhm/command' (std_msgs/Float64MultiArray, log.topics.command): message 1 "
                        "(t = 100 s): data has 2 values, log.topics.command.velocity_command_index = 5"));
}

TEST_F(MalformedBag, AZeroHeaderStampIsRefusedUnderStampHeader) {
  const std::string bag = Written("zero.bag", [](BagWriteOptions& o) { o.write_imu = false; });
  {
    rosbag::Bag b(bag, rosbag::bagmode::Append);
    for (int k = 0; k < 20; ++k) b.write("/imu/data", ros::Time(100.0 + 0.02 * k), sensor_msgs::Imu());
  }
  EXPECT_THAT(Error(bag), HasSubstr("message 1 (t = 100 s): header.stamp is 0 (not set by its publisher)"));
  BagTopicMap receive;
  receive.stamp = BagStamp::kReceive;
  EXPECT_EQ(ReadBagTelemetry(bag, receive, Grid()).series.RowCount(), 20);
}

TEST_F(MalformedBag, TopicsThatDoNotOverlapAreNamed) {
  const std::string bag = Written("late.bag", [](BagWriteOptions& o) { o.write_target = false; });
  {
    rosbag::Bag b(bag, rosbag::bagmode::Append);
    std_msgs::Int32 target;
    b.write("/roverhm/target_index", ros::Time(500.0), target);
  }
  EXPECT_THAT(Error(bag), HasSubstr("its first message (t = 500 s) is after the last message of the clock"));
}

// The input dispatch (studies/io/telemetry_input.h): a bag by its magic or its name.
TEST_F(BagTelemetryTest, ABagIsRecognisedByItsContentOrItsName) {
  const std::string bag = Path("a.bag");
  WriteBagFromSeries(ContractLog(10), bag, BagWriteOptions());
  fs::copy_file(bag, Path("renamed.csv"));
  std::ofstream(Path("log.csv")) << "t [s]\n0\n";
  EXPECT_EQ(DetectLogFormat(bag), LogFormat::kRosBag);
  EXPECT_EQ(DetectLogFormat(Path("renamed.csv")), LogFormat::kRosBag);
  EXPECT_EQ(DetectLogFormat(Path("log.csv")), LogFormat::kCsv);
  ASSERT_EQ(::mkfifo(Path("fifo.csv").c_str(), 0600), 0);
  EXPECT_EQ(DetectLogFormat(Path("fifo.csv")), LogFormat::kCsv);  // by its name: not opened
  EXPECT_THROW(LoadTelemetryInput(Path("fifo.csv"), LogSection()), std::invalid_argument);
  EXPECT_TRUE(RosBagReaderAvailable());
  LogSection section;
  section.options = Grid();
  const TelemetryInput in = LoadTelemetryInput(Path("renamed.csv"), section);
  EXPECT_EQ(in.format, LogFormat::kRosBag);
  EXPECT_EQ(in.series.RowCount(), 10);
  EXPECT_TRUE(in.map.columns.empty());
  // command, IMU, odometry, one joint stream per wheel, target
  EXPECT_EQ(BagInputJson(in, section)["streams"].size(), 4u + kWheelCount);
}

}  // namespace
}  // namespace roverhm
