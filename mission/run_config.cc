#include "mission/run_config.h"

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/config/number_text.h"
#include "core/config/validation.h"
#include "core/guidance/angles.h"
#include "core/monitor/monitor_yaml.h"

namespace roverhm {

IntegratorOptions RunConfig::DefaultMissionIntegratorOptions() {
  IntegratorOptions o;
  o.method = IntegrationMethod::kCvodeBdf;
  // Chosen by detection (`roverhm bench --tolerance`, results/bench/tolerance.csv): the loosest
  // rtol whose first alarms match rtol 1e-8 in ≥ 99.5 % of an ensemble of every fault type on
  // both missions, with an H error ≤ 1e-3. The differenced vital signals amplify a position
  // error by 1/T_s, so H is the binding criterion; rtol 1e-6 costs ≈ 7 % more steps than 1e-4,
  // because most steps are the restart after each sample.
  o.rtol = 1e-6;
  // Chosen by `roverhm bench` (rover missions table): on the coupled 54-state system KLU with
  // the analytic (autodiff) Jacobian is the fastest configuration — the block-diagonal Newton
  // matrix factorises sparsely, where SUNDIALS' dense LU spends most of the step.
  o.linear_solver = LinearSolverKind::kSparseKlu;
  o.jacobian = JacobianKind::kAuto;
  return o;
}

void ObserverMismatch::Validate() const {
  for (auto [f, v] : {std::pair<const char*, double>{"mass_scale", mass_scale},
                      {"motor_resistance_scale", motor_resistance_scale},
                      {"motor_torque_scale", motor_torque_scale},
                      {"friction_scale", friction_scale}})
    if (!(v > 0) || !std::isfinite(v)) ThrowInvalidField("observer.mismatch", f, v, "finite > 0");
}

bool ObserverMismatch::IsExact() const {
  return mass_scale == 1 && motor_resistance_scale == 1 && motor_torque_scale == 1 &&
         friction_scale == 1;
}

void RunConfig::ValidateFields() const {
  mission.Validate();
  terrain.synthetic.Validate();
  terrain.dtm.Validate();
  rover.Validate();
  mismatch.Validate();
  sensors.Validate();
  if (!(sample_period_s > 0) || !std::isfinite(sample_period_s))
    ThrowInvalidField("sensors", "sample_period_s", sample_period_s, "finite > 0");
  for (size_t i = 0; i < faults.size(); ++i)
    if (const auto p = faults[i].Check("faults[" + std::to_string(i) + "]"))
      throw std::invalid_argument(p->message);
  navigation.Validate();
  guidance.Validate();
  control.Validate();
  monitor.Validate();
  if (!(atol_scale > 0) || !std::isfinite(atol_scale))
    ThrowInvalidField("integrator", "atol_scale", atol_scale, "finite > 0");
  integrator.Validate(1);
  restart.Validate();
}

void RunConfig::Validate() const {
  ValidateFields();
  // Refused before anything is allocated: the time series holds one row per sample.
  const double samples = mission.duration_s / sample_period_s;
  if (samples > kMaxSampleCount) {
    std::ostringstream os;
    os << "sensors.sample_period_s = " << sample_period_s << " gives " << samples
       << " samples over mission.duration_s = " << mission.duration_s << " (limit "
       << kMaxSampleCount << " samples per run)";
    throw std::invalid_argument(os.str());
  }
  // A fault that starts when the mission is over can never be detected: it would be scored as
  // a missed detection of a fault that did not happen.
  for (size_t i = 0; i < faults.size(); ++i)
    if (faults[i].type != FaultType::kNone && faults[i].onset_s >= mission.duration_s) {
      std::ostringstream os;
      os << "faults[" << i << "].onset_s = " << faults[i].onset_s
         << " is at or after the end of the mission (mission.duration_s = " << mission.duration_s
         << "): the fault would never act";
      throw std::invalid_argument(os.str());
    }
}

const FaultSpec* RunConfig::FirstFault() const {
  const FaultSpec* first = nullptr;
  for (const FaultSpec& f : faults)
    if (f.type != FaultType::kNone && (!first || f.onset_s < first->onset_s)) first = &f;
  return first;
}

double RunConfig::FirstFaultOnset() const {
  const FaultSpec* f = FirstFault();
  return f ? f->onset_s : -1.0;
}

RoverParameters RoverPreset(const std::string& name) {
  RoverParameters p = DefaultRoverParameters();
  if (name == "default") return p;
  if (name == "glasgow-motor") {
    p.motor = GlasgowMotorPreset();
    return p;
  }
  throw std::invalid_argument("rover.preset: unknown preset '" + name +
                              "' (allowed: default|glasgow-motor)");
}

namespace {

// ---------------------------------------------------------------------------------------------
// The field table. Each entry is one YAML key of an object T (RunConfig, or FaultSpec for the
// items of `faults`): its dotted path, the documentation of the key list, and how it is read
// (with the range checked by YamlMap) and written (YAML text after "key:"). ReadRunConfig,
// WriteRunConfig and RunConfigKeys() all walk the same table.

template <class T>
struct Field {
  std::string path, type, unit, range, doc;
  // Reads `key` of `section` into the object (absent key: value untouched).
  std::function<void(YamlMap& section, const std::string& key, T& obj)> read;
  // YAML text after "key:" (" 1.5", or a block starting with "\n" indented from `indent`);
  // nullopt: nothing is written (absent optional value, or an input-only alias).
  std::function<std::optional<std::string>(const T& obj, int indent)> write;
  // Keys documented below this one (faults[], monitor), for the key list.
  std::function<std::vector<RunConfigKey>()> children;
};

struct Range {
  double min = -1e300, max = 1e300;
  bool min_exclusive = false;
};
constexpr Range kAny{};
constexpr Range kNonNegative{0, 1e300, false};
Range Between(double lo, double hi, bool lo_exclusive = false) { return {lo, hi, lo_exclusive}; }

std::string RangeText(const Range& r) {
  std::string s;
  if (r.min > -1e300) s = (r.min_exclusive ? "> " : ">= ") + RoundTripText(r.min);
  if (r.max < 1e300) s += (s.empty() ? "<= " : ", <= ") + RoundTripText(r.max);
  return s.empty() ? "finite" : s;
}

std::string Join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// Get is a generic lambda [](auto& obj) -> auto& { return obj.member; }, so one accessor serves
// the reader (T&) and the writer (const T&).
template <class T, class Get>
Field<T> Number(std::string path, Get get, std::string unit, Range r, std::string doc) {
  Field<T> f{std::move(path), "number", std::move(unit), RangeText(r), std::move(doc), {}, {}, {}};
  f.read = [get, r](YamlMap& m, const std::string& key, T& o) {
    m.Read(key, get(o), r.min, r.max, r.min_exclusive);
  };
  f.write = [get](const T& o, int) { return std::optional<std::string>(" " + RoundTripText(get(o))); };
  return f;
}

// A number in degrees in the file, radians in the struct.
template <class T, class Get>
Field<T> Degrees(std::string path, Get get_rad, Range r_deg, std::string doc) {
  Field<T> f{std::move(path), "number", "deg", RangeText(r_deg), std::move(doc), {}, {}, {}};
  f.read = [get_rad, r_deg](YamlMap& m, const std::string& key, T& o) {
    double deg = RadToDeg(get_rad(o));
    if (!m.Has(key)) return;
    m.Read(key, deg, r_deg.min, r_deg.max, r_deg.min_exclusive);
    get_rad(o) = DegToRad(deg);
  };
  f.write = [get_rad](const T& o, int) {
    return std::optional<std::string>(" " + RoundTripText(RadToDeg(get_rad(o))));
  };
  return f;
}

template <class T, class Get>
Field<T> Integer(std::string path, Get get, long min, long max, std::string doc) {
  Field<T> f{std::move(path), "integer", "", ">= " + std::to_string(min) + ", <= " + std::to_string(max),
             std::move(doc), {}, {}, {}};
  f.read = [get, min, max](YamlMap& m, const std::string& key, T& o) {
    long v = get(o);
    m.Read(key, v, min, max);
    get(o) = static_cast<std::remove_reference_t<decltype(get(o))>>(v);
  };
  f.write = [get](const T& o, int) { return std::optional<std::string>(" " + std::to_string(get(o))); };
  return f;
}

template <class T, class Get>
Field<T> Seed(std::string path, Get get, std::string doc) {
  Field<T> f{std::move(path), "integer", "", "0 .. 2^64-1", std::move(doc), {}, {}, {}};
  f.read = [get](YamlMap& m, const std::string& key, T& o) { m.Read(key, get(o)); };
  f.write = [get](const T& o, int) { return std::optional<std::string>(" " + std::to_string(get(o))); };
  return f;
}

template <class T, class Get>
Field<T> Flag(std::string path, Get get, std::string doc) {
  Field<T> f{std::move(path), "true|false", "", "", std::move(doc), {}, {}, {}};
  f.read = [get](YamlMap& m, const std::string& key, T& o) { m.Read(key, get(o)); };
  f.write = [get](const T& o, int) { return std::optional<std::string>(get(o) ? " true" : " false"); };
  return f;
}

// An enumeration written by ToString(value) and parsed by `parse(text, key)`.
template <class T, class Get, class Parse>
Field<T> Choice(std::string path, Get get, std::vector<std::string> allowed, Parse parse,
                std::string doc) {
  Field<T> f{path, Join(allowed, "|"), "", "", std::move(doc), {}, {}, {}};
  f.read = [get, allowed, parse, path](YamlMap& m, const std::string& key, T& o) {
    std::string s = ToString(get(o));
    m.Read(key, s, allowed);
    get(o) = parse(s, path);
  };
  f.write = [get](const T& o, int) { return std::optional<std::string>(std::string(" ") + ToString(get(o))); };
  return f;
}

template <class T>
Field<T> Custom(std::string path, std::string type, std::string unit, std::string range,
                std::string doc,
                std::function<void(YamlMap&, const std::string&, T&)> read,
                std::function<std::optional<std::string>(const T&, int)> write) {
  return Field<T>{std::move(path), std::move(type), std::move(unit), std::move(range),
                  std::move(doc), std::move(read), std::move(write), {}};
}

// Walks `table` over the mapping `root`: sections (dotted prefixes) are opened once, every key
// read in table order (so kind/preset, which reset their section, come first), and every
// section then rejects the keys it did not consume.
template <class T>
void ReadFields(const std::vector<Field<T>>& table, YamlMap& root, T& obj) {
  std::map<std::string, YamlMap> sections;
  std::vector<std::string> opened;
  std::function<YamlMap&(const std::string&)> section = [&](const std::string& prefix) -> YamlMap& {
    if (prefix.empty()) return root;
    auto it = sections.find(prefix);
    if (it != sections.end()) return it->second;
    const size_t dot = prefix.rfind('.');
    YamlMap& parent = section(dot == std::string::npos ? "" : prefix.substr(0, dot));
    opened.push_back(prefix);
    return sections.emplace(prefix, parent.Child(dot == std::string::npos ? prefix : prefix.substr(dot + 1)))
        .first->second;
  };
  for (const Field<T>& f : table) {
    const size_t dot = f.path.rfind('.');
    YamlMap& m = section(dot == std::string::npos ? "" : f.path.substr(0, dot));
    f.read(m, dot == std::string::npos ? f.path : f.path.substr(dot + 1), obj);
  }
  for (auto it = opened.rbegin(); it != opened.rend(); ++it) sections.at(*it).Finish();
  root.Finish();
}

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  return parts;
}

// Writes `table` as nested YAML: sections in block style, except those in `flow` (and
// everything inside them), which go on one line as {key: value, ...}.
template <class T>
std::string WriteFields(const std::vector<Field<T>>& table, const T& obj,
                        const std::set<std::string>& flow, int base_indent) {
  std::ostringstream y;
  std::vector<std::string> open;    // components of the open sections
  std::vector<bool> first_in_flow;  // per open section inside a flow: nothing written yet
  int flow_depth = -1;              // index in `open` of the outermost flow section, -1: none
  auto indent = [&](size_t depth) { return std::string(base_indent + 2 * depth, ' '); };
  auto close_to = [&](size_t depth) {
    while (open.size() > depth) {
      if (flow_depth >= 0 && static_cast<int>(open.size()) > flow_depth) y << "}";
      if (flow_depth >= 0 && static_cast<int>(open.size()) == flow_depth + 1) {
        y << "\n";
        flow_depth = -1;
      }
      open.pop_back();
      first_in_flow.pop_back();
    }
  };
  auto key_prefix = [&](const std::string& name) {
    if (flow_depth >= 0) {
      y << (first_in_flow.back() ? "" : ", ") << name << ":";
      first_in_flow.back() = false;
    } else {
      y << indent(open.size()) << name << ":";
    }
  };
  for (const Field<T>& f : table) {
    const std::optional<std::string> text = f.write(obj, base_indent + 2 * (Split(f.path).size() - 1));
    if (!text) continue;
    std::vector<std::string> parts = Split(f.path);
    const std::string key = parts.back();
    parts.pop_back();
    size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) ++common;
    close_to(common);
    for (size_t i = common; i < parts.size(); ++i) {
      std::string prefix;
      for (size_t j = 0; j <= i; ++j) prefix += (j ? "." : "") + parts[j];
      key_prefix(parts[i]);
      if (flow_depth < 0 && flow.count(prefix)) flow_depth = static_cast<int>(open.size());
      y << (flow_depth >= 0 ? " {" : "\n");
      open.push_back(parts[i]);
      first_in_flow.push_back(true);
    }
    key_prefix(key);
    y << *text << (flow_depth >= 0 ? "" : "\n");
  }
  close_to(0);
  return y.str();
}

