// Monte Carlo study layer: study-file parsing and sampling, the SQLite result store, threaded
// execution (determinism, resume, failures) and the report's statistics.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "studies/detectability/detectability_spec.h"
#include "studies/montecarlo/result_store.h"
#include "studies/montecarlo/study_report.h"
#include "studies/montecarlo/study_runner.h"
#include "studies/montecarlo/study_spec.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path MonteCarloTempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("roverhm_mc_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Short missions (4 s) so a study of a handful of runs takes about a second.
const char* kSmallStudy = R"(seed: 11
config:
  mission: {duration_s: 4}
vary:
  mission.start.heading_deg: {normal: [0, 3]}
  observer.mismatch.mass_scale: {uniform: [0.98, 1.02]}
groups:
  - name: nominal
    runs: 3
  - name: gyro
    runs: 3
    config: {faults: [{type: gyro-offset, magnitude_deg: 10}]}
    vary:
      faults[0].onset_s: {uniform: [1.5, 2.5]}
)";

std::string ConfigErrorOf(const std::string& text) {
  try {
    ParseStudySpec(text, "bad.yaml", ".");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// Every YAML file shipped under studies/ loads: study files (they have groups) as studies,
// detectability studies (studies/detectability/) as such, the others as run configs, so a renamed key cannot leave a documented command broken.
TEST(StudySpec, EveryShippedStudyAndConfigFileLoads) {
  int studies = 0, configs = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(ROVERHM_SOURCE_DIR) / "studies")) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(e.path().string());
    if (e.path().parent_path().filename() == "detectability") {
      EXPECT_GT(LoadDetectabilitySpec(e.path().string()).settings.size(), 0u);
      ++studies;
    } else if (text.find("\ngroups:") != std::string::npos) {
      const StudySpec s = LoadStudySpec(e.path().string());
      EXPECT_GT(s.TotalRuns(), 0);
      ++studies;
    } else {
      EXPECT_NO_THROW(LoadRunConfig(e.path().string()));
      ++configs;
    }
  }
  EXPECT_GE(studies, 3);
  EXPECT_GE(configs, 2);
}

TEST(StudySpec, ParsesGroupsVaryAndIndices) {
  const StudySpec s = ParseStudySpec(kSmallStudy, "small.yaml", ".");
  ASSERT_EQ(s.groups.size(), 2u);
  EXPECT_EQ(s.seed, 11u);
  EXPECT_EQ(s.TotalRuns(), 6);
  EXPECT_EQ(s.groups[1].vary.size(), 3u);  // two inherited + the group's own
  const std::vector<uint64_t> idx = s.RunIndices();
  EXPECT_EQ(idx[3], kRunsPerGroupStride);  // group 1 starts at 1e6 whatever group 0's size
  EXPECT_EQ(s.roc_scales.size(), 65u);  // 0.25 … 4 in steps of 2^(1/16)
  EXPECT_DOUBLE_EQ(s.roc_scales.front(), 0.25);
  EXPECT_DOUBLE_EQ(s.roc_scales.back(), 4.0);
}

TEST(StudySpec, QuickStudyIsAPrefixOfTheFullOne) {
  StudySpec full = ParseStudySpec(kSmallStudy, "small.yaml", ".");
  StudySpec quick = full;
  ResizeStudy(quick, 0, true);
  quick.quick_runs = 3;
  ResizeStudy(full, 10, false);
  EXPECT_EQ(full.Fingerprint(), quick.Fingerprint());  // sizes do not enter the fingerprint
  for (uint64_t i : quick.RunIndices())
    EXPECT_EQ(WriteRunConfig(MakeStudyRun(quick, i).config), WriteRunConfig(MakeStudyRun(full, i).config));
}

TEST(StudySpec, SampledRunConfigIsAppliedAndReplayable) {
  const StudySpec s = ParseStudySpec(kSmallStudy, "small.yaml", ".");
  const StudyRun r = MakeStudyRun(s, kRunsPerGroupStride + 1);
  EXPECT_EQ(r.group, "gyro");
  ASSERT_EQ(r.config.faults.size(), 1u);
  const double onset = r.config.faults[0].onset_s;
  EXPECT_GE(onset, 1.5);
  EXPECT_LE(onset, 2.5);
  EXPECT_DOUBLE_EQ(std::stod(r.sampled.at("faults[0].onset_s").ToString()), onset);
  EXPECT_EQ(r.config.seed, 11u);
  EXPECT_EQ(r.config.run_index, kRunsPerGroupStride + 1);
  // The stored YAML reproduces the configuration exactly (what `roverhm run FILE` reads).
  RunConfig back;
  YamlMap m = YamlMap::LoadString(WriteRunConfig(r.config), "replay.yaml");
  ReadRunConfig(m, back);
  EXPECT_EQ(WriteRunConfig(back), WriteRunConfig(r.config));
}

TEST(StudySpec, SamplingIsAPureFunctionOfSeedRunAndStream) {
  Distribution u;
  u.kind = Distribution::Kind::kUniform;
  u.args = {2.0, 3.0};
  u.stream = "start.x_m";
  Distribution v = u;
  v.stream = "start.y_m";
  const double a = Sample(u, 5, 17).number;
  EXPECT_EQ(a, Sample(u, 5, 17).number);
  EXPECT_NE(a, Sample(u, 5, 18).number);
  EXPECT_NE(a, Sample(u, 6, 17).number);
  EXPECT_NE(a, Sample(v, 5, 17).number);  // keys are independent streams
}

