// `roverhm calibrate` and `roverhm tune` end to end on a small study: the files they write are
// accepted by `run`, the tuned point meets its false-alarm bound on the training runs, the
// held-out replay of the tuned point agrees with its re-simulation; estimates without the
// interval their fit promises are flagged and kept out of the calibration file; an unattainable
// alpha is refused up front.
#include <sys/wait.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mission/run_config.h"
#include "studies/io/exit_codes.h"
#include "tests/cli/provenance_expect.h"
#include "tests/cli/roverhm_path.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using cli_test::kRoverhm;

// 8 s missions, 4 fault-free and 8 faulty runs (gyro offsets are detected at once, motor
// failures rarely): enough samples for every fit, small enough for CI (~15 s on 2 cores).
const char* kCalibrationStudy = R"(seed: 3
config:
  mission: {duration_s: 8}
vary:
  mission.start.heading_deg: {uniform: [-5, 5]}
groups:
  - {name: nominal, runs: 4}
  - name: gyro
    runs: 4
    config: {faults: [{type: gyro-offset, magnitude_deg: 8}]}
    vary: {'faults[0].onset_s': {uniform: [3, 5]}}
  - name: motor
    runs: 4
    config: {faults: [{type: motor-failure, wheel: front-left}]}
    vary: {'faults[0].onset_s': {uniform: [3, 5]}}
)";

int RunRoverhm(const std::string& args) { return cli_test::RunRoverhmQuietly(args); }