template <class T>
std::vector<RunConfigKey> KeysOf(const std::vector<Field<T>>& table, const T& defaults,
                                 const std::string& prefix) {
  std::vector<RunConfigKey> keys;
  for (const Field<T>& f : table) {
    if (f.children) {
      for (const RunConfigKey& k : f.children()) keys.push_back(k);
      continue;
    }
    const std::optional<std::string> d = f.write(defaults, 0);
    std::string value = d ? d->substr(1) : "";
    keys.push_back({prefix + f.path, f.type, f.unit, f.range, value, f.doc});
  }
  return keys;
}

// --- faults[] items ----------------------------------------------------------------------------

std::vector<std::string> WheelNames() {
  std::vector<std::string> v;
  for (int i = 0; i < kWheelCount; ++i) v.push_back(WheelName(i));
  return v;
}

const std::vector<Field<FaultSpec>>& FaultTable() {
  static const std::vector<Field<FaultSpec>> table = [] {
    std::vector<std::string> types;
    std::stringstream ss(FaultTypeList());
    for (std::string t; std::getline(ss, t, '|');) types.push_back(t);
    std::vector<Field<FaultSpec>> t;
    t.push_back(Choice<FaultSpec>("type", [](auto& f) -> auto& { return f.type; }, types,
                                  ParseFaultType, "fault kind (core/faults/fault.h)"));
    t.push_back(Number<FaultSpec>("onset_s", [](auto& f) -> auto& { return f.onset_s; }, "s",
                                  kNonNegative, "fault onset time; must be < mission.duration_s"));
    t.push_back(Custom<FaultSpec>(
        "magnitude_deg", "number", "deg", "finite",
        "gyro faults: magnitude in degrees (deg/s for gyro-drift), instead of magnitude",
        [](YamlMap& m, const std::string& key, FaultSpec& f) {
          if (!m.Has(key)) return;
          if (m.Has("magnitude")) m.Fail(key, "give magnitude or magnitude_deg, not both");
          double deg = 0;
          m.Read(key, deg);
          f.magnitude = DegToRad(deg);
        },
        [](const FaultSpec&, int) { return std::optional<std::string>(); }));
    t.push_back(Number<FaultSpec>("magnitude", [](auto& f) -> auto& { return f.magnitude; }, "SI",
                                  kAny,
                                  "rad (gyro-offset), rad/s (gyro-drift), fraction of torque lost "
                                  "in [0, 1) (motor-degradation), friction increase >= 0 (friction)"));
    t.push_back(Custom<FaultSpec>(
        "wheel", Join(WheelNames(), "|"), "", "", "wheel of a wheel fault (motor-*, friction)",
        [](YamlMap& m, const std::string& key, FaultSpec& f) {
          std::string name = WheelName(f.wheel);
          m.Read(key, name, WheelNames());
          f.wheel = ParseWheel(name);
        },
        [](const FaultSpec& f, int) { return std::optional<std::string>(std::string(" ") + WheelName(f.wheel)); }));
    return t;
  }();
  return table;
}