// A vary key is a run-configuration path: an old spelling warns once, names the new key, and
// gives the same draws and the same configuration as the new spelling (the stream keeps the old
// name); a key never used by a study before (a monitor parameter) varies too, with its own
// stream and the config file's range.
TEST(StudySpec, OldVaryKeySpellingWarnsAndEqualsTheNewKey) {
  const std::string head = "seed: 5\ngroups:\n  - name: g\n    runs: 4\n    config: {faults: [{type: gyro-offset}]}\n    vary:\n";
  const std::pair<const char*, const char*> pairs[] = {
      {"terrain.seed: {uniform_int: [1, 20]}", "terrain.synthetic.seed: {uniform_int: [1, 20]}"},
      {"start.x_m: {uniform: [-2, 2]}", "mission.start.x_m: {uniform: [-2, 2]}"},
      {"start.heading_deg: {normal: [0, 5]}", "mission.start.heading_deg: {normal: [0, 5]}"},
      {"target.y_m: {uniform: [-1, 1]}", "mission.waypoints[-1].y_m: {uniform: [-1, 1]}"},
      {"soil.peak_friction_coefficient: {uniform: [0.5, 0.7]}", "rover.peak_friction_coefficient: {uniform: [0.5, 0.7]}"},
      {"mismatch.friction_scale: {truncated_normal: [1, 0.1, 0.7, 1.3]}",
       "observer.mismatch.friction_scale: {truncated_normal: [1, 0.1, 0.7, 1.3]}"},
      {"fault.onset_s: {uniform: [1, 3]}", "faults[0].onset_s: {uniform: [1, 3]}"},
      {"fault.magnitude_deg: {uniform: [5, 15]}", "faults[0].magnitude_deg: {uniform: [5, 15]}"},
      {"fault.wheel: {choice: [front-left, rear-right]}", "faults[0].wheel: {choice: [front-left, rear-right]}"},
      {"fault.type: {choice: [gyro-offset, gyro-drift]}", "faults[0].type: {choice: [gyro-offset, gyro-drift]}"}};
  for (const auto& [old_spelling, new_spelling] : pairs) {
    SCOPED_TRACE(old_spelling);
    const std::string old_key = std::string(old_spelling).substr(0, std::string(old_spelling).find(':'));
    testing::internal::CaptureStderr();
    const StudySpec a = ParseStudySpec(head + "      " + old_spelling + "\n", "old.yaml", ".");
    const std::string err = testing::internal::GetCapturedStderr();
    const StudySpec b = ParseStudySpec(head + "      " + new_spelling + "\n", "new.yaml", ".");
    const std::string new_key = b.groups[0].vary.begin()->first;
    EXPECT_EQ(a.groups[0].vary.begin()->first, new_key);  // stored under the new key
    const std::vector<std::string> warned = RenamedKeysWarned();
    EXPECT_NE(std::find(warned.begin(), warned.end(), old_key), warned.end());
    if (!err.empty()) {
      EXPECT_THAT(err, HasSubstr("old.yaml:7:7: warning: " + old_key + " is an old spelling; use " + new_key));
    }
    for (uint64_t i : a.RunIndices()) {
      const StudyRun ra = MakeStudyRun(a, i), rb = MakeStudyRun(b, i);
      EXPECT_EQ(WriteRunConfig(ra.config), WriteRunConfig(rb.config)) << i;
      EXPECT_EQ(ra.sampled.at(new_key).ToString(), rb.sampled.at(new_key).ToString());
      // The draw is the old key's stream.
      EXPECT_EQ(rb.sampled.at(new_key).ToString(), Sample(b.groups[0].vary.at(new_key), 5, i).ToString());
      EXPECT_EQ(b.groups[0].vary.at(new_key).stream, old_key);
    }
  }
  // The runs of the committed paper study draw what they drew under the old spellings: run 5000001
  // (gyro offset, serpentine) with its values from before the rename.
  const StudySpec paper = LoadStudySpec((fs::path(ROVERHM_SOURCE_DIR) / "studies/montecarlo/paper.yaml").string());
  const StudyRun r = MakeStudyRun(paper, 5000001);
  EXPECT_EQ(r.config.terrain.synthetic.seed, 8u);
  EXPECT_EQ(r.config.mission.start.x_m, 0.7651965566647627);
  EXPECT_EQ(r.config.mismatch.friction_scale, 0.8612118203366456);
  // A monitor key varies like any other, with its range checked at parse time.
  const StudySpec m = ParseStudySpec(head + "      monitor.heading_threshold.c: {uniform: [0.01, 0.03]}\n", "m.yaml", ".");
  const StudyRun rm = MakeStudyRun(m, 0);
  EXPECT_GE(rm.config.monitor.heading_threshold.c, 0.01);
  EXPECT_LE(rm.config.monitor.heading_threshold.c, 0.03);
  EXPECT_THAT(ConfigErrorOf(head + "      monitor.vitals.sigma_accel: {uniform: [0, 1]}\n"),
              HasSubstr("monitor.vitals.sigma_accel: value 0 out of range"));
}

// Sampled values are applied as a config file would apply them, in the key table's order: a
// varied mission.kind resets the start before a varied start applies, whatever the file's order;
// an item key appends the first fault; an index beyond the list is refused at parse time.
TEST(StudySpec, VaryKeysApplyInTableOrderAsAConfigFileWould) {
  const StudySpec s = ParseStudySpec(R"(seed: 9
groups:
  - name: g
    runs: 3
    vary:
      mission.start.x_m: 1.5
      mission.kind: serpentine
      mission.waypoints[-1].x_m: 25
      faults[0].type: gyro-drift
      faults[0].onset_s: 4
)", "order.yaml", ".");
  for (uint64_t i : s.RunIndices()) {
    const StudyRun r = MakeStudyRun(s, i);
    EXPECT_EQ(r.config.mission.kind, MissionKind::kSerpentine);
    EXPECT_EQ(r.config.mission.start.x_m, 1.5);  // after the kind's reset
    EXPECT_EQ(r.config.mission.waypoints.back().x_m, 25.0);
    EXPECT_EQ(r.config.mission.waypoints.size(), MakeMission(MissionKind::kSerpentine).waypoints.size());
    ASSERT_EQ(r.config.faults.size(), 1u);
    EXPECT_EQ(r.config.faults[0].type, FaultType::kGyroDrift);
    EXPECT_EQ(r.config.faults[0].onset_s, 4.0);
  }
  EXPECT_FALSE(s.groups[0].FaultFree());  // it varies faults[0].type
  const std::string head = "seed: 1\ngroups:\n  - name: g\n    runs: 2\n    vary:\n";
  EXPECT_THAT(ConfigErrorOf(head + "      faults[1].onset_s: 3\n"), HasSubstr("no fault 1 (the configuration has 0"));
  EXPECT_THAT(ConfigErrorOf(head + "      mission.kind: waypoints\n"), HasSubstr("needs a waypoints list"));
  EXPECT_THAT(ConfigErrorOf(head + "      seed: {uniform_int: [1, 3]}\n"), HasSubstr("the study sets seed"));
  EXPECT_THAT(ConfigErrorOf(head + "      mission.waypoints: 3\n"), HasSubstr("unknown key to vary"));
  EXPECT_THAT(ConfigErrorOf(head + "      faults[0].magnitude: 0.1\n      faults[0].magnitude_deg: 5\n"),
              HasSubstr("not both"));
  EXPECT_THAT(ConfigErrorOf(head + "      observer.mismatch.mass_scale: {uniform: [-1, 1]}\n"),
              HasSubstr("observer.mismatch.mass_scale: value -1 out of range"));
}

