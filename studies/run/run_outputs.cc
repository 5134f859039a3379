#include "studies/run/run_outputs.h"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "studies/io/atomic_file.h"
#include "studies/io/number_format.h"
#include "studies/io/exit_codes.h"
#include "studies/io/yaml_json.h"

namespace roverhm {

namespace {
nlohmann::json DetectionJson(const DetectionResult& d) {
  nlohmann::json j;
  j["first_alarm_s"] = d.any_alarm ? JsonNumber(d.first_alarm_s) : nlohmann::json();
  j["delay_s"] = (d.fault_present && d.detected) ? JsonNumber(d.detection_delay_s) : nlohmann::json();
  j["verdict"] = ToString(d.verdict);
  j["false_alarm"] = d.false_alarm;
  j["detected"] = d.detected;
  j["missed_detection"] = d.missed_detection;
  j["at_risk_s"] = d.at_risk_s;
  j["time_under_alarm_s"] = d.time_under_alarm_s;
  j["alarm_episodes"] = d.alarm_episodes;
  return j;
}
}  // namespace

nlohmann::json SummaryJson(const RunResult& r, const RunConfig& c, const Provenance& provenance) {
  nlohmann::json j;
  j["status"] = ToString(r.status);
  j["message"] = r.report.message;
  j["mission"]["kind"] = ToString(c.mission.kind);
  j["mission"]["completed"] = r.outcome.completed;
  j["mission"]["time_s"] = r.outcome.completed ? r.outcome.completion_time_s : r.report.t_end_s;
  j["mission"]["stop_reason"] = r.outcome.stop_reason;
  j["fault"]["onset_s"] = r.fault_onset_s ? nlohmann::json(*r.fault_onset_s) : nlohmann::json();
  j["fault"]["types"] = nlohmann::json::array();
  for (const FaultSpec& f : c.faults) j["fault"]["types"].push_back(ToString(f.type));
  if (r.monitored) {
    // Every channel ("heading", "wheel_speed.front-left", …), every family of several channels
    // ("wheel_speed": any of its wheels) and "any" (the monitor as a whole).
    auto put = [&](const std::string& key, const ResidualDetection& d) {
      j["detection"][key]["adaptive"] = DetectionJson(d.adaptive);
      j["detection"][key]["static"] = DetectionJson(d.fixed);
    };
    for (int ch = 0; ch < c.monitor.ChannelsUsed(); ++ch) put(ChannelName(ch), r.detection.channel[ch]);
    for (ResidualFamily f : kResidualFamilies)
      if (ChannelCount(f) > 1 && c.monitor.actuator_residuals) put(ToString(f), r.detection.of(f));
    put("any", r.detection.any);
    // isolation: the final decision's fault, wheel, side, time_s (as the targets score it),
    // "first" the first decision, "decisions" every decision in time order
    // (core/monitor/fault_isolation.h).
    auto decision = [](const IsolationDecision& d) {
      nlohmann::json o;
      o["fault"] = d.fault;
      o["wheel"] = d.wheel >= 0 ? nlohmann::json(WheelName(d.wheel)) : nlohmann::json();
      o["side"] = d.side >= 0 ? nlohmann::json(SideName(d.side)) : nlohmann::json();
      o["time_s"] = JsonNumber(d.time_s);
      o["decided_s"] = JsonNumber(d.decided_s);
      o["row"] = d.row;
      o["strength"] = d.strength;
      o["evidence"] = d.evidence;
      return o;
    };
    const IsolationResult& iso = r.isolation;
    j["isolation"] = decision(iso.Final());
    j["isolation"]["first"] = decision(iso.First());
    j["isolation"]["revisions"] = iso.Revisions();
    j["isolation"]["decisions"] = nlohmann::json::array();
    for (const IsolationDecision& d : iso.decisions) j["isolation"]["decisions"].push_back(decision(d));
    j["health"]["min"] = r.health_min;
    j["health"]["min_time_s"] = r.health_min_time_s;
    j["health"]["min_after_onset"] = JsonNumber(r.health_min_after_onset);
    j["health"]["min_after_onset_time_s"] = JsonNumber(r.health_min_after_onset_time_s);
  }
  const IntegratorStats& s = r.report.stats;
  j["solver"]["steps"] = s.steps;
  j["solver"]["rhs_evals"] = s.rhs_evals;
  j["solver"]["rhs_evals_jacobian"] = s.rhs_evals_jacobian;
  j["solver"]["jac_evals"] = s.jac_evals;
  j["solver"]["linear_setups"] = s.linear_setups;
  j["solver"]["error_test_failures"] = s.error_test_failures;
  j["solver"]["nonlinear_conv_failures"] = s.nonlinear_conv_failures;
  j["solver"]["restarts"] = s.restarts;
  j["solver"]["continuations"] = s.continuations;
  j["solver"]["samples"] = r.report.samples;
  j["solver"]["wall_s"] = r.report.wall_s;
  j["solver"]["simulated_s"] = r.report.t_end_s;
  j["solver"]["real_time_factor"] = r.report.wall_s > 0 ? r.report.t_end_s / r.report.wall_s : 0.0;
  j["terrain"] = r.terrain_description;
  j["config"] = YamlToJson(WriteRunConfig(c));
  j["provenance"] = provenance.ToJson();
  return j;
}

void WriteRunOutputs(const RunResult& r, const RunConfig& c, const Provenance& provenance,
                     const std::string& dir) {
  WriteFileAtomically(dir + "/timeseries.csv", r.series.ToCsv());
  WriteFileAtomically(dir + "/summary.json", SummaryJson(r, c, provenance).dump(2) + "\n");
}

void PrepareOutputDirectory(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      throw std::invalid_argument("--out " + dir + ": exists and is not a directory");
    if (DirectoryHoldsOutputs(dir) && !force)
      throw OutputRefusedError("--out " + dir +
                               ": directory exists and is not empty (use --force to overwrite)");
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw std::invalid_argument("--out " + dir + ": cannot create directory: " + ec.message());
  }
  if (::access(dir.c_str(), W_OK) != 0)
    throw std::invalid_argument("--out " + dir + ": directory is not writable");
}

}  // namespace roverhm