void ReadFaults(YamlMap& root, const std::string& key, RunConfig& c) {
  if (!root.Has(key)) return;
  const YAML::Node list = root.Raw(key);
  if (!list.IsSequence()) root.Fail(key, "expected a list of faults");
  std::vector<FaultSpec> faults;
  for (const YAML::Node& n : list) {
    YamlMap f(n, root.file(),
              (root.path().empty() ? "" : root.path() + ".") + key + "[" + std::to_string(faults.size()) + "]");
    if (!n.IsMap()) throw ConfigError(f.Where(n) + ": " + f.path() + ": each fault must be a mapping");
    FaultSpec spec;
    ReadFields(FaultTable(), f, spec);
    // Reported at the key that holds the bad value, not at the end of the item.
    if (const auto p = spec.Check(f.path())) {
      const std::string field = p->field == "magnitude" && f.Has("magnitude_deg") ? "magnitude_deg" : p->field;
      throw ConfigError(f.WhereKey(field) + ": " + p->message);
    }
    faults.push_back(spec);
  }
  c.faults = faults;
}

std::optional<std::string> WriteFaults(const RunConfig& c, int indent) {
  if (c.faults.empty()) return std::string(" []");
  std::string s;
  for (const FaultSpec& f : c.faults)
    s += "\n" + std::string(indent + 2, ' ') + "- {" +
         [&] {
           std::string items;
           for (const Field<FaultSpec>& field : FaultTable())
             if (const auto v = field.write(f, 0)) items += (items.empty() ? "" : ", ") + field.path + ":" + *v;
           return items;
         }() +
         "}";
  return s;
}