TEST(StudySpec, DistributionsRespectTheirLawsOverManyRuns) {
  const StudySpec s = ParseStudySpec(R"(seed: 3
groups:
  - name: g
    runs: 1
    vary:
      mission.start.x_m: {truncated_normal: [0, 1, -0.5, 2]}
      terrain.synthetic.crater_count: {uniform_int: [1, 3]}
      faults[0].wheel: {choice: [front-left, rear-right], weights: [3, 1]}
      observer.mismatch.mass_scale: {normal: [1, 0.1]}
)", "laws.yaml", ".");
  const auto& v = s.groups[0].vary;
  const int n = 4000;
  int front = 0, ints[4] = {0, 0, 0, 0};
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = Sample(v.at("mission.start.x_m"), 3, i).number;
    ASSERT_GT(x, -0.5);
    ASSERT_LT(x, 2.0);
    const double k = Sample(v.at("terrain.synthetic.crater_count"), 3, i).number;
    ASSERT_TRUE(k == 1 || k == 2 || k == 3) << k;
    ints[static_cast<int>(k)]++;
    front += Sample(v.at("faults[0].wheel"), 3, i).text == "front-left";
    const double m = Sample(v.at("observer.mismatch.mass_scale"), 3, i).number;
    sum += m;
    sum2 += m * m;
  }
  // Binomial standard deviations at n = 4000: weight 3/4 → 0.0068; each integer 1/3 → 0.0075;
  // the normal's mean ± 0.1/√n = 0.0016 and its sd within ~1.1%. Tolerances are ~5 sd.
  EXPECT_NEAR(front / double(n), 0.75, 0.035);
  for (int k = 1; k <= 3; ++k) EXPECT_NEAR(ints[k] / double(n), 1.0 / 3.0, 0.04);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.008);
  EXPECT_NEAR(sd, 0.1, 0.006);
}

TEST(StudySpec, MalformedFilesAreRejectedWithFileLineAndReason) {
  const std::string head = "seed: 1\ngroups:\n  - name: g\n    runs: 2\n    vary:\n";
  EXPECT_THAT(ConfigErrorOf(head + "      mission.start.x_m: {gamma: [1, 2]}\n"),
              HasSubstr("bad.yaml:6:26: groups[0].vary.mission.start.x_m: unknown distribution"));
  EXPECT_THAT(ConfigErrorOf(head + "      mission.start.x_m: {uniform: [3, 1]}\n"), HasSubstr("bad bounds"));
  EXPECT_THAT(ConfigErrorOf(head + "      mission.start.x_m: {normal: [0, -1]}\n"),
              HasSubstr("standard deviation must be > 0"));
  EXPECT_THAT(ConfigErrorOf(head + "      mission.start.x_m: {truncated_normal: [0, 1, 8, 9]}\n"),
              HasSubstr("less than 0.1%"));
  EXPECT_THAT(ConfigErrorOf(head + "      start.z_m: 3\n"),
              HasSubstr("unknown key to vary (valid: a key of docs/config_keys.md"));
  EXPECT_THAT(ConfigErrorOf(head + "      start.z_m: 3\n"), HasSubstr("old spellings: terrain.seed"));
  EXPECT_THAT(ConfigErrorOf(head + "      faults[0].wheel: {choice: [front-middle]}\n"), HasSubstr("front-middle"));
  EXPECT_THAT(ConfigErrorOf(head + "      faults[0].wheel: {uniform: [0, 1]}\n"), HasSubstr("use choice"));
  EXPECT_THAT(ConfigErrorOf(head + "      terrain.synthetic.seed: {uniform: [0, 9]}\n"), HasSubstr("integer key"));
  EXPECT_THAT(ConfigErrorOf(head + "      faults[0].wheel: {choice: [front-left], weights: [-1]}\n"),
              HasSubstr("weights must be >= 0"));
  EXPECT_THAT(ConfigErrorOf("seed: 1\ngroups:\n  - name: g\n    runs: -5\n"), HasSubstr("bad.yaml:4:11: groups[0].runs"));
  EXPECT_THAT(ConfigErrorOf("seed: 1\ngroups:\n  - name: g\n"), HasSubstr("needs a run count"));
  EXPECT_THAT(ConfigErrorOf("seed: 1\n"), HasSubstr("needs a list of groups"));
  EXPECT_THAT(ConfigErrorOf("seed: 1\ngroups:\n  - {name: 'bad name!', runs: 1}\n"),
              HasSubstr("expected a name of letters, digits"));
  EXPECT_THAT(ConfigErrorOf("seed: 1\ngroups:\n  - {name: g, runs: 1}\n  - {name: g, runs: 1}\n"),
              HasSubstr("duplicate group name"));
  EXPECT_THAT(ConfigErrorOf("seed: 1\nrunz: 3\ngroups:\n  - {name: g, runs: 1}\n"), HasSubstr("unknown key 'runz'"));
  EXPECT_THAT(ConfigErrorOf("seed: 1\ngroups:\n  - {name: g, runs: 1, config: {rover: {mass_kg: -1}}}\n"),
              HasSubstr("mass_kg"));
}