// Runs roverhm with stdout and stderr into `output`; returns the exit status.
int RunRoverhm(const std::string& args, std::string& output) {
  const std::string path = (fs::temp_directory_path() / ("roverhm_cli_out_" + std::to_string(::getpid()))).string();
  const int rc = std::system((kRoverhm + " " + args + " > " + path + " 2>&1").c_str());
  std::ifstream in(path);
  output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  fs::remove(path);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const nlohmann::json* Parameter(const nlohmann::json& summary, const std::string& name) {
  for (const auto& p : summary["parameters"])
    if (p["name"] == name) return &p;
  return nullptr;
}

TEST(CalibrateTuneCli, CalibrationAndTuningFilesAreWrittenAndAccepted) {
  const fs::path d = fs::temp_directory_path() / ("roverhm_cli_cal_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string study = (d / "study.yaml").string();
  std::ofstream(study) << kCalibrationStudy;
  const std::string cal = (d / "calibration.yaml").string(), tuned = (d / "tuned.yaml").string();
  ASSERT_EQ(RunRoverhm("calibrate " + study + " --out " + cal + " --report " + (d / "cal").string() +
                " --bootstrap 20 --quiet"), 0);
  // The calibration file is a run config: it loads, validates and names every fitted parameter.
  RunConfig c = LoadRunConfig(cal);
  EXPECT_EQ(c.monitor.vitals.gaussian_form, GaussianForm::kNormalised);
  EXPECT_GT(c.monitor.vitals.sigma_accel, 0);
  EXPECT_NE(c.monitor.heading_threshold.c, RunConfig().monitor.heading_threshold.c);
  const nlohmann::json cj = nlohmann::json::parse(std::ifstream(d / "cal" / "summary.json"));
  // 5 vital parameters, and 9 detector constants of each of the 5 residual families.
  EXPECT_EQ(cj["parameters"].size(), 5u + 5u * 9u);
  EXPECT_NE(Parameter(cj, "effort_threshold.cusum.threshold"), nullptr);
  EXPECT_NE(Parameter(cj, "static_thresholds.motor_current_A"), nullptr);
  ExpectProvenance(cj["provenance"], "calibrate", {{"study", "study.yaml"}, {"flags", "--bootstrap 20 --quiet"}},
                   "calibrate summary.json");
  // Without --force an existing calibration file is kept.
  EXPECT_EQ(RunRoverhm("calibrate " + study + " --out " + cal + " --quiet"), kExitRefused);

  // 12 runs: the Wilson upper bound of 0/12 false alarms is 0.243, so alpha 0.3 is attainable.
  ASSERT_EQ(RunRoverhm("tune " + study + " --config " + cal + " --alpha 0.3 --pareto 0.3,0.5 --max-evals 40 --out " +
                tuned + " --report " + (d / "tune").string() + " --quiet"), 0);
  const nlohmann::json tj = nlohmann::json::parse(std::ifstream(d / "tune" / "summary.json"));
  ASSERT_EQ(tj["pareto"].size(), 2u);
  // The Monte Carlo format's layers: the study, then the --config overlay.
  ExpectProvenance(tj["provenance"], "tune", {{"study", "study.yaml"}, {"overlay", "calibration.yaml"}},
                   "tune summary.json");
  // The held-out table names its defaults: the built-in ones and the start (the --config file).
  EXPECT_EQ(tj["holdout"][0]["parameters"], "built-in defaults");
  EXPECT_EQ(tj["holdout"][1]["parameters"], "start (--config calibration.yaml)");
  for (const auto& e : tj["holdout"]) EXPECT_TRUE(e.contains("mean_detected_delay_s"));
  std::ifstream tuned_in(tuned);
  const std::string tuned_text((std::istreambuf_iterator<char>(tuned_in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(tuned_text, HasSubstr("# old = --config calibration.yaml"));
  EXPECT_THAT(tuned_text, HasSubstr(std::string("# roverhm ") + RoverhmVersion() + ", commit " + RoverhmGitCommit()));
  EXPECT_THAT(tuned_text, HasSubstr("a run not detected counts as the 10 s window"));
  for (const auto& p : tj["pareto"]) {
    EXPECT_TRUE(p["feasible"].get<bool>());
    EXPECT_LE(p["false_alarm_upper"].get<double>(), p["alpha"].get<double>() + 1e-12);
  }
  // Replay and re-simulation of the tuned point on the held-out ensemble: same false alarms and
  // detections (they can differ only by a sample on the other side of a threshold).
  const auto& h = tj["holdout"];
  const auto& replay = h[h.size() - 2];
  const auto& sim = h[h.size() - 1];
  EXPECT_EQ(replay["scored_by"], "replay");
  EXPECT_EQ(sim["scored_by"], "simulation");
  EXPECT_NEAR(replay["false_alarms"].get<double>(), sim["false_alarms"].get<double>(), 1.0);
  EXPECT_NEAR(replay["detection_rate"].get<double>(), sim["detection_rate"].get<double>(), 1.0 / 8 + 1e-12);
  // The tuned file runs.
  EXPECT_EQ(RunRoverhm("run " + tuned + " --duration 3 --out " + (d / "run").string() + " --quiet"), 0);
  EXPECT_TRUE(fs::exists(d / "tune" / "pareto.svg") || std::system("command -v gnuplot > /dev/null") != 0);
}

// One nominal run: the detector fit's bootstrap over runs needs at least two, so every detector
// estimate has no interval although --bootstrap asked for one. Calibrate flags them and keeps the
// old values unless --accept-bounded.
TEST(CalibrateTuneCli, EstimatesWithoutTheirIntervalAreFlaggedAndKeptUnlessAccepted) {
  const fs::path d = fs::temp_directory_path() / ("roverhm_cli_bound_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string study = (d / "study.yaml").string();
  std::ofstream(study) << "seed: 3\nconfig:\n  mission: {duration_s: 8}\ngroups:\n  - {name: nominal, runs: 1}\n";
  const std::string args = "calibrate " + study + " --fit detector --bootstrap 10 --force";
  const double old_c = RunConfig().monitor.heading_threshold.c;
  std::string out;
  ASSERT_EQ(RunRoverhm(args + " --out " + (d / "kept.yaml").string() + " --report " + (d / "kept").string(), out), 0)
      << out;
  // On screen: old → new for every parameter, the flagged one kept, and a warning.
  EXPECT_THAT(out, HasSubstr("old (built-in defaults)"));
  EXPECT_THAT(out, HasSubstr("heading_threshold.c: old kept: estimate"));
  EXPECT_THAT(out, HasSubstr("no covariance"));
  const nlohmann::json kept = nlohmann::json::parse(std::ifstream(d / "kept" / "summary.json"));
  const nlohmann::json* c = Parameter(kept, "heading_threshold.c");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE((*c)["flags"]["no_covariance"].get<bool>());
  EXPECT_FALSE((*c)["written"].get<bool>());
  EXPECT_EQ((*c)["new"].get<double>(), old_c);
  const double estimate = (*c)["estimate"].get<double>();
  EXPECT_EQ(LoadRunConfig((d / "kept.yaml").string()).monitor.heading_threshold.c, old_c);
  std::ifstream md(d / "kept" / "summary.md");
  const std::string md_text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_THAT(md_text, HasSubstr("**no covariance**"));
  EXPECT_THAT(md_text, HasSubstr("(old kept)"));

  ASSERT_EQ(RunRoverhm(args + " --accept-bounded --quiet --out " + (d / "accepted.yaml").string() + " --report " +
                           (d / "accepted").string()),
            0);
  const nlohmann::json accepted = nlohmann::json::parse(std::ifstream(d / "accepted" / "summary.json"));
  EXPECT_TRUE((*Parameter(accepted, "heading_threshold.c"))["written"].get<bool>());
  EXPECT_EQ(LoadRunConfig((d / "accepted.yaml").string()).monitor.heading_threshold.c, estimate);
}

// α = 0.05 needs 73 runs (W⁺(0, n) = z²/(n + z²) ≤ 0.05); 12 are refused before anything runs.
TEST(CalibrateTuneCli, UnattainableAlphaIsRefusedBeforeSimulating) {
  const fs::path d = fs::temp_directory_path() / ("roverhm_cli_alpha_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string study = (d / "study.yaml").string();
  std::ofstream(study) << kCalibrationStudy;
  std::string out;
  EXPECT_NE(RunRoverhm("tune " + study + " --alpha 0.05 --out " + (d / "t.yaml").string() + " --report " +
                           (d / "t").string(),
                       out),
            0);
  EXPECT_THAT(out, HasSubstr("--alpha 0.05 cannot be met with 12 training runs"));
  EXPECT_THAT(out, HasSubstr("at least 73 runs"));
  EXPECT_THAT(out, ::testing::Not(HasSubstr("training runs;")));  // the line printed after simulating
  EXPECT_FALSE(fs::exists(d / "t"));
  EXPECT_FALSE(fs::exists(d / "t.yaml"));
}

TEST(CalibrateTuneCli, BadInputIsRejectedWithAMessage) {
  const fs::path d = fs::temp_directory_path() / ("roverhm_cli_bad_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string study = (d / "study.yaml").string();
  std::ofstream(study) << "seed: 1\ngroups:\n  - {name: g, runs: 2, vary: {mission.start.x_m: {uniform: [2, 1]}}}\n";
  const std::string err = (d / "err.txt").string();
  std::system((kRoverhm + " calibrate " + study + " --out " + (d / "c.yaml").string() + " 2> " + err).c_str());
  std::ifstream in(err);
  const std::string msg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(msg, HasSubstr("study.yaml:3:"));
  EXPECT_THAT(msg, HasSubstr("bad bounds"));
  // An unknown algorithm is rejected before any run is simulated, listing the valid ones.
  const std::string good = (d / "good.yaml").string();
  std::ofstream(good) << kCalibrationStudy;
  std::system((kRoverhm + " tune " + good + " --algorithm SIMPLEX --out " + (d / "t.yaml").string() +
               " --report " + (d / "t").string() + " 2> " + err).c_str());
  std::ifstream in2(err);
  const std::string msg2((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  EXPECT_THAT(msg2, HasSubstr("SIMPLEX"));
  EXPECT_THAT(msg2, HasSubstr("COBYLA"));
}

}  // namespace
}  // namespace roverhm
