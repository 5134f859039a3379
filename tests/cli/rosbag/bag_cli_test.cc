// `roverhm monitor` and `roverhm identify` on a ROS 1 bag, as processes: a `run`'s log, kept to
// the column contract and written both as CSV and (with rosbag::Bag, ENU frame, header stamps)
// as a bag, gives the same monitor — alarms, isolation, every output column — and the same
// identification on either; malformed bags are refused with exit 1 and a message naming what is
// wrong.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/guidance/angles.h"
#include "core/sim/time_series.h"
#include "studies/io/exit_codes.h"
#include "tests/cli/roverhm_path.h"
#include "tests/read_text.h"
#include "tests/studies/rosbag/bag_writer.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using cli_test::kRoverhm;

// The bag's clock starts at 1000 s (a bag holds no time 0; the CSV gets the same clock).
constexpr double kClockOffset = 1000.0;
// Bag and CSV carry the same doubles except the headings (π/2 − ψ and a quaternion: ~1e-15 rad)
// and the times (nanoseconds): outputs agree to the 9 significant digits timeseries.csv holds
// (measured: 1e-7 at most, in a rate near zero), or, where CVODE took another step after such a
// difference, to its error control: rtol 1e-6.
constexpr double kRelativeTolerance = 1e-6;
constexpr double kAbsoluteTolerance = 1e-9;

struct Outcome {
  int code = -1;
  std::string out, err;
};

// The column contract's columns of a `run` timeseries.csv, on a clock shifted by kClockOffset.
TimeSeries ContractColumns(const TimeSeries& run) {
  std::vector<std::string> names = {"t", "heading_meas", "speed_meas", "yaw_rate_meas", "accel_meas",
                                    "x_meas", "y_meas", "v_left", "v_right", "target_index", "heading_cmd",
                                    "velocity_command"};
  for (int w = 0; w < kWheelCount; ++w) {
    names.push_back(std::string("omega_meas_") + WheelName(w));
    names.push_back(std::string("current_meas_") + WheelName(w));
  }
  TimeSeries out;
  std::vector<int> from;
  for (const std::string& n : names) {
    from.push_back(run.Find(n));
    out.AddColumn(n, run.units()[static_cast<size_t>(from.back())]);
  }
  for (long r = 0; r < run.RowCount(); ++r) {
    double* p = out.AppendRow();
    for (size_t c = 0; c < names.size(); ++c) p[c] = run.At(r, from[c]);
    p[0] += kClockOffset;
  }
  return out;
}