RunRecord SampleRecord() {
  RunRecord r;
  r.run_index = 42;
  r.group = "g";
  r.seed = 9;
  r.status = RunStatus::kCompleted;
  r.mission_kind = "straight";
  r.fault_type = "gyro-offset";
  r.fault_onset_s = 5.0;
  r.fault_magnitude = 0.1745;
  r.completed = true;
  r.mission_time_s = 50.2;
  r.health_min = 0.2;
  r.health_min_time_s = 1.0;
  r.health_min_after_onset = 0.7;
  r.at(Residual::kHeading, ThresholdKind::kAdaptive) = {5.02, {true, false, 0.02}, 4.9, true};
  r.roc[0][0] = {{0, 0, 1}, {0.02, NAN, 0.01}};
  r.steps = 1000;
  r.wall_s = 1.5;
  r.simulated_s = 60;
  r.sampled = {{"faults[0].onset_s", "5"}};
  r.config_yaml = "seed: 9\n";
  // A first decision revised once (the store keeps both, with their times and evidence).
  IsolationDecision first;
  first.fault = "motor-degradation|friction";
  first.side = 1;
  first.time_s = 5.1;
  first.decided_s = 6.1;
  first.row = 5;
  first.strength = 1.25;
  first.evidence = "effort.right z = 1.25 (R = 0.5 V, U = 6 V): side effort only";
  IsolationDecision final_decision;
  final_decision.fault = "gyro-offset";
  final_decision.time_s = 5.3;
  final_decision.decided_s = 7.0;
  final_decision.row = 4;
  final_decision.strength = 3.5;
  final_decision.evidence = "heading z = 3.5 (R = 0.17 rad, U = 0.2 rad): the heading stepped";
  r.isolation.decisions = {first, final_decision};
  return r;
}

