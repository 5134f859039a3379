#include "studies/detectability/detectability_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/config/number_text.h"
#include "core/guidance/angles.h"
#include "studies/detectability/bisection.h"

namespace roverhm {

namespace {

// Extra samples simulated after the longest window, so that an alarm at exactly onset + w is
// inside the series.
constexpr int kTailSamples = 5;

void CheckList(YamlMap& root, const std::string& key, const std::vector<double>& v, double min,
               bool min_exclusive, const std::string& what) {
  if (v.empty()) root.Fail(key, "expected a non-empty list of " + what);
  std::set<double> seen;
  for (double x : v) {
    if (!std::isfinite(x) || (min_exclusive ? !(x > min) : !(x >= min)))
      root.Fail(key, "value " + RoundTripText(x) + " is invalid (each must be " + (min_exclusive ? "> " : ">= ") +
                         RoundTripText(min) + ")");
    if (!seen.insert(x).second) root.Fail(key, "value " + RoundTripText(x) + " is listed twice");
  }
}

std::vector<double> RequiredList(YamlMap& root, const std::string& key, double min, bool min_exclusive,
                                 const std::string& what) {
  if (!root.Has(key)) root.Fail(key, "a detectability study needs " + key + " (a list of " + what + ")");
  std::vector<double> v;
  root.Read(key, v);
  CheckList(root, key, v, min, min_exclusive, what);
  return v;
}

FaultSweep ReadFault(const YAML::Node& n, const YamlMap& root, int i) {
  const std::string path = "faults[" + std::to_string(i) + "]";
  if (!n.IsMap())
    throw ConfigError(root.Where(n) + ": " + path + ": expected a mapping {type: ..., bracket: [lo, hi]}");
  YamlMap m(n, root.file(), path);
  FaultSweep f;
  std::string type;
  if (!m.Has("type")) m.Fail("type", "each fault needs a type");
  m.Read("type", type);
  try {
    f.type = ParseFaultType(type, path + ".type");
  } catch (const std::invalid_argument& e) {
    m.Fail("type", e.what());
  }
  if (f.type == FaultType::kNone) m.Fail("type", "'none' is not a fault to detect (the fault-free runs are part of every study)");
  f.has_magnitude = f.type != FaultType::kMotorFailure;
  if (f.has_magnitude) {
    if (!m.Has("bracket"))
      m.Fail("bracket", type + " needs a magnitude bracket [lo, hi] in " + (f.Unit().empty() ? "fraction" : f.Unit()));
    std::vector<double> b;
    m.Read("bracket", b);
    if (b.size() != 2) m.Fail("bracket", "expected [lo, hi]");
    f.lo = b[0];
    f.hi = b[1];
    if (!(std::isfinite(f.lo) && f.lo > 0))
      m.Fail("bracket", "lower end " + RoundTripText(f.lo) + " is invalid (must be > 0: the bisection is log-spaced)");
    if (!(std::isfinite(f.hi) && f.hi > f.lo))
      m.Fail("bracket", "upper end " + RoundTripText(f.hi) + " is invalid (must be > the lower end)");
    if (f.type == FaultType::kMotorDegradation && !(f.hi < 1))
      m.Fail("bracket", "motor-degradation is the fraction of torque lost: the upper end must be < 1");
  } else if (m.Has("bracket")) {
    m.Fail("bracket", "motor-failure has no magnitude: its detection probability is reported, give no bracket");
  }
  if (m.Has("wheel")) {
    if (!IsWheelFault(f.type)) m.Fail("wheel", type + " is not a wheel fault");
    std::string wheel;
    m.Read("wheel", wheel);
    try {
      f.wheel = ParseWheel(wheel);
    } catch (const std::invalid_argument& e) {
      m.Fail("wheel", e.what());
    }
  }
  m.Finish();
  return f;
}

std::string Hex(double x) {
  std::ostringstream os;
  os << std::hexfloat << x;
  return os.str();
}

}  // namespace

std::string FaultSweep::Name() const { return ToString(type); }

std::string FaultSweep::Unit() const {
  if (type == FaultType::kGyroOffset) return "deg";
  if (type == FaultType::kGyroDrift) return "deg/s";
  return "";
}

FaultSpec FaultSweep::MakeFault(double magnitude, double onset_s) const {
  FaultSpec f;
  f.type = type;
  f.onset_s = onset_s;
  f.wheel = wheel;
  f.magnitude = (type == FaultType::kGyroOffset || type == FaultType::kGyroDrift) ? DegToRad(magnitude)
                                                                                    : magnitude;
  if (!has_magnitude) f.magnitude = 0;
  return f;
}

std::string Setting::Name() const {
  std::ostringstream os;
  os << ToString(mission) << ", onset " << RoundTripText(onset_s) << " s, roughness "
     << RoundTripText(roughness_m) << " m";
  return os.str();
}

double DetectabilitySpec::MaxWindow() const {
  return *std::max_element(windows_s.begin(), windows_s.end());
}

std::string DetectabilitySpec::Fingerprint() const {
  std::ostringstream os;
  // What decides a run's record: the nuisance study (configs with their durations, vary, seed),
  // the settings and the faults with their brackets (a node's magnitude). Not `runs`,
  // `probability`, `windows_s` or `bisection_steps`: they change which records the search
  // reads, never a record, so a --quick store can be resumed at full size.
  os << "detectability\nnuisance " << nuisance.Fingerprint() << "\nsettings";
  for (const Setting& s : settings)
    os << " (" << Hex(s.onset_s) << "," << ToString(s.mission) << "," << Hex(s.roughness_m) << ")";
  for (const FaultSweep& f : faults)
    os << "\nfault " << f.Name() << " " << Hex(f.lo) << " " << Hex(f.hi) << " " << WheelName(f.wheel);
  return FingerprintHash(os.str());
}

DetectabilitySpec ParseDetectabilitySpec(const std::string& yaml_text, const std::string& source_name,
                                         const std::string& base_dir) {
  YamlMap root = YamlMap::LoadString(yaml_text, source_name);
  DetectabilitySpec spec;
  spec.source = source_name;
  root.Read("seed", spec.seed);
  root.Read("runs", spec.runs, 1, 999);
  root.Read("quick_runs", spec.quick_runs, 1, 999);
  root.Read("probability", spec.probability, 0.0, 1.0, /*min_exclusive=*/true);
  root.Read("bisection_steps", spec.bisection_steps, 1, kMaxBisectionSteps);
  root.Read("quick_bisection_steps", spec.quick_bisection_steps, 1, kMaxBisectionSteps);
  StudyLayers layers = ReadStudyLayers(root, base_dir);
  if (!layers.config.faults.empty())
    throw ConfigError(root.WhereKey("config.faults") +
                      ": config.faults: the study sets the fault of every run; list fault types under `faults`");
  for (const auto& [key, d] : layers.vary) {
    std::string what;
    if (key == "mission.kind") what = "the mission (`missions`)";
    if (key == "mission.duration_s") what = "the duration (onset + windows)";
    if (key == "terrain.synthetic.fbm_rms_m") what = "the terrain roughness (`roughness_m`)";
    if (key.rfind("faults[", 0) == 0) what = "the fault (`faults`, `onsets_s`)";
    if (!what.empty())
      throw ConfigError(d.where + ": vary." + key + ": the study sets " + what + " of every cell; it cannot vary");
  }
  spec.windows_s = RequiredList(root, "windows_s", 0.0, true, "detection windows in seconds");
  spec.onsets_s = RequiredList(root, "onsets_s", 0.0, true, "fault onset times in seconds");
  spec.roughness_m = RequiredList(root, "roughness_m", 0.0, false, "terrain roughness values (fbm_rms_m) in metres");
  if (layers.config.terrain.source != "synthetic")
    root.Fail("roughness_m", "roughness is terrain.synthetic.fbm_rms_m: the study needs the synthetic terrain "
                             "(terrain.source is '" + layers.config.terrain.source + "')");
  if (!root.Has("missions")) root.Fail("missions", "a detectability study needs missions (a list of straight, serpentine)");
  {
    const YAML::Node n = root.Raw("missions");
    if (!n.IsSequence() || n.size() == 0) root.Fail("missions", "expected a non-empty list of straight, serpentine");
    for (const YAML::Node& e : n) {
      MissionKind k = MissionKind::kStraight;
      try {
        k = ParseMissionKind(e.IsScalar() ? e.Scalar() : std::string("?"), "missions");
      } catch (const std::invalid_argument& ex) {
        throw ConfigError(root.Where(e) + ": missions: " + ex.what());
      }
      if (k == MissionKind::kWaypoints)
        throw ConfigError(root.Where(e) + ": missions: 'waypoints' is not a study mission (allowed: straight, serpentine)");
      if (std::find(spec.missions.begin(), spec.missions.end(), k) != spec.missions.end())
        throw ConfigError(root.Where(e) + ": missions: '" + e.Scalar() + "' is listed twice");
      spec.missions.push_back(k);
    }
  }
  if (!root.Has("faults")) root.Fail("faults", "a detectability study needs a list of faults");
  {
    const YAML::Node n = root.Raw("faults");
    if (!n.IsSequence() || n.size() == 0) root.Fail("faults", "expected a non-empty list of {type: ..., bracket: [lo, hi]}");
    int i = 0;
    for (const YAML::Node& e : n) {
      FaultSweep f = ReadFault(e, root, i);
      for (const FaultSweep& g : spec.faults)
        if (g.type == f.type)
          throw ConfigError(root.Where(e) + ": faults[" + std::to_string(i) + "].type: " + f.Name() +
                            " is listed twice");
      spec.faults.push_back(f);
      ++i;
    }
  }
  root.Finish();
  // The grid the lists span, bounded before a setting is made (each holds a nuisance group of
  // `runs` runs and a bisection per fault and window).
  {
    const double settings = static_cast<double>(spec.onsets_s.size()) * static_cast<double>(spec.missions.size()) *
                            static_cast<double>(spec.roughness_m.size());
    const double cells = settings * static_cast<double>(spec.faults.size()) * static_cast<double>(spec.windows_s.size());
    if (settings > static_cast<double>(kMaxDetectabilitySettings) || cells > static_cast<double>(kMaxDetectabilityCells)) {
      std::ostringstream os;
      os << ": onsets_s (" << spec.onsets_s.size() << ") x missions (" << spec.missions.size() << ") x roughness_m ("
         << spec.roughness_m.size() << ") = " << settings << " settings, x faults (" << spec.faults.size()
         << ") x windows_s (" << spec.windows_s.size() << ") = " << cells << " cells: more than the limit of "
         << kMaxDetectabilitySettings << " settings and " << kMaxDetectabilityCells << " cells";
      throw ConfigError(root.WhereKey("onsets_s") + os.str());
    }
  }

  // Settings and the nuisance study (one fault-free group per setting).
  spec.nuisance.source = source_name;
  spec.nuisance.seed = spec.seed;
  spec.nuisance.quick_runs = spec.quick_runs;
  spec.nuisance.base_path = layers.base_path;
  spec.nuisance.roc_scales = {};
  const double tail_s = spec.MaxWindow() + kTailSamples * layers.config.sample_period_s;
  for (double onset : spec.onsets_s)
    for (MissionKind kind : spec.missions)
      for (double rough : spec.roughness_m) {
        Setting s{onset, kind, rough};
        StudyGroup g;
        g.name = "setting-" + std::to_string(spec.settings.size());
        g.runs = spec.runs;
        g.config = layers.config;
        g.config.mission = MakeMission(kind);
        g.config.mission.duration_s = onset + tail_s;
        g.config.terrain.synthetic.fbm_rms_m = rough;
        g.vary = layers.vary;
        try {
          RunConfig probe = g.config;
          probe.faults = {spec.faults.front().MakeFault(spec.faults.front().has_magnitude ? spec.faults.front().lo : 0, onset)};
          probe.Validate();
        } catch (const std::invalid_argument& e) {
          throw ConfigError(root.WhereKey("onsets_s") + ": setting " + s.Name() + ": " + e.what());
        }
        spec.settings.push_back(s);
        spec.nuisance.groups.push_back(std::move(g));
      }
  return spec;
}

DetectabilitySpec LoadDetectabilitySpec(const std::string& path) {
  const std::filesystem::path p(path);
  return ParseDetectabilitySpec(ReadConfigFileText(path), path,
                                p.has_parent_path() ? p.parent_path().string() : ".");
}

void ResizeDetectabilityStudy(DetectabilitySpec& spec, long runs, bool quick) {
  if (runs < 0) throw std::invalid_argument("--runs must be >= 1");
  if (runs > 0) spec.runs = runs;
  if (quick) {
    spec.runs = std::min(spec.runs, spec.quick_runs);
    spec.bisection_steps = std::min(spec.bisection_steps, spec.quick_bisection_steps);
  }
  for (StudyGroup& g : spec.nuisance.groups) g.runs = spec.runs;
}

}  // namespace roverhm