class BagCli : public ::testing::Test {
 protected:
  static fs::path dir_;
  static std::string Path(const std::string& name) { return (dir_ / name).string(); }
  static std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  static Outcome Roverhm(const std::string& args) {
    const std::string o = Path("stdout.txt"), e = Path("stderr.txt");
    const int rc = std::system((kRoverhm + " " + args + " > " + o + " 2> " + e).c_str());
    Outcome r;
    r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = ReadText(o);
    r.err = ReadText(e);
    return r;
  }
  // A run's log as `name`.csv and `name`.bag.
  static void MakeLogs(const std::string& name, const std::string& run_config) {
    ASSERT_EQ(Roverhm("run " + Write(name + "_run.yaml", run_config) + " --out " + Path(name + "_run") + " --quiet").code,
              kExitDone);
    const TimeSeries log = ContractColumns(TimeSeries::LoadCsv(Path(name + "_run") + "/timeseries.csv"));
    Write(name + ".csv", log.ToCsv());
    testing::BagWriteOptions o;
    o.map.heading_cmd_index = 2;
    o.map.velocity_command_index = 3;
    testing::WriteBagFromSeries(log, Path(name + ".bag"), o);
  }
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("roverhm_bag_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A 6 s straight mission, 60 % torque loss of the middle-left motor at 3 s.
    MakeLogs("faulty", "mission: {kind: straight, duration_s: 6}\nfaults:\n  - {type: motor-degradation, wheel: "
                       "middle-left, magnitude: 0.6, onset_s: 3}\n");
    // A nominal 5 s straight mission, for identify.
    MakeLogs("nominal", "mission: {kind: straight, duration_s: 5}\n");
    // What the monitor knows: the same rover, the onset in the log's clock, the bag's topics.
    Write("monitor.yaml", "mission: {kind: straight}\nfaults:\n  - {type: motor-degradation, wheel: middle-left, "
                          "magnitude: 0.6, onset_s: 1003}\nlog:\n  topics:\n    command: {heading_cmd_index: 2, "
                          "velocity_command_index: 3}\n");
    Write("identify.yaml", "log:\n  topics:\n    command: {heading_cmd_index: 2, velocity_command_index: 3}\n");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
};
fs::path BagCli::dir_;

bool Near(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= kAbsoluteTolerance + kRelativeTolerance * std::max(std::abs(a), std::abs(b));
}

// JSON values equal, numbers within the tolerance; `path` names the first difference.
void ExpectSameJson(const nlohmann::json& a, const nlohmann::json& b, const std::string& path) {
  if (a.is_number() && b.is_number()) {
    EXPECT_TRUE(Near(a.get<double>(), b.get<double>())) << path << ": " << a << " vs " << b;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << path;
  if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (auto it = a.begin(); it != a.end(); ++it) {
      ASSERT_TRUE(b.contains(it.key())) << path << "." << it.key();
      ExpectSameJson(it.value(), b[it.key()], path + "." + it.key());
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (size_t i = 0; i < a.size(); ++i) ExpectSameJson(a[i], b[i], path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

TEST_F(BagCli, MonitorOnTheBagEqualsMonitorOnTheCsv) {
  const Outcome csv = Roverhm("monitor " + Path("faulty.csv") + " " + Path("monitor.yaml") + " --out " +
                              Path("m_csv") + " --quiet");
  ASSERT_EQ(csv.code, kExitDone) << csv.err;
  const Outcome bag = Roverhm("monitor " + Path("faulty.bag") + " " + Path("monitor.yaml") + " --out " +
                              Path("m_bag") + " --quiet");
  ASSERT_EQ(bag.code, kExitDone) << bag.err;
  EXPECT_THAT(bag.out, HasSubstr("bag: rows = the messages of the command topic (header times, enu frame)"));
  const auto a = nlohmann::json::parse(ReadText(Path("m_csv") + "/summary.json"));
  const auto b = nlohmann::json::parse(ReadText(Path("m_bag") + "/summary.json"));
  // The test asserts a detected and isolated fault, then the same everywhere.
  ASSERT_TRUE(a["detection"]["any"]["adaptive"]["detected"].get<bool>());
  EXPECT_THAT(csv.out, HasSubstr("isolation: motor-degradation, middle-left wheel"));
  EXPECT_THAT(bag.out, HasSubstr("isolation: motor-degradation, middle-left wheel"));
  ExpectSameJson(a["detection"], b["detection"], "detection");
  ExpectSameJson(a["isolation"], b["isolation"], "isolation");
  for (const char* key : {"samples", "t0_s", "period_s", "dropped_samples", "gap_samples", "held_samples"})
    ExpectSameJson(a["log"][key], b["log"][key], std::string("log.") + key);
  EXPECT_EQ(a["log"]["format"], "csv");
  EXPECT_EQ(b["log"]["format"], "rosbag");
  EXPECT_EQ(b["log"]["bag"]["frame"], "enu");
  EXPECT_EQ(b["log"]["bag"]["streams"].size(), 4u + kWheelCount);
  // Every column of timeseries.csv: the observer, the monitor, the logged rover block.
  const TimeSeries sa = TimeSeries::LoadCsv(Path("m_csv") + "/timeseries.csv");
  const TimeSeries sb = TimeSeries::LoadCsv(Path("m_bag") + "/timeseries.csv");
  ASSERT_EQ(sa.names(), sb.names());
  ASSERT_EQ(sa.RowCount(), sb.RowCount());
  int columns_differing = 0;
  double largest = 0;  // the largest relative difference, printed: what the tolerance covers
  std::string largest_where;
  for (int c = 0; c < sa.ColumnCount(); ++c) {
    int bad = 0;
    const std::string& name = sa.names()[static_cast<size_t>(c)];
    for (long r = 0; r < sa.RowCount(); ++r) {
      double x = sa.At(r, c), y = sb.At(r, c);
      if (name.find("yaw") != std::string::npos || name.find("heading") != std::string::npos)
        y = x + WrapAngle(y - x);  // an angle near ±π may come back wrapped the other way
      if (!Near(x, y) && bad++ < 3) ADD_FAILURE() << name << " row " << r << ": " << x << " vs " << y;
      const double rel = std::isfinite(x) ? std::abs(x - y) / std::max(1e-6, std::max(std::abs(x), std::abs(y))) : 0.0;
      if (rel > largest) {
        largest = rel;
        largest_where = name + " row " + std::to_string(r);
      }
    }
    columns_differing += bad > 0;
  }
  EXPECT_EQ(columns_differing, 0);
  std::printf("largest relative difference bag vs CSV: %.3g (%s)\n", largest, largest_where.c_str());
}

TEST_F(BagCli, IdentifyOnTheBagEqualsIdentifyOnTheCsv) {
  const Outcome csv = Roverhm("identify " + Path("nominal.csv") + " " + Path("identify.yaml") + " --out " +
                              Path("id_csv.yaml") + " --report " + Path("id_csv") + " --quiet");
  const Outcome bag = Roverhm("identify " + Path("nominal.bag") + " " + Path("identify.yaml") + " --out " +
                              Path("id_bag.yaml") + " --report " + Path("id_bag") + " --quiet");
  EXPECT_EQ(csv.code, bag.code) << csv.err << "\n" << bag.err;
  ASSERT_TRUE(csv.code == kExitDone || csv.code == kExitWorkFailed) << csv.err;
  const auto a = nlohmann::json::parse(ReadText(Path("id_csv") + "/summary.json"));
  const auto b = nlohmann::json::parse(ReadText(Path("id_bag") + "/summary.json"));
  std::printf("identify exit %d on both: %s\n", csv.code, a["verdict"].get<std::string>().c_str());
  ExpectSameJson(a["factors"], b["factors"], "factors");
  ExpectSameJson(a["rms"], b["rms"], "rms");
  EXPECT_EQ(a["identified"], b["identified"]);
}

TEST_F(BagCli, MalformedBagsAreRefusedWithExitOne) {
  const TimeSeries log = TimeSeries::LoadCsv(Path("faulty.csv"));
  testing::BagWriteOptions no_odom;
  no_odom.write_odometry = false;
  testing::WriteBagFromSeries(log, Path("no_odom.bag"), no_odom);
  { rosbag::Bag empty(Path("empty.bag"), rosbag::bagmode::Write); }
  const std::string wrong_type = Write("wrong_type.yaml", "log: {topics: {odometry: {topic: /imu/data}}}\n");
  struct Case {
    std::string command, message;
  } cases[] = {
      {"monitor " + Path("no_odom.bag"), "no topic '/odom' (log.topics.odometry); the bag has"},
      {"identify " + Path("no_odom.bag"), "no topic '/odom' (log.topics.odometry)"},
      {"monitor " + Path("faulty.bag") + " " + wrong_type, "is sensor_msgs/Imu, expected nav_msgs/Odometry"},
      {"monitor " + Path("empty.bag"), "the bag has no topics (an empty bag)"},
      {"monitor " + Write("not_a_bag.bag", "t,x\n0,1\n"), "not a readable ROS 1 bag"},
  };
  for (const Case& c : cases) {
    const Outcome o = Roverhm(c.command + " --out " + Path("bad_out") + " --force --quiet");
    EXPECT_EQ(o.code, kExitBadInput) << c.command << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr(c.message)) << c.command;
  }
}

}  // namespace
}  // namespace roverhm