TEST(ResultStore, RoundTripsRecordsIncludingNaNAndRejectsDuplicates) {
  const fs::path d = MonteCarloTempDir("store");
  ResultStore store((d / "s.sqlite").string());
  const RunRecord r = SampleRecord();
  store.Insert(r);
  EXPECT_TRUE(store.Load(42).SameResult(r));
  EXPECT_TRUE(std::isnan(store.Load(42).at(Residual::kVelocity, ThresholdKind::kStatic).alarms.delay_s));
  EXPECT_DOUBLE_EQ(store.Load(42).at(Residual::kHeading, ThresholdKind::kAdaptive).at_risk_s, 4.9);
  EXPECT_DOUBLE_EQ(store.Load(42).wall_s, 1.5);
  const IsolationResult iso = store.Load(42).isolation;
  ASSERT_EQ(iso.decisions.size(), 2u);
  EXPECT_EQ(iso.First().fault, "motor-degradation|friction");
  EXPECT_EQ(iso.First().side, 1);
  EXPECT_DOUBLE_EQ(iso.Final().decided_s, 7.0);
  EXPECT_EQ(iso.Final().evidence, r.isolation.Final().evidence);
  EXPECT_THAT([&] {
    try {
      store.Insert(r);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), HasSubstr("cannot store run 42"));
  EXPECT_EQ(store.Count(), 1);
  store.SetMeta("fingerprint", "abc");
  EXPECT_EQ(store.GetMeta("fingerprint"), "abc");
  EXPECT_EQ(store.GetMeta("absent"), "");
  // A shard merges once: duplicates are ignored, the shard file is removed.
  {
    ResultStore shard((d / "shard.sqlite").string());
    RunRecord r2 = r;
    r2.run_index = 43;
    shard.Insert(r);
    shard.Insert(r2);
  }
  EXPECT_EQ(store.MergeShard((d / "shard.sqlite").string()), 1);
  EXPECT_FALSE(fs::exists(d / "shard.sqlite"));
  EXPECT_EQ(store.StoredIndices(), (std::set<uint64_t>{42, 43}));
  store.ExportCsv((d / "runs.csv").string());
  std::ifstream csv(d / "runs.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("run_index,grp,seed,status"));
  EXPECT_THAT(header, HasSubstr("heading_adaptive_delay_s"));
  EXPECT_THAT(header, HasSubstr("heading_adaptive_at_risk_s"));
}

// A store written by an older schema (here 4: one isolation answer per run, no decisions) is
// refused with the versions and what to do, not read with the isolation it lacks.
TEST(ResultStore, RefusesAnOlderSchemaWithAClearMessage) {
  const fs::path d = MonteCarloTempDir("store-old");
  const std::string path = (d / "s.sqlite").string();
  {
    ResultStore store(path);
    store.SetMeta("schema_version", "4");
  }
  try {
    ResultStore again(path);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("result store schema 4, this build reads 5"));
    EXPECT_THAT(e.what(), HasSubstr("isolation decision"));
    EXPECT_THAT(e.what(), HasSubstr("--out"));
  }
}

TEST(ResultStore, StoresEveryRunStatusAsItsText) {
  const fs::path d = MonteCarloTempDir("status");
  {
    ResultStore store((d / "s.sqlite").string());
    RunRecord r = SampleRecord();
    for (RunStatus st : kRunStatuses) {
      r.status = st;
      store.Insert(r);
      EXPECT_EQ(store.Load(r.run_index).status, st) << ToString(st);
      ++r.run_index;
    }
    store.ExportCsv((d / "runs.csv").string());
  }
  std::ifstream in(d / "runs.csv");
  const std::string csv((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(csv, HasSubstr(",left-terrain,"));
  EXPECT_THAT(csv, HasSubstr(",tip-over-pitch,"));
}

StudyExecutionOptions Quiet(int threads, long stop_after = -1) {
  StudyExecutionOptions o;
  o.threads = threads;
  o.progress = false;
  o.stop_after = stop_after;
  return o;
}

void ExpectSameResults(const ResultStore& a, const ResultStore& b) {
  const auto ra = a.LoadAll(), rb = b.LoadAll();
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t i = 0; i < ra.size(); ++i) EXPECT_TRUE(ra[i].SameResult(rb[i])) << "run " << ra[i].run_index;
}

TEST(StudyRunner, OneAndTwoThreadsGiveBitIdenticalResults) {
  const StudySpec s = ParseStudySpec(kSmallStudy, "small.yaml", ".");
  const fs::path d = MonteCarloTempDir("threads");
  ResultStore one((d / "one.sqlite").string()), two((d / "two.sqlite").string());
  ExecuteRuns(s, s.RunIndices(), one, Quiet(1));
  ExecuteRuns(s, s.RunIndices(), two, Quiet(2));
  EXPECT_EQ(one.Count(), 6);
  ExpectSameResults(one, two);
  // The gyro-offset runs are detected by the adaptive heading threshold, the nominal ones
  // raise no alarm (a sanity check that records carry real results).
  for (const RunRecord& r : one.LoadAll()) {
    ASSERT_TRUE(r.ok()) << ToString(r.status) << ": " << r.reason;
    const DetectionRecord& h = r.at(Residual::kHeading, ThresholdKind::kAdaptive);
    if (r.fault_type == "none") EXPECT_FALSE(h.false_alarm()) << r.run_index;
    else EXPECT_TRUE(h.detected) << r.run_index;
    EXPECT_EQ(r.roc[0][0].false_alarm.size(), s.roc_scales.size());
  }
}

TEST(StudyRunner, ResumeAfterAnInterruptionEqualsAnUninterruptedStudy) {
  const StudySpec s = ParseStudySpec(kSmallStudy, "small.yaml", ".");
  const fs::path d = MonteCarloTempDir("resume");
  ResultStore full((d / "full.sqlite").string()), part((d / "part.sqlite").string());
  ExecuteRuns(s, s.RunIndices(), full, Quiet(2));
  ExecuteRuns(s, s.RunIndices(), part, Quiet(1, 2));  // "killed" after 2 stored runs
  ASSERT_EQ(part.Count(), 2);
  const std::vector<uint64_t> pending = PendingRuns(s, part.StoredIndices(), 0, 1);
  EXPECT_EQ(pending.size(), 4u);
  ExecuteRuns(s, pending, part, Quiet(2));
  EXPECT_TRUE(PendingRuns(s, part.StoredIndices(), 0, 1).empty());
  ExpectSameResults(full, part);
}

TEST(StudyRunner, PendingRunsSplitAcrossRanksWithoutOverlap) {
  StudySpec s = ParseStudySpec(kSmallStudy, "small.yaml", ".");
  ResizeStudy(s, 5, false);
  const std::set<uint64_t> stored = {0, kRunsPerGroupStride + 2};
  std::set<uint64_t> seen;
  for (int rank = 0; rank < 3; ++rank)
    for (uint64_t i : PendingRuns(s, stored, rank, 3)) EXPECT_TRUE(seen.insert(i).second) << i;
  EXPECT_EQ(seen.size(), 8u);
  for (uint64_t i : stored) EXPECT_FALSE(seen.count(i));
}

TEST(StudyRunner, AFailingRunIsRecordedAndTheStudyGoesOn) {
  // Group "off": the start lies outside the 80 m × 80 m terrain → the run cannot proceed.
  const StudySpec s = ParseStudySpec(R"(seed: 2
config:
  mission: {duration_s: 2}
groups:
  - name: ok
    runs: 1
  - name: off
    runs: 1
    vary:
      mission.start.x_m: 500
)", "fail.yaml", ".");
  const fs::path d = MonteCarloTempDir("fail");
  ResultStore store((d / "s.sqlite").string());
  const StudyExecution ex = ExecuteRuns(s, s.RunIndices(), store, Quiet(2));
  EXPECT_EQ(ex.executed, 2);
  EXPECT_EQ(ex.failed, 1);
  const RunRecord bad = store.Load(kRunsPerGroupStride);
  EXPECT_FALSE(bad.ok());
  EXPECT_FALSE(bad.reason.empty());
  EXPECT_TRUE(store.Load(0).ok());
  const StudyReport rep = MakeStudyReport(store.LoadAll(), s.roc_scales);
  EXPECT_EQ(rep.ok_runs, 1);
  EXPECT_EQ(rep.runs_by_status.at(bad.status), 1);
}

TEST(StudyRunner, ARunThatLeavesTheTerrainIsRecordedAsLeftTerrain) {
  // An 8 m gentle patch (no craters or rocks) and a target 20 m north: the rover drives off
  // its edge within ~20 s; it must be "left-terrain", not a tip-over.
  const StudySpec s = ParseStudySpec(R"(seed: 3
config:
  terrain: {synthetic: {size_x_m: 8, size_y_m: 8, crater_count: 0, rock_count: 0, fbm_rms_m: 0.03}}
  mission: {kind: waypoints, waypoints: [[20, 0]], duration_s: 60}
groups:
  - name: off
    runs: 1
)", "edge.yaml", ".");
  const RunRecord r = ExecuteStudyRun(s, 0);
  EXPECT_EQ(r.status, RunStatus::kLeftTerrain) << ToString(r.status) << ": " << r.reason;
  EXPECT_FALSE(r.ok());
  EXPECT_THAT(r.reason, HasSubstr("terrain"));
  EXPECT_LT(r.simulated_s, 60.0);
  const StudyReport rep = MakeStudyReport({r}, s.roc_scales);
  EXPECT_EQ(rep.runs_by_status.at(RunStatus::kLeftTerrain), 1);
  EXPECT_THAT(rep.ToMarkdown(), HasSubstr("left-terrain 1"));
  EXPECT_EQ(rep.ToJson()["runs"]["by_status"]["left-terrain"], 1);
}

// A hand-made record: run i of `fault_type` (onset 5 s when faulty), every residual group and
// threshold kind scored by EvaluateDetection on the same 0.1 s alarm series over 0 … 20 s,
// alarmed at the samples `alarm_k`.
// One isolation decision (the report reads fault, wheel and side).
IsolationDecision Decision(const std::string& fault, int wheel, int side, double decided_s) {
  IsolationDecision d;
  d.fault = fault;
  d.wheel = wheel;
  d.side = side;
  d.time_s = decided_s - 1.0;
  d.decided_s = decided_s;
  return d;
}

RunRecord HandRecord(uint64_t i, const std::string& fault_type, const std::vector<int>& alarm_k,
                     double magnitude = NAN) {
  RunRecord r;
  r.run_index = i;
  r.mission_kind = "straight";
  r.fault_type = fault_type;
  r.fault_magnitude = magnitude;
  const bool faulty = fault_type != "none";
  if (faulty) r.fault_onset_s = 5.0;
  std::vector<double> t;
  std::vector<bool> alarm, active;
  for (int k = 0; k <= 200; ++k) {
    t.push_back(0.1 * k);
    alarm.push_back(std::find(alarm_k.begin(), alarm_k.end(), k) != alarm_k.end());
    active.push_back(true);
  }
  const DetectionResult d = EvaluateDetection(t, alarm, active, faulty ? std::optional<double>(5.0) : std::nullopt,
                                              DetectionParams{});
  for (auto& row : r.detection)
    for (DetectionRecord& rec : row) rec = MakeDetectionRecord(d);
  for (auto& row : r.roc)
    for (auto& roc : row) roc = {{static_cast<uint8_t>(d.false_alarm)}, {d.detected ? d.detection_delay_s : NAN}};
  r.health_min = 0.5;
  r.health_min_after_onset = 0.5;
  return r;
}

TEST(StudyReport, CountsRatesDelaysAndWilsonIntervals) {
  std::vector<RunRecord> runs;
  // 10 fault-free runs, one with a false alarm at 3 s; 10 faulty runs (onset 5 s), 8 detected
  // with delays 0.1 … 0.8 s, 2 without an alarm.
  for (int i = 0; i < 20; ++i) {
    std::vector<int> alarms;
    if (i == 3) alarms = {30};
    if (i >= 12) alarms = {50 + (i - 11)};
    runs.push_back(HandRecord(i, i < 10 ? "none" : "gyro-offset", alarms));
  }
  const StudyReport rep = MakeStudyReport(runs, {1.0});
  const ReportRow* nominal = nullptr;
  const ReportRow* faulty = nullptr;
  for (const ReportRow& r : rep.rows) {
    if (r.residual != "heading" || r.kind != "adaptive") continue;
    (r.fault_type == "none" ? nominal : faulty) = &r;
  }
  ASSERT_TRUE(nominal && faulty);
  EXPECT_EQ(nominal->false_alarm.successes, 1);
  EXPECT_EQ(nominal->false_alarm.trials, 10);
  // Wilson 95% for 1/10: [0.0179, 0.4042] (Wilson 1927; e.g. Agresti & Coull 1998, table values).
  EXPECT_NEAR(nominal->false_alarm.ci.lower, 0.0179, 5e-4);
  EXPECT_NEAR(nominal->false_alarm.ci.upper, 0.4042, 5e-4);
  EXPECT_EQ(faulty->detection.successes, 8);
  EXPECT_EQ(faulty->missed, 2);
  EXPECT_NEAR(faulty->delay_median_s, 0.4, 1e-9);  // 4th of 8 (nearest rank ⌈0.5·8⌉)
  EXPECT_NEAR(faulty->delay_p90_s, 0.8, 1e-9);     // ⌈0.9·8⌉ = 8th
  EXPECT_NEAR(faulty->delay_max_s, 0.8, 1e-9);
  EXPECT_EQ(faulty->within_1s.successes, 8);
  ASSERT_EQ(rep.health.size(), 2u);
}

// The report scores hand-made records with the rule: the run-5000082 case (an alarm before the
// onset, then after it) is a false alarm — not within 1 s, its isolation wrong, counted in the
// confusion matrix's "false alarm" column; false alarms per hour pool fault-free runs and the
// pre-onset parts of faulty runs; targets are judged on the Wilson / Garwood bound.
TEST(StudyReport, ScoresHandMadeRecordsByTheOneRule) {
  std::vector<RunRecord> runs;
  // Fault-free: 4 runs, one alarming at 15 s (at risk 15 s), the others 20 s each.
  for (int i = 0; i < 3; ++i) runs.push_back(HandRecord(i, "none", {}));
  runs.push_back(HandRecord(3, "none", {150}));
  runs.back().isolation.decisions = {Decision("gyro-drift", -1, -1, 15.0)};
  // Motor failure on the middle-left wheel, onset 5 s: isolated right by the final answer alone
  // in every run; run 12 alarmed at 3.0 s first (at risk 3 s), run 13 at 6.5 s (δ = 1.5 s; its
  // first decision gyro-offset, revised), run 14 never.
  for (int i = 10; i < 15; ++i) {
    std::vector<int> alarms = {52};  // δ = 0.2 s
    if (i == 12) alarms = {30, 52};
    if (i == 13) alarms = {65};
    if (i == 14) alarms = {};
    RunRecord r = HandRecord(i, "motor-failure", alarms);
    r.fault_wheel = "middle-left";
    if (i != 14) r.isolation.decisions = {Decision("motor-failure", 1, 0, 6.0)};
    // Run 13 first decided gyro-offset (its heading alarmed first), then revised to the wheel.
    if (i == 13) r.isolation.decisions.insert(r.isolation.decisions.begin(), Decision("gyro-offset", -1, -1, 7.5));
    runs.push_back(r);
  }
  // Gyro offsets of 3° (run 20, detected 0.1 s) and 8° (run 21 detected 0.1 s, run 22 detected
  // 2.0 s after the onset).
  runs.push_back(HandRecord(20, "gyro-offset", {51}, DegToRad(3)));
  runs.push_back(HandRecord(21, "gyro-offset", {51}, DegToRad(8)));
  runs.push_back(HandRecord(22, "gyro-offset", {70}, DegToRad(8)));
  for (RunRecord& r : runs)
    if (r.fault_type == "gyro-offset") r.isolation.decisions = {Decision("gyro-offset", -1, -1, 6.0)};

  const StudySpec spec = ParseStudySpec(R"(seed: 1
groups: [{name: g, runs: 1}]
targets:
  - {fault: motor-failure, metric: within_1s, at_least: 0.5}
  - {fault: motor-failure, metric: wheel_isolated, at_least: 0.1}
  - {fault: none, metric: false_alarm, at_most: 0.9}
  - {metric: false_alarms_per_hour, at_most: 1000}
  - {fault: gyro-offset, metric: within_1s, at_least: 0.01, magnitude_deg_at_least: 5}
  - {fault: gyro-offset, metric: within_1s, at_least: 0.01, magnitude_deg_at_least: 20}
  - {fault: motor-failure, metric: wheel_isolated_first, at_least: 0.1}
)", "targets.yaml", ".");
  const StudyReport rep = MakeStudyReport(runs, {1.0}, spec.targets);
  const ReportRow* motor = nullptr;
  for (const ReportRow& r : rep.rows)
    if (r.fault_type == "motor-failure" && r.residual == "any" && r.kind == "adaptive") motor = &r;
  ASSERT_TRUE(motor);
  EXPECT_EQ(motor->runs, 5);
  EXPECT_EQ(motor->false_alarm.successes, 1);  // run 12
  EXPECT_EQ(motor->detection.successes, 3);    // 10, 11, 13 within the 10 s window
  EXPECT_EQ(motor->missed, 1);                 // run 14
  EXPECT_EQ(motor->within_1s.successes, 2);    // run 12's alarm 0.2 s after the onset does not count
  EXPECT_EQ(motor->within_5s.successes, 3);
  // Per hour, this row: 1 event in 4·5 + 3 s = 23 s.
  EXPECT_EQ(motor->false_alarms_per_hour.events, 1);
  EXPECT_NEAR(motor->false_alarms_per_hour.exposure_h, 23.0 / 3600, 1e-9);
  // Isolation: the answer is right in runs 10–13, but run 12's was decided by its false alarm.
  const IsolationRow* iso = nullptr;
  for (const IsolationRow& i : rep.isolation)
    if (i.fault_type == "motor-failure" && i.mission == "all") iso = &i;
  ASSERT_TRUE(iso);
  EXPECT_EQ(iso->fault.successes, 3);
  EXPECT_EQ(iso->wheel.successes, 3);
  // The first decision: run 13's was gyro-offset, so 2 of 5 (runs 10 and 11); one run revised.
  EXPECT_EQ(iso->first_fault.successes, 2);
  EXPECT_EQ(iso->first_wheel.successes, 2);
  EXPECT_EQ(iso->first_side.successes, 2);
  EXPECT_EQ(iso->revised, 1);
  {
    const ConfusionMatrix& f = rep.confusion_first;
    const size_t mf = static_cast<size_t>(std::find(f.injected.begin(), f.injected.end(), "motor-failure") - f.injected.begin());
    const size_t go = static_cast<size_t>(std::find(f.isolated.begin(), f.isolated.end(), "gyro-offset") - f.isolated.begin());
    const size_t mfc = static_cast<size_t>(std::find(f.isolated.begin(), f.isolated.end(), "motor-failure") - f.isolated.begin());
    ASSERT_LT(mf, f.injected.size());
    ASSERT_LT(go, f.isolated.size());
    EXPECT_EQ(f.counts[mf][go], 1);   // run 13's first decision
    EXPECT_EQ(f.counts[mf][mfc], 2);  // runs 10, 11
  }
  // The confusion matrix puts runs 3 and 12 under "false alarm".
  const ConfusionMatrix& m = rep.confusion;
  const auto col = [&](const std::string& c) {
    return static_cast<size_t>(std::find(m.isolated.begin(), m.isolated.end(), c) - m.isolated.begin());
  };
  const auto row = [&](const std::string& f) {
    return static_cast<size_t>(std::find(m.injected.begin(), m.injected.end(), f) - m.injected.begin());
  };
  ASSERT_LT(col(kFalseAlarmColumn), m.isolated.size());
  EXPECT_EQ(m.counts[row("motor-failure")][col(kFalseAlarmColumn)], 1);
  EXPECT_EQ(m.counts[row("motor-failure")][col("motor-failure")], 3);
  EXPECT_EQ(m.counts[row("none")][col(kFalseAlarmColumn)], 1);
  EXPECT_EQ(m.counts[row("none")][col("none")], 3);
  EXPECT_EQ(col("gyro-drift"), m.isolated.size());  // run 3's answer is not a column
  // All runs pooled: 2 events (runs 3 and 12) in 3·20 + 15 + (4·5 + 3) + 3·5 = 113 s.
  const PooledFalseAlarmRow* pooled = nullptr;
  for (const PooledFalseAlarmRow& p : rep.pooled_false_alarms)
    if (p.residual == "any" && p.kind == "adaptive") pooled = &p;
  ASSERT_TRUE(pooled);
  EXPECT_EQ(pooled->runs, 12);
  const PoissonRate expected = FalseAlarmsPerHour(2, 113.0);
  EXPECT_EQ(pooled->false_alarms_per_hour.events, 2);
  EXPECT_NEAR(pooled->false_alarms_per_hour.exposure_h, expected.exposure_h, 1e-9);
  EXPECT_NEAR(pooled->false_alarms_per_hour.upper, expected.upper, 1e-6 * expected.upper);
  // Targets: within 1 s 2/5 has a Wilson lower bound 0.118 < 0.5: missed; wheel 3/5 lower 0.231
  // ≥ 0.1: met; fault-free false alarms 1/4, upper 0.781 ≤ 0.9: met; per hour: 2 in 113 s,
  // Garwood upper 7.22/(113/3600) = 230 /h ≤ 1000: met; of the two 8° gyro runs one is within
  // 1 s (run 22 is 2 s late), 1/2, lower 0.095 ≥ 0.01: met; no run reaches 20°: missed.
  ASSERT_EQ(rep.targets.size(), 7u);
  EXPECT_FALSE(rep.targets[0].met);
  EXPECT_NEAR(rep.targets[0].judged, WilsonScoreInterval(2, 5).lower, 1e-12);
  EXPECT_STREQ(rep.targets[0].judged_on, "Wilson lower");
  EXPECT_TRUE(rep.targets[1].met);
  EXPECT_TRUE(rep.targets[2].met);
  EXPECT_NEAR(rep.targets[2].judged, WilsonScoreInterval(1, 4).upper, 1e-12);
  EXPECT_TRUE(rep.targets[3].met);
  EXPECT_NEAR(rep.targets[3].judged, expected.upper, 1e-6 * expected.upper);
  EXPECT_STREQ(rep.targets[3].judged_on, "Garwood upper");
  EXPECT_EQ(rep.targets[4].runs, 2);
  EXPECT_EQ(rep.targets[4].rate.successes, 1);
  EXPECT_TRUE(rep.targets[4].met);
  EXPECT_EQ(rep.targets[5].runs, 0);
  EXPECT_FALSE(rep.targets[5].met);
  // The final decision's wheel: 3/5 (target 1); the first decision's: 2/5, Wilson lower 0.118.
  EXPECT_EQ(rep.targets[1].rate.successes, 3);
  EXPECT_EQ(rep.targets[6].rate.successes, 2);
  EXPECT_NEAR(rep.targets[6].judged, WilsonScoreInterval(2, 5).lower, 1e-12);
  EXPECT_TRUE(rep.targets[6].met);
  const std::string md = rep.ToMarkdown();
  EXPECT_THAT(md, HasSubstr("## Targets"));
  EXPECT_THAT(md, HasSubstr("5 of 7 met"));
  EXPECT_THAT(md, HasSubstr("Confusion matrix of the first decision"));
  EXPECT_THAT(md, HasSubstr("motor-failure: within_1s >= 0.5"));
  EXPECT_THAT(md, HasSubstr("gyro-offset, magnitude >= 5 deg: within_1s >= 0.01"));
  EXPECT_THAT(md, HasSubstr("**missed** (no runs)"));
  EXPECT_THAT(md, HasSubstr("| all runs | 12 |"));
  const nlohmann::json j = rep.ToJson();
  EXPECT_EQ(j["targets"].size(), 7u);
  EXPECT_EQ(j["confusion_first"]["injected"], j["confusion"]["injected"]);
  EXPECT_NE(j["confusion_first"]["counts"], j["confusion"]["counts"]);  // run 13
  EXPECT_EQ(j["targets"][0]["met"], false);
  EXPECT_EQ(j["false_alarms_all_runs"][0]["false_alarms_per_hour"]["false_alarm_runs"], 2);
}

TEST(StudyTargets, MalformedTargetsAreRejectedWithFileLineAndKey) {
  auto error = [](const std::string& targets) {
    return ConfigErrorOf("seed: 1\ngroups: [{name: g, runs: 1}]\ntargets:\n" + targets);
  };
  EXPECT_THAT(error("  - {fault: none, metric: false_alarm, at_least: 0.5}\n"),
              HasSubstr("targets[0].at_least: metric false_alarm takes at_most"));
  EXPECT_THAT(error("  - {fault: none, metric: false_alarm, at_least: 0.5}\n"), HasSubstr("bad.yaml:4:"));
  EXPECT_THAT(error("  - {metric: within_1s}\n"), HasSubstr("targets[0].at_least: metric within_1s needs at_least"));
  EXPECT_THAT(error("  - {metric: within_2s, at_least: 0.9}\n"), HasSubstr("unknown value 'within_2s'"));
  EXPECT_THAT(error("  - {metric: within_1s, at_least: 1.5}\n"), HasSubstr("targets[0].at_least"));
  EXPECT_THAT(error("  - {fault: none, metric: within_1s, at_least: 0.5}\n"),
              HasSubstr("targets[0].fault: metric within_1s is measured on faulty runs"));
  EXPECT_THAT(error("  - {fault: motor-failure, metric: within_1s, at_least: 0.5, magnitude_at_least: 1}\n"),
              HasSubstr("targets[0].magnitude_at_least: needs a fault with a magnitude"));
  EXPECT_THAT(error("  - {fault: friction, metric: within_1s, at_least: 0.5, magnitude_deg_at_least: 1}\n"),
              HasSubstr("degrees apply to gyro-offset and gyro-drift only"));
  EXPECT_THAT(error("  - {fault: gyro-offset, metric: within_1s, at_least: 0.5, magnitude_deg_at_least: 9, "
                    "magnitude_deg_at_most: 5}\n"),
              HasSubstr("the magnitude range is empty"));
  EXPECT_THAT(error("  - {fault: motor-failure, metric: wheel_isolated, at_least: 0.5, residual: heading}\n"),
              HasSubstr("targets[0].residual: metric wheel_isolated takes no residual"));
  EXPECT_THAT(error("  - {metric: false_alarm, at_most: 0.5, colour: red}\n"), HasSubstr("unknown key 'colour'"));
  EXPECT_THAT(error("  - {metric: false_alarm, at_most: 0.5, mission: moon}\n"), HasSubstr("unknown value 'moon'"));
  EXPECT_THAT(error("  {metric: false_alarm}\n"), HasSubstr("targets: expected a list"));
  // Targets are not part of the fingerprint: the same runs under other targets.
  const StudySpec a = ParseStudySpec("seed: 1\ngroups: [{name: g, runs: 1}]\n", "a.yaml", ".");
  const StudySpec b = ParseStudySpec(
      "seed: 1\ngroups: [{name: g, runs: 1}]\ntargets: [{metric: false_alarm, at_most: 0.01}]\n", "a.yaml", ".");
  EXPECT_EQ(a.Fingerprint(), b.Fingerprint());
  ASSERT_EQ(b.targets.size(), 1u);
  EXPECT_EQ(b.targets[0].description, "every run: false_alarm <= 0.01");
}

}  // namespace
}  // namespace roverhm