// --- monitor: keys of core/monitor/monitor_yaml.h ------------------------------------------------

void FlattenYaml(const YAML::Node& n, const std::string& prefix, std::vector<RunConfigKey>& out) {
  for (const auto& kv : n) {
    const std::string path = prefix + "." + kv.first.Scalar();
    if (kv.second.IsMap()) {
      FlattenYaml(kv.second, path, out);
      continue;
    }
    const std::string v = kv.second.Scalar();
    std::string type = "text";
    if (v == "true" || v == "false") type = "true|false";
    else if (!v.empty() && v.find_first_not_of("0123456789.eE+-") == std::string::npos) type = "number";
    out.push_back({path, type, "", "", v, "see core/monitor/monitor_yaml.h"});
  }
}

std::vector<RunConfigKey> MonitorKeys() {
  std::vector<RunConfigKey> keys;
  FlattenYaml(YAML::Load(WriteHealthMonitorParams(HealthMonitorParams{})), "monitor", keys);
  return keys;
}

// --- the RunConfig table ---------------------------------------------------------------------

// Sections written on one line.
const std::set<std::string>& FlowSections() {
  static const std::set<std::string> s = {"mission.start", "terrain.synthetic", "terrain.dtm",
                                          "rover.motor",   "observer.mismatch", "guidance",
                                          "control.heading", "control.speed"};
  return s;
}

template <class Get>
void AddPid(std::vector<Field<RunConfig>>& t, const std::string& prefix, Get pid, const std::string& what) {
  t.push_back(Number<RunConfig>(prefix + ".kp", [pid](auto& c) -> auto& { return pid(c).kp; }, "", kNonNegative,
                                what + " PID proportional gain"));
  t.push_back(Number<RunConfig>(prefix + ".ki", [pid](auto& c) -> auto& { return pid(c).ki; }, "", kNonNegative,
                                what + " PID integral gain"));
  t.push_back(Number<RunConfig>(prefix + ".kd", [pid](auto& c) -> auto& { return pid(c).kd; }, "", kNonNegative,
                                what + " PID derivative gain"));
  t.push_back(Number<RunConfig>(prefix + ".derivative_filter_s",
                                [pid](auto& c) -> auto& { return pid(c).derivative_filter_s; }, "s",
                                kNonNegative, what + " PID derivative filter time constant"));
}

const std::vector<Field<RunConfig>>& RunConfigTable() {
  static const std::vector<Field<RunConfig>> table = [] {
    using C = RunConfig;
    std::vector<Field<C>> t;
    t.push_back(Seed<C>("seed", [](auto& c) -> auto& { return c.seed; },
                        "noise seed (Monte Carlo: the study seed)"));
    t.push_back(Seed<C>("run_index", [](auto& c) -> auto& { return c.run_index; },
                        "Monte Carlo run index (noise streams derive from seed and index)"));
    // mission
    t.push_back(Custom<C>(
        "mission.kind", "straight|serpentine|waypoints", "", "",
        "mission; a change of kind resets start, waypoints and duration to the kind's defaults",
        [](YamlMap& m, const std::string& key, C& c) {
          std::string kind = ToString(c.mission.kind);
          m.Read(key, kind, {"straight", "serpentine", "waypoints"});
          const MissionKind k = ParseMissionKind(kind, "mission.kind");
          if (k == c.mission.kind) return;
          if (k == MissionKind::kWaypoints) {
            if (!m.Has("waypoints")) m.Fail(key, "mission kind 'waypoints' needs a waypoints list");
            c.mission.kind = k;
          } else {
            c.mission = MakeMission(k);
          }
        },
        [](const C& c, int) { return std::optional<std::string>(std::string(" ") + ToString(c.mission.kind)); }));
    t.push_back(Number<C>("mission.duration_s", [](auto& c) -> auto& { return c.mission.duration_s; }, "s",
                          Between(0, 1e7, true), "simulated time limit"));
    t.push_back(Flag<C>("mission.stop_when_complete", [](auto& c) -> auto& { return c.stop_when_complete; },
                        "end the run when the last waypoint is reached"));
    t.push_back(Number<C>("mission.start.x_m", [](auto& c) -> auto& { return c.mission.start.x_m; }, "m", kAny,
                          "start position, north"));
    t.push_back(Number<C>("mission.start.y_m", [](auto& c) -> auto& { return c.mission.start.y_m; }, "m", kAny,
                          "start position, east"));
    t.push_back(Degrees<C>("mission.start.heading_deg", [](auto& c) -> auto& { return c.mission.start_heading_rad; },
                           Between(-360, 360), "start heading"));
    t.push_back(Custom<C>(
        "mission.waypoints", "[[x_m, y_m], ...]", "m", "non-empty", "waypoints in order (x north, y east)",
        [](YamlMap& m, const std::string& key, C& c) {
          if (!m.Has(key)) return;
          const YAML::Node w = m.Raw(key);
          if (!w.IsSequence() || w.size() == 0) m.Fail(key, "expected a non-empty list of [x_m, y_m]");
          std::vector<Waypoint> points;
          for (const YAML::Node& p : w) {
            if (!p.IsSequence() || p.size() != 2)
              throw ConfigError(m.Where(p) + ": mission.waypoints: each waypoint is [x_m, y_m]");
            try {
              points.push_back({p[0].as<double>(), p[1].as<double>()});
            } catch (const YAML::Exception&) {
              throw ConfigError(m.Where(p) + ": mission.waypoints: coordinates must be numbers");
            }
          }
          c.mission.waypoints = points;
        },
        [](const C& c, int) {
          std::string s = " [";
          for (size_t i = 0; i < c.mission.waypoints.size(); ++i)
            s += (i ? ", [" : "[") + RoundTripText(c.mission.waypoints[i].x_m) + ", " +
                 RoundTripText(c.mission.waypoints[i].y_m) + "]";
          return std::optional<std::string>(s + "]");
        }));
    // terrain
    t.push_back(Custom<C>(
        "terrain.source", "text", "", "synthetic or a path", "synthetic (embedded generator) or a DTM path (PDS3 .IMG, GeoTIFF)",
        [](YamlMap& m, const std::string& key, C& c) { m.Read(key, c.terrain.source); },
        [](const C& c, int) { return std::optional<std::string>(" \"" + c.terrain.source + "\""); }));
    t.push_back(Seed<C>("terrain.synthetic.seed", [](auto& c) -> auto& { return c.terrain.synthetic.seed; },
                        "synthetic terrain seed"));
    t.push_back(Number<C>("terrain.synthetic.size_x_m", [](auto& c) -> auto& { return c.terrain.synthetic.size_x_m; },
                          "m", Between(0, 1e5, true), "terrain extent north"));
    t.push_back(Number<C>("terrain.synthetic.size_y_m", [](auto& c) -> auto& { return c.terrain.synthetic.size_y_m; },
                          "m", Between(0, 1e5, true), "terrain extent east"));
    t.push_back(Number<C>("terrain.synthetic.spacing_m", [](auto& c) -> auto& { return c.terrain.synthetic.spacing_m; },
                          "m", Between(0, 100, true), "height-post spacing"));
    t.push_back(Number<C>("terrain.synthetic.fbm_rms_m", [](auto& c) -> auto& { return c.terrain.synthetic.fbm_rms_m; },
                          "m", Between(0, 100), "RMS height of the fractal (fBm) roughness"));
    t.push_back(Integer<C>("terrain.synthetic.crater_count", [](auto& c) -> auto& { return c.terrain.synthetic.crater_count; },
                           0, 100000, "number of craters"));
    t.push_back(Integer<C>("terrain.synthetic.rock_count", [](auto& c) -> auto& { return c.terrain.synthetic.rock_count; },
                           0, 1000000, "number of rocks"));
    t.push_back(Integer<C>("terrain.dtm.band", [](auto& c) -> auto& { return c.terrain.dtm.band; }, 1, 1000,
                           "raster band of the DTM (1-based)"));
    t.push_back(Choice<C>("terrain.dtm.no_data_fill", [](auto& c) -> auto& { return c.terrain.dtm.height_field.fill; },
                          {"none", "nearest", "laplace"}, ParseNoDataFill, "how no-data posts of the DTM are filled"));
    t.push_back(Custom<C>(
        "terrain.dtm.crop_m", "[x_min, x_max, y_min, y_max]", "m", "", "region of the DTM to load (absent: all)",
        [](YamlMap& m, const std::string& key, C& c) {
          if (!m.Has(key)) return;
          std::vector<double> v;
          m.Read(key, v);
          if (v.size() != 4) m.Fail(key, "expected [x_min, x_max, y_min, y_max] in metres");
          TerrainBounds b;
          b.x_min_m = v[0];
          b.x_max_m = v[1];
          b.y_min_m = v[2];
          b.y_max_m = v[3];
          c.terrain.dtm.crop_m = b;
        },
        [](const C& c, int) -> std::optional<std::string> {
          if (!c.terrain.dtm.crop_m) return std::nullopt;
          const TerrainBounds& b = *c.terrain.dtm.crop_m;
          return " [" + RoundTripText(b.x_min_m) + ", " + RoundTripText(b.x_max_m) + ", " +
                 RoundTripText(b.y_min_m) + ", " + RoundTripText(b.y_max_m) + "]";
        }));
    // rover
    t.push_back(Custom<C>(
        "rover.preset", "default|glasgow-motor", "", "",
        "parameter set; resets the rover, guidance and control defaults before the keys below",
        [](YamlMap& m, const std::string& key, C& c) {
          if (!m.Has(key)) return;
          m.Read(key, c.rover_preset, {"default", "glasgow-motor"});
          c.rover = RoverPreset(c.rover_preset);
          c.guidance = DefaultGuidanceParams(c.rover);
          c.control = DefaultControllerParams(c.rover);
        },
        [](const C& c, int) { return std::optional<std::string>(" " + c.rover_preset); }));
    t.push_back(Number<C>("rover.mass_kg", [](auto& c) -> auto& { return c.rover.body.mass_kg; }, "kg",
                          Between(0, 1e5, true), "body mass"));
    t.push_back(Number<C>("rover.gravity_m_s2", [](auto& c) -> auto& { return c.rover.gravity_m_s2; }, "m/s^2",
                          Between(0, 100, true), "gravitational acceleration"));
    t.push_back(Number<C>("rover.wheel_radius_m", [](auto& c) -> auto& { return c.rover.geometry.wheel_radius_m; },
                          "m", Between(0, 10, true), "wheel radius"));
    t.push_back(Number<C>("rover.peak_friction_coefficient",
                          [](auto& c) -> auto& { return c.rover.traction.peak_friction_coefficient; }, "",
                          Between(0, 10, true), "peak wheel-soil friction coefficient"));
    t.push_back(Number<C>("rover.motor.resistance_ohm", [](auto& c) -> auto& { return c.rover.motor.resistance_ohm; },
                          "ohm", Between(0, 1e4, true), "armature resistance R"));
    t.push_back(Number<C>("rover.motor.inductance_H", [](auto& c) -> auto& { return c.rover.motor.inductance_H; },
                          "H", Between(0, 100, true), "armature inductance L"));
    t.push_back(Number<C>("rover.motor.torque_constant_Nm_per_A",
                          [](auto& c) -> auto& { return c.rover.motor.torque_constant_Nm_per_A; }, "N m/A",
                          Between(0, 1e3, true), "torque constant Kt"));
    t.push_back(Number<C>("rover.motor.back_emf_constant_Vs_per_rad",
                          [](auto& c) -> auto& { return c.rover.motor.back_emf_constant_Vs_per_rad; }, "V s/rad",
                          Between(0, 1e3, true), "back-EMF constant Ke"));
    t.push_back(Number<C>("rover.motor.viscous_friction_Nms_per_rad",
                          [](auto& c) -> auto& { return c.rover.motor.viscous_friction_Nms_per_rad; }, "N m s/rad",
                          Between(0, 1e3), "viscous friction b of the wheel drive"));
    // observer
    t.push_back(Choice<C>("observer.mode", [](auto& c) -> auto& { return c.observer; },
                          {"closed_loop", "open_loop", "none"}, ParseObserverMode,
                          "observer driven by the measurements, by the commands only, or none (no monitor)"));
    t.push_back(Flag<C>("observer.follow_waypoints", [](auto& c) -> auto& { return c.observer_follows_waypoints; },
                        "closed-loop observer steers to the real rover's active waypoint and switches when it does "
                        "(false: it collects waypoints on its own position, the paper's independent observer)"));
    t.push_back(Number<C>("observer.mismatch.mass_scale", [](auto& c) -> auto& { return c.mismatch.mass_scale; }, "",
                          Between(0, 100, true), "observer model mass / plant mass (1 = exact)"));
    t.push_back(Number<C>("observer.mismatch.motor_resistance_scale",
                          [](auto& c) -> auto& { return c.mismatch.motor_resistance_scale; }, "",
                          Between(0, 100, true), "observer motor R / plant R"));
    t.push_back(Number<C>("observer.mismatch.motor_torque_scale",
                          [](auto& c) -> auto& { return c.mismatch.motor_torque_scale; }, "", Between(0, 100, true),
                          "observer Kt and Ke / plant's"));
    t.push_back(Number<C>("observer.mismatch.friction_scale", [](auto& c) -> auto& { return c.mismatch.friction_scale; },
                          "", Between(0, 100, true), "observer wheel friction and rolling resistance / plant's"));
    // sensors
    t.push_back(Number<C>("sensors.sample_period_s", [](auto& c) -> auto& { return c.sample_period_s; }, "s",
                          Between(0, 10, true),
                          "sample period T_s; duration_s / T_s at most " + RoundTripText(kMaxSampleCount)));
    t.push_back(Number<C>("sensors.heading_noise_rad", [](auto& c) -> auto& { return c.sensors.heading_noise_rad; },
                          "rad", kNonNegative, "heading noise standard deviation"));
    t.push_back(Number<C>("sensors.yaw_rate_noise_rad_s", [](auto& c) -> auto& { return c.sensors.yaw_rate_noise_rad_s; },
                          "rad/s", kNonNegative, "gyro yaw-rate noise standard deviation"));
    t.push_back(Number<C>("sensors.forward_accel_noise_m_s2",
                          [](auto& c) -> auto& { return c.sensors.forward_accel_noise_m_s2; }, "m/s^2", kNonNegative,
                          "forward acceleration noise standard deviation"));
    t.push_back(Number<C>("sensors.position_noise_m", [](auto& c) -> auto& { return c.sensors.position_noise_m; }, "m",
                          kNonNegative, "position noise standard deviation"));
    t.push_back(Number<C>("sensors.speed_noise_m_s", [](auto& c) -> auto& { return c.sensors.speed_noise_m_s; }, "m/s",
                          kNonNegative, "speed noise standard deviation"));
    t.push_back(Number<C>("sensors.wheel_speed_noise_rad_s",
                          [](auto& c) -> auto& { return c.sensors.wheel_speed_noise_rad_s; }, "rad/s", kNonNegative,
                          "wheel-speed noise standard deviation"));
    t.push_back(Number<C>("sensors.motor_current_noise_A",
                          [](auto& c) -> auto& { return c.sensors.motor_current_noise_A; }, "A", kNonNegative,
                          "motor-current sensor noise standard deviation (one sensor per motor)"));
    t.push_back(Number<C>("sensors.heading_bias_rad", [](auto& c) -> auto& { return c.sensors.heading_bias_rad; }, "rad",
                          kAny, "constant heading bias"));
    t.push_back(Number<C>("sensors.yaw_rate_bias_rad_s", [](auto& c) -> auto& { return c.sensors.yaw_rate_bias_rad_s; },
                          "rad/s", kAny, "constant yaw-rate bias"));
    t.push_back(Number<C>("sensors.forward_accel_bias_m_s2",
                          [](auto& c) -> auto& { return c.sensors.forward_accel_bias_m_s2; }, "m/s^2", kAny,
                          "constant forward acceleration bias"));
    // faults
    Field<C> faults = Custom<C>("faults", "list", "", "", "injected faults", ReadFaults, WriteFaults);
    faults.children = [] {
      static const FaultSpec defaults;
      return KeysOf(FaultTable(), defaults, "faults[].");
    };
    t.push_back(faults);
    // navigation
    t.push_back(Choice<C>("navigation.mode", [](auto& c) -> auto& { return c.navigation.mode; }, {"raw", "filtered"},
                          ParseNavigationMode,
                          "controllers read the raw samples (paper) or the navigation estimate (core/navigation)"));
    t.push_back(Number<C>("navigation.heading_bandwidth_rad_s",
                          [](auto& c) -> auto& { return c.navigation.heading_bandwidth_rad_s; }, "rad/s",
                          Between(0, 1e3, true), "heading filter crossover: heading sensor below, gyro above"));
    t.push_back(Number<C>("navigation.speed_bandwidth_rad_s",
                          [](auto& c) -> auto& { return c.navigation.speed_bandwidth_rad_s; }, "rad/s",
                          Between(0, 1e3, true), "speed filter crossover: wheel odometry below, accelerometer above"));
    // guidance
    t.push_back(Choice<C>("guidance.mode", [](auto& c) -> auto& { return c.guidance.mode; }, {"direct", "lookahead"},
                          ParseLosMode, "line-of-sight to the waypoint, or to a lookahead point on the path"));
    t.push_back(Number<C>("guidance.acceptance_radius_m", [](auto& c) -> auto& { return c.guidance.acceptance_radius_m; },
                          "m", Between(0, 1e3, true), "distance at which a waypoint counts as reached"));
    t.push_back(Number<C>("guidance.lookahead_m", [](auto& c) -> auto& { return c.guidance.lookahead_m; }, "m",
                          Between(0, 1e3, true), "lookahead distance (mode lookahead)"));
    t.push_back(Number<C>("guidance.cruise_speed_m_s", [](auto& c) -> auto& { return c.guidance.cruise_speed_m_s; },
                          "m/s", Between(0, 100, true), "commanded speed"));
    // control
    AddPid(t, "control.heading", [](auto& c) -> auto& { return c.control.heading; }, "heading");
    AddPid(t, "control.speed", [](auto& c) -> auto& { return c.control.speed; }, "speed");
    t.push_back(Number<C>("control.speed_feedforward_V_per_m_s",
                          [](auto& c) -> auto& { return c.control.speed_feedforward_V_per_m_s; }, "V/(m/s)",
                          kNonNegative, "motor voltage per commanded speed"));
    t.push_back(Number<C>("control.heading_prefilter_wn_rad_s",
                          [](auto& c) -> auto& { return c.control.heading_prefilter_wn_rad_s; }, "rad/s", kNonNegative,
                          "natural frequency of the heading command prefilter (0 = none)"));
    // monitor
    Field<C> monitor = Custom<C>(
        "monitor", "mapping", "", "", "health monitor (core/monitor/monitor_yaml.h)",
        [](YamlMap& root, const std::string& key, C& c) {
          YamlMap m = root.Child(key);
          ReadHealthMonitorParams(m, c.monitor);
          m.Finish();
        },
        [](const C& c, int indent) {
          std::string s = WriteHealthMonitorParams(c.monitor, indent + 2);
          if (!s.empty() && s.back() == '\n') s.pop_back();
          return std::optional<std::string>("\n" + s);
        });
    monitor.children = MonitorKeys;
    t.push_back(monitor);
    // integrator
    t.push_back(Choice<C>("integrator.method", [](auto& c) -> auto& { return c.integrator.method; },
                          {"cvode-bdf", "dormand-prince", "rk4"}, ParseIntegrationMethod, "time integrator"));
    t.push_back(Number<C>("integrator.rtol", [](auto& c) -> auto& { return c.integrator.rtol; }, "",
                          Between(1e-15, 1.0), "relative tolerance"));
    t.push_back(Number<C>("integrator.atol_scale", [](auto& c) -> auto& { return c.atol_scale; }, "",
                          Between(0, 1.0, true), "absolute tolerance per state = scale x its natural size"));
    t.push_back(Choice<C>("integrator.linear_solver", [](auto& c) -> auto& { return c.integrator.linear_solver; },
                          {"dense", "klu"}, ParseLinearSolverKind, "CVODE Newton linear solver"));
    t.push_back(Choice<C>("integrator.jacobian", [](auto& c) -> auto& { return c.integrator.jacobian; },
                          {"auto", "analytic", "dq"}, ParseJacobianKind, "Jacobian: autodiff, analytic or difference quotients"));
    t.push_back(Number<C>("integrator.max_step_s", [](auto& c) -> auto& { return c.integrator.max_step_s; }, "s",
                          kNonNegative, "largest step (0 = unlimited)"));
    t.push_back(Number<C>("integrator.initial_step_s", [](auto& c) -> auto& { return c.integrator.initial_step_s; },
                          "s", kNonNegative, "first step (0 = the integrator's estimate)"));
    t.push_back(Integer<C>("integrator.max_steps", [](auto& c) -> auto& { return c.integrator.max_steps; }, 1,
                           std::numeric_limits<long>::max(), "steps per output interval before giving up"));
    t.push_back(Integer<C>("integrator.max_error_test_failures",
                           [](auto& c) -> auto& { return c.integrator.max_error_test_failures; }, 1, 1000,
                           "error-test failures within one step before CVODE gives up"));
    t.push_back(Flag<C>("integrator.reuse_jacobian_across_resets",
                        [](auto& c) -> auto& { return c.integrator.reuse_jacobian_across_resets; },
                        "answer CVODE's first Jacobian request after each per-sample restart with the last one"));
    t.push_back(Number<C>("integrator.fixed_step_s", [](auto& c) -> auto& { return c.integrator.fixed_step_s; }, "s",
                          Between(0, 1, true), "step of rk4"));
    // The restart policy (integrators/hybrid_driver.h).
    t.push_back(Choice<C>("integrator.restart", [](auto& c) -> auto& { return c.restart.policy; },
                          {"every-sample", "on-jump"}, ParseRestartPolicy,
                          "restart the integrator at every sample, or only where the held-input jump J exceeds the bound"));
    t.push_back(Number<C>("integrator.restart_jump_bound", [](auto& c) -> auto& { return c.restart.jump_bound; }, "",
                          kNonNegative, "on-jump: restart when J = h |df|_W (tolerance units) exceeds this"));
    return t;
  }();
  return table;
}

// The dotted key a validation message starts with ("faults[0].onset_s = ..." → faults[0].onset_s).
std::string LeadingKey(const std::string& message) {
  const size_t end = message.find_first_of(" :=");
  return message.substr(0, end);
}

}  // namespace

void ReadRunConfig(YamlMap& root, RunConfig& c, bool complete) {
  ReadFields(RunConfigTable(), root, c);
  try {
    if (complete) c.Validate();
    else c.ValidateFields();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(root.WhereKey(LeadingKey(e.what())) + ": " + e.what());
  }
}

RunConfig LoadRunConfig(const std::string& path) {
  RunConfig c;
  YamlMap root = YamlMap::LoadFile(path);
  ReadRunConfig(root, c);
  return c;
}

std::string WriteRunConfig(const RunConfig& c) {
  return WriteFields(RunConfigTable(), c, FlowSections(), 0);
}

std::vector<RunConfigKey> RunConfigKeys() {
  static const RunConfig defaults;
  return KeysOf(RunConfigTable(), defaults, "");
}

std::string RunConfigKeysMarkdown() {
  std::ostringstream os;
  os << "# Run-configuration keys\n\n"
     << "Every key of a run-configuration YAML file (`roverhm run|simulate CONFIG...`, a study's\n"
     << "`base:` and `config:`, `--config` overlays). Every key is optional; an absent key keeps the\n"
     << "value of the previous layer (default, then each file in order, then flags). `faults[]`\n"
     << "keys belong to each item of the `faults` list. Generated from the field table in\n"
     << "mission/run_config.cc by `roverhm run --list-keys > docs/config_keys.md`; a test fails\n"
     << "when this file differs from the table.\n\n"
     << "| key | type | unit | allowed | default | meaning |\n|---|---|---|---|---|---|\n";
  auto cell = [](std::string s) {
    for (size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
    return s;
  };
  for (const RunConfigKey& k : RunConfigKeys())
    os << "| `" << k.path << "` | " << cell(k.type) << " | " << cell(k.unit) << " | " << cell(k.range) << " | "
       << cell(k.default_value) << " | " << cell(k.doc) << " |\n";
  return os.str();
}

}  // namespace roverhm
