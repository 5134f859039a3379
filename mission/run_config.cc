#include "mission/run_config.h"

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "core/config/number_text.h"
#include "core/config/validation.h"
#include "core/guidance/angles.h"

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

void ScoringParams::Validate() const {
  detection.Validate("scoring.detection");
  isolation.Validate("scoring.isolation");
}

void ObserverKnowledge::SetAll(bool realistic) {
  onboard_map = nominal_soil = start_from_navigation = realistic;
}

void ObserverKnowledge::Validate() const {
  if (!(map_spacing_m > 0) || !std::isfinite(map_spacing_m))
    ThrowInvalidField("observer.map", "spacing_m", map_spacing_m, "finite > 0");
  if (!(soil_peak_friction_coefficient > 0) || !std::isfinite(soil_peak_friction_coefficient))
    ThrowInvalidField("observer.soil", "peak_friction_coefficient", soil_peak_friction_coefficient, "finite > 0");
  soil_estimator.Validate("observer.soil");
}

void RunConfig::ValidateFields() const {
  mission.Validate();
  terrain.synthetic.Validate();
  terrain.dtm.Validate();
  rover.Validate();
  if (control.supply_voltage_V > rover.motor.supply_voltage_V)
    throw std::invalid_argument("control.voltage_limit_V = " + RoundTripText(control.supply_voltage_V) +
                                ": must be <= rover.motor.supply_voltage_V (" +
                                RoundTripText(rover.motor.supply_voltage_V) + "): the drive cannot exceed its supply");
  mismatch.Validate();
  observer_knowledge.Validate();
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
  scoring.Validate();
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

void ApplyRunConfigPreset(const std::string& name, RunConfig& c) {
  if (name != "default" && name != "paper")
    throw std::invalid_argument("preset: unknown preset '" + name + "' (allowed: default|paper)");
  const bool paper = name == "paper";
  c.preset = name;
  c.monitor = MonitorPreset(name);
  c.navigation = NavigationParams{};
  // The paper's controllers read the raw samples, and its observer is an independent rover
  // that collects the waypoints on its own position.
  if (paper) c.navigation.mode = NavigationMode::kRaw;
  c.observer_follows_waypoints = !paper;
  // The paper's observer is an idealised copy of the rover: it knows the terrain, the soil and
  // the start pose (docs/model.md, "What the onboard model knows").
  c.observer_knowledge.SetAll(!paper);
}

namespace {

using C = RunConfig;

// --- faults[] items ----------------------------------------------------------------------------

std::vector<std::string> WheelNames() {
  std::vector<std::string> v;
  for (int i = 0; i < kWheelCount; ++i) v.push_back(WheelName(i));
  return v;
}

const FieldTable<FaultSpec>& FaultTable() {
  static const FieldTable<FaultSpec> table = [] {
    std::vector<std::string> types;
    std::stringstream ss(FaultTypeList());
    for (std::string t; std::getline(ss, t, '|');) types.push_back(t);
    FieldTable<FaultSpec> t;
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
                                  kAnyFinite,
                                  "rad (gyro-offset), rad/s (gyro-drift), fraction of torque lost "
                                  "in [0, 1) (motor-degradation), friction increase >= 0 (friction)"));
    t.push_back(Custom<FaultSpec>(
        "wheel", JoinText(WheelNames(), "|"), "", "", "wheel of a wheel fault (motor-*, friction)",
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

// Item `index` of a list of `size` items for an item key ("faults[2].onset_s"): −1 is the last
// item; `size` appends one when `append` (a fault), otherwise it must exist (a waypoint).
size_t ItemIndex(YamlMap& m, const std::string& key, long index, size_t size, bool append, const char* what) {
  if (index == -1 && size > 0) return size - 1;
  if (index >= 0 && (static_cast<size_t>(index) < size || (append && static_cast<size_t>(index) == size)))
    return static_cast<size_t>(index);
  m.Fail(key, "no " + std::string(what) + " " + std::to_string(index) + " (the configuration has " +
                  std::to_string(size) + (append ? "; index " + std::to_string(size) + " appends one)" : ")"));
}

// One key of fault `index` ("faults[0].onset_s" of a study's vary), read as in a file.
void ReadFaultItem(YamlMap& m, const std::string& key, long index, RunConfig& c) {
  const size_t i = ItemIndex(m, key, index, c.faults.size(), /*append=*/true, "fault");
  if (i == c.faults.size()) c.faults.push_back(FaultSpec{});
  for (const Field<FaultSpec>& f : FaultTable())
    if (f.path == key) return f.read(m, key, c.faults[i]);
  m.Fail(key, "not a key of a fault");
}

void ReadWaypointItem(YamlMap& m, const std::string& key, long index, RunConfig& c) {
  std::vector<Waypoint>& w = c.mission.waypoints;
  const size_t i = ItemIndex(m, key, index, w.size(), /*append=*/false, "waypoint");
  m.Read(key, key == "x_m" ? w[i].x_m : w[i].y_m);
}

// --- the RunConfig table ---------------------------------------------------------------------

// Sections written on one line.
const std::set<std::string>& FlowSections() {
  static const std::set<std::string> s = [] {
    std::set<std::string> f = {"mission.start",     "terrain.synthetic", "terrain.dtm",       "rover.motor",       "rover.body",        "rover.geometry",
                               "observer.mismatch", "observer.map",      "observer.soil",     "observer.start",
                               "guidance",          "control.heading",   "control.speed",     "scoring.detection",
                               "scoring.isolation"};
    for (ResidualFamily fam : kResidualFamilies)
      for (const char* filter : {".hpf", ".lpf"}) f.insert("monitor." + ThresholdKey(fam) + filter);
    return f;
  }();
  return s;
}

// A derived key (docs/model.md "Derived quantities"): a number that DeriveRunConfig computes
// from the rover's physical parameters unless a layer sets it; reading it records the path in
// explicit_derived_keys, so the set value wins over the derivation from then on.
template <class Get>
Field<RunConfig> DerivedNumber(const std::string& path, Get get, std::string unit, ValueRange r, const std::string& doc,
                               const std::string& formula) {
  Field<RunConfig> f =
      Number<RunConfig>(path, get, std::move(unit), r, doc + "; derived: " + formula + " (setting the key overrides it)");
  f.read = [read = f.read, path](YamlMap& m, const std::string& key, RunConfig& c) {
    if (!m.Has(key)) return;
    read(m, key, c);
    c.explicit_derived_keys.insert(path);
  };
  return f;
}

// A PID on an error e in `unit`: u [V] = kp e + ki ∫e dt + kd de/dt. The gains are derived
// (tuned gain x the loop's authority scale, DefaultControllerParams); `scale` names the scale.
template <class Get>
void AddPid(FieldTable<RunConfig>& t, const std::string& prefix, Get pid, const std::string& what,
            const std::string& kp_unit, const std::string& ki_unit, const std::string& kd_unit,
            const PidParams& tuned_pid, const std::string& scale) {
  t.push_back(DerivedNumber(prefix + ".kp", [pid](auto& c) -> auto& { return pid(c).kp; }, kp_unit, kNonNegative,
                            what + " PID proportional gain", RoundTripText(tuned_pid.kp) + " x " + scale));
  t.push_back(DerivedNumber(prefix + ".ki", [pid](auto& c) -> auto& { return pid(c).ki; }, ki_unit, kNonNegative,
                            what + " PID integral gain", RoundTripText(tuned_pid.ki) + " x " + scale));
  t.push_back(DerivedNumber(prefix + ".kd", [pid](auto& c) -> auto& { return pid(c).kd; }, kd_unit, kNonNegative,
                            what + " PID derivative gain", RoundTripText(tuned_pid.kd) + " x " + scale));
  t.push_back(Number<RunConfig>(prefix + ".derivative_filter_s",
                                [pid](auto& c) -> auto& { return pid(c).derivative_filter_s; }, "s",
                                kNonNegative, what + " PID derivative filter time constant"));
}

}  // namespace

const FieldTable<RunConfig>& RunConfigFields() {
  static const FieldTable<RunConfig> table = [] {
    FieldTable<C> t;
    t.push_back(Custom<C>(
        "preset", "default|paper", "", "",
        "wiring; resets the monitor and navigation sections, observer.follow_waypoints and observer.knowledge "
        "before the keys below (paper: the paper's monitor, navigation.mode raw, observer.follow_waypoints "
        "false, observer.knowledge oracle)",
        [](YamlMap& m, const std::string& key, C& c) {
          if (!m.Has(key)) return;
          std::string name = c.preset;
          m.Read(key, name, {"default", "paper"});
          ApplyRunConfigPreset(name, c);
        },
        [](const C& c, int) { return std::optional<std::string>(" " + c.preset); }));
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
    t.push_back(Number<C>("mission.start.x_m", [](auto& c) -> auto& { return c.mission.start.x_m; }, "m", kAnyFinite,
                          "start position, north"));
    t.push_back(Number<C>("mission.start.y_m", [](auto& c) -> auto& { return c.mission.start.y_m; }, "m", kAnyFinite,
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
    t.back().scalar = false;
    t.back().item_keys = [] {
      return std::vector<ConfigKey>{
          {"mission.waypoints[].x_m", "number", "m", "finite", "",
           "north coordinate of a waypoint (study vary key mission.waypoints[-1].x_m: the last one, the target)"},
          {"mission.waypoints[].y_m", "number", "m", "finite", "", "east coordinate of a waypoint"}};
    };
    t.back().read_item = ReadWaypointItem;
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
        "parameter set; resets the rover, guidance and control defaults before the keys below and forgets the derived "
        "keys earlier layers set (the preset's controller gains are tuned at its own rover)",
        [](YamlMap& m, const std::string& key, C& c) {
          if (!m.Has(key)) return;
          m.Read(key, c.rover_preset, {"default", "glasgow-motor"});
          c.rover = RoverPreset(c.rover_preset);
          c.guidance = DefaultGuidanceParams(c.rover);
          c.control = DefaultControllerParams(c.rover, c.rover);
          c.explicit_derived_keys.clear();
          c.observer_knowledge.soil_peak_friction_coefficient = c.rover.traction.peak_friction_coefficient;
        },
        [](const C& c, int) { return std::optional<std::string>(" " + c.rover_preset); }));
    t.push_back(Number<C>("rover.mass_kg", [](auto& c) -> auto& { return c.rover.body.mass_kg; }, "kg",
                          Between(0, 1e5, true), "body mass m"));
    t.push_back(Number<C>("rover.gravity_m_s2", [](auto& c) -> auto& { return c.rover.gravity_m_s2; }, "m/s^2",
                          Between(0, 100, true), "gravitational acceleration"));
    t.push_back(Number<C>("rover.wheel_radius_m", [](auto& c) -> auto& { return c.rover.geometry.wheel_radius_m; },
                          "m", Between(0, 10, true), "wheel radius r"));
    t.push_back(Number<C>("rover.peak_friction_coefficient",
                          [](auto& c) -> auto& { return c.rover.traction.peak_friction_coefficient; }, "1",
                          Between(0, 10, true), "peak wheel-soil friction coefficient"));
    // body: mass distribution and the inertia derived from it
    const char* const kAxis[3] = {"x", "y", "z"};
    const char* const kAxisName[3] = {"roll", "pitch", "yaw"};
    double BodyParameters::* const kPerMass[3] = {&BodyParameters::inertia_per_mass_xx_m2,
                                                  &BodyParameters::inertia_per_mass_yy_m2,
                                                  &BodyParameters::inertia_per_mass_zz_m2};
    double BodyParameters::* const kInertia[3] = {&BodyParameters::inertia_xx_kgm2, &BodyParameters::inertia_yy_kgm2,
                                                  &BodyParameters::inertia_zz_kgm2};
    for (int a = 0; a < 3; ++a) {
      const std::string axis = std::string(kAxis[a]) + kAxis[a];
      t.push_back(Number<C>("rover.body.inertia_per_mass_" + axis + "_m2",
                            [m = kPerMass[a]](auto& c) -> auto& { return c.rover.body.*m; }, "m^2",
                            Between(0, 1e4, true),
                            std::string(kAxisName[a]) + " inertia per unit mass, k_" + kAxis[a] +
                                "^2 = I / m (squared radius of gyration: the mass distribution)"));
    }
    for (int a = 0; a < 3; ++a) {
      const std::string axis = std::string(kAxis[a]) + kAxis[a];
      t.push_back(DerivedNumber("rover.body.inertia_" + axis + "_kgm2",
                                [m = kInertia[a]](auto& c) -> auto& { return c.rover.body.*m; }, "kg m^2",
                                Between(0, 1e6, true), std::string(kAxisName[a]) + " inertia I_" + axis,
                                "rover.mass_kg x inertia_per_mass_" + axis + "_m2"));
    }
    t.push_back(Number<C>("rover.body.com_height_m", [](auto& c) -> auto& { return c.rover.body.com_height_m; }, "m",
                          Between(0, 10, true),
                          "CoM height above flat ground under unloaded wheels (> rover.wheel_radius_m); the wheel "
                          "centres sit com_height_m - wheel_radius_m below the CoM"));
    // geometry: the six lengths the wheel and pivot layout is derived from
    t.push_back(Number<C>("rover.geometry.wheelbase_m", [](auto& c) -> auto& { return c.rover.geometry.wheelbase_m; },
                          "m", Between(0, 100, true), "wheelbase W: front minus rear wheel-centre x"));
    t.push_back(Number<C>("rover.geometry.track_m", [](auto& c) -> auto& { return c.rover.geometry.track_m; }, "m",
                          Between(0, 100, true), "track T: right minus left wheel-centre y (wheels at y = -+T/2)"));
    t.push_back(Number<C>("rover.geometry.bogie_length_m",
                          [](auto& c) -> auto& { return c.rover.geometry.bogie_length_m; }, "m", Between(0, 100, true),
                          "bogie length B: middle minus rear wheel x (< wheelbase_m)"));
    t.push_back(Number<C>("rover.geometry.rocker_length_m",
                          [](auto& c) -> auto& { return c.rover.geometry.rocker_length_m; }, "m", Between(0, 100, true),
                          "rocker length R_l: front wheel minus bogie pivot x, in (wheelbase_m - bogie_length_m, "
                          "wheelbase_m)"));
    t.push_back(Number<C>("rover.geometry.rocker_front_arm_m",
                          [](auto& c) -> auto& { return c.rover.geometry.rocker_front_arm_m; }, "m",
                          Between(0, 100, true),
                          "rocker front arm a: front wheel minus rocker pivot x (< rocker_length_m)"));
    t.push_back(Number<C>("rover.geometry.wheelbase_centre_x_m",
                          [](auto& c) -> auto& { return c.rover.geometry.wheelbase_centre_x_m; }, "m", kAnyFinite,
                          "x of the wheelbase midpoint ahead of the CoM (0: CoM above the wheelbase centre)"));
    t.push_back(Number<C>("rover.geometry.length_m", [](auto& c) -> auto& { return c.rover.geometry.length_m; }, "m",
                          Between(0, 100, true), "overall length (>= wheelbase_m; guidance.acceptance_radius_m is half)"));
    // motor and gearbox: shaft constants and gear ratio; the wheel-referred constants derived
    t.push_back(Number<C>("rover.motor.resistance_ohm", [](auto& c) -> auto& { return c.rover.motor.resistance_ohm; },
                          "ohm", Between(0, 1e4, true), "armature resistance R"));
    t.push_back(Number<C>("rover.motor.inductance_H", [](auto& c) -> auto& { return c.rover.motor.inductance_H; },
                          "H", Between(0, 100, true), "armature inductance L"));
    t.push_back(Number<C>("rover.motor.gear_ratio", [](auto& c) -> auto& { return c.rover.motor.gear_ratio; }, "1",
                          Between(1, 1e5), "gear ratio N: motor turns per wheel turn"));
    t.push_back(Number<C>("rover.motor.shaft_torque_constant_Nm_per_A",
                          [](auto& c) -> auto& { return c.rover.motor.shaft_torque_constant_Nm_per_A; }, "N m/A",
                          Between(0, 1e3, true), "motor torque constant kt at the shaft (lossless)"));
    t.push_back(Number<C>("rover.motor.shaft_back_emf_constant_Vs_per_rad",
                          [](auto& c) -> auto& { return c.rover.motor.shaft_back_emf_constant_Vs_per_rad; }, "V s/rad",
                          Between(0, 1e3, true), "motor back-EMF constant ke per shaft rad/s"));
    t.push_back(Number<C>("rover.motor.rotor_inertia_kgm2",
                          [](auto& c) -> auto& { return c.rover.motor.rotor_inertia_kgm2; }, "kg m^2",
                          Between(0, 1e3), "rotor inertia J_rotor at the motor shaft"));
    t.push_back(Number<C>("rover.motor.output_inertia_kgm2",
                          [](auto& c) -> auto& { return c.rover.motor.output_inertia_kgm2; }, "kg m^2",
                          Between(0, 1e3), "inertia after the gear (wheel, hub, gear output) J_output"));
    t.push_back(DerivedNumber("rover.motor.torque_constant_Nm_per_A",
                              [](auto& c) -> auto& { return c.rover.motor.torque_constant_Nm_per_A; }, "N m/A",
                              Between(0, 1e3, true), "torque constant Kt at the wheel (lossless)",
                              "gear_ratio x shaft_torque_constant_Nm_per_A"));
    t.push_back(DerivedNumber("rover.motor.back_emf_constant_Vs_per_rad",
                              [](auto& c) -> auto& { return c.rover.motor.back_emf_constant_Vs_per_rad; }, "V s/rad",
                              Between(0, 1e3, true), "back-EMF constant Ke per wheel rad/s",
                              "gear_ratio x shaft_back_emf_constant_Vs_per_rad"));
    t.push_back(DerivedNumber("rover.motor.wheel_inertia_kgm2",
                              [](auto& c) -> auto& { return c.rover.motor.wheel_inertia_kgm2; }, "kg m^2",
                              Between(0, 1e3, true), "inertia J of one wheel drive, referred to the wheel",
                              "gear_ratio^2 x rotor_inertia_kgm2 + output_inertia_kgm2"));
    t.push_back(Number<C>("rover.motor.gear_efficiency", [](auto& c) -> auto& { return c.rover.motor.gear_efficiency; },
                          "1", Between(0, 1, true), "gear efficiency eta_0 (output torque constant = eta_0 Kt)"));
    t.push_back(Number<C>("rover.motor.efficiency_current_slope_per_A",
                          [](auto& c) -> auto& { return c.rover.motor.efficiency_current_slope_per_A; }, "1/A",
                          kNonNegative, "efficiency loss per ampere eta_1: eta = eta_0 - eta_1 |i|, floored smoothly"));
    t.push_back(Number<C>("rover.motor.viscous_friction_Nms_per_rad",
                          [](auto& c) -> auto& { return c.rover.motor.viscous_friction_Nms_per_rad; }, "N m s/rad",
                          Between(0, 1e3), "viscous friction b of the wheel drive, at the wheel"));
    t.push_back(Number<C>("rover.motor.supply_voltage_V", [](auto& c) -> auto& { return c.rover.motor.supply_voltage_V; },
                          "V", Between(0, 1e4, true), "motor supply (battery) voltage V_supply"));
    // observer
    t.push_back(Choice<C>("observer.mode", [](auto& c) -> auto& { return c.observer; },
                          {"closed_loop", "open_loop", "none"}, ParseObserverMode,
                          "observer driven by the measurements, by the commands only, or none (no monitor)"));
    t.push_back(Flag<C>("observer.follow_waypoints", [](auto& c) -> auto& { return c.observer_follows_waypoints; },
                        "closed-loop observer steers to the real rover's active waypoint and switches when it does "
                        "(false: it collects waypoints on its own position, the paper's independent observer)"));
    t.push_back(Number<C>("observer.mismatch.mass_scale", [](auto& c) -> auto& { return c.mismatch.mass_scale; }, "1",
                          Between(0, 100, true), "observer model mass / plant mass (1 = exact)"));
    t.push_back(Number<C>("observer.mismatch.motor_resistance_scale",
                          [](auto& c) -> auto& { return c.mismatch.motor_resistance_scale; }, "1",
                          Between(0, 100, true), "observer motor R / plant R"));
    t.push_back(Number<C>("observer.mismatch.motor_torque_scale",
                          [](auto& c) -> auto& { return c.mismatch.motor_torque_scale; }, "1", Between(0, 100, true),
                          "observer Kt and Ke / plant's"));
    t.push_back(Number<C>("observer.mismatch.friction_scale", [](auto& c) -> auto& { return c.mismatch.friction_scale; },
                          "1", Between(0, 100, true), "observer wheel friction and rolling resistance / plant's"));
    // What the observer knows (ObserverKnowledge, docs/model.md "What the onboard model knows").
    t.push_back(Custom<C>(
        "observer.knowledge", "realistic|oracle", "", "",
        "sets the three sources below: realistic = onboard, nominal, navigation (what a rover knows); "
        "oracle = truth for all three (the paper's idealised observer, ablations)",
        [](YamlMap& m, const std::string& key, C& c) {
          if (!m.Has(key)) return;
          std::string k;
          m.Read(key, k, {"realistic", "oracle"});
          c.observer_knowledge.SetAll(k == "realistic");
        },
        [](const C& c, int) {
          return std::optional<std::string>(c.observer_knowledge.IsOracle() ? " oracle" : " realistic");
        }));
    t.push_back(BoolChoice<C>("observer.map.source", [](auto& c) -> auto& { return c.observer_knowledge.onboard_map; },
                              "onboard", "truth",
                              "observer's terrain: the onboard map (footprint means at spacing_m posts, like an "
                              "orbital DTM) or the true terrain"));
    t.push_back(Number<C>("observer.map.spacing_m", [](auto& c) -> auto& { return c.observer_knowledge.map_spacing_m; },
                          "m", Between(0, 1e4, true), "post spacing of the onboard map (HiRISE DTMs: 1-2 m)"));
    t.push_back(BoolChoice<C>("observer.soil.source", [](auto& c) -> auto& { return c.observer_knowledge.nominal_soil; },
                              "nominal", "truth",
                              "observer's soil: the nominal friction below or the run's rover.peak_friction_coefficient"));
    t.push_back(Number<C>("observer.soil.peak_friction_coefficient",
                          [](auto& c) -> auto& { return c.observer_knowledge.soil_peak_friction_coefficient; }, "1",
                          Between(0, 10, true), "nominal peak wheel-soil friction (default: the rover preset's)"));
    t.push_back(Flag<C>("observer.soil.estimate", [](auto& c) -> auto& { return c.observer_knowledge.soil_estimate; },
                        "observer learns its soil as it drives: online estimate of the peak friction and rolling "
                        "resistance from the real rover's wheel speeds, currents, speed and acceleration, started at "
                        "the soil above (docs/model.md 2.12); not set by observer.knowledge"));
    NestFields(t, "observer.soil", [](auto& c) -> auto& { return c.observer_knowledge.soil_estimator; },
               SoilEstimatorFields());
    t.push_back(BoolChoice<C>("observer.start.source",
                              [](auto& c) -> auto& { return c.observer_knowledge.start_from_navigation; }, "navigation",
                              "truth",
                              "observer's start: at rest at the real rover's sample-0 navigation (measured position, "
                              "estimated heading; monitor: the log's first row) or at the true start pose (monitor: "
                              "mission.start)"));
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
                          kAnyFinite, "constant heading bias"));
    t.push_back(Number<C>("sensors.yaw_rate_bias_rad_s", [](auto& c) -> auto& { return c.sensors.yaw_rate_bias_rad_s; },
                          "rad/s", kAnyFinite, "constant yaw-rate bias"));
    t.push_back(Number<C>("sensors.forward_accel_bias_m_s2",
                          [](auto& c) -> auto& { return c.sensors.forward_accel_bias_m_s2; }, "m/s^2", kAnyFinite,
                          "constant forward acceleration bias"));
    // faults
    Field<C> faults = Custom<C>("faults", "list", "", "", "injected faults, each with the faults[] keys below",
                                ReadFaults, WriteFaults);
    faults.scalar = false;
    faults.item_keys = [] { return KeysOf(FaultTable(), FaultSpec{}, "faults[]."); };
    faults.read_item = ReadFaultItem;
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
    t.push_back(DerivedNumber("guidance.acceptance_radius_m",
                              [](auto& c) -> auto& { return c.guidance.acceptance_radius_m; }, "m", Between(0, 1e3, true),
                              "distance at which a waypoint counts as reached", "rover.geometry.length_m / 2"));
    t.push_back(Number<C>("guidance.lookahead_m", [](auto& c) -> auto& { return c.guidance.lookahead_m; }, "m",
                          Between(0, 1e3, true), "lookahead distance (mode lookahead)"));
    t.push_back(Number<C>("guidance.cruise_speed_m_s", [](auto& c) -> auto& { return c.guidance.cruise_speed_m_s; },
                          "m/s", Between(0, 100, true), "commanded speed"));
    // control
    const RoverControllerParams tuned = DefaultControllerParams(DefaultRoverParameters());
    AddPid(t, "control.heading", [](auto& c) -> auto& { return c.control.heading; }, "heading", "V/rad",
           "V/(rad s)", "V s/rad", tuned.heading, "b_psi(preset rover) / b_psi(rover)");
    AddPid(t, "control.speed", [](auto& c) -> auto& { return c.control.speed; }, "speed", "V/(m/s)", "V/m",
           "V s^2/m", tuned.speed, "b_v(preset rover) / b_v(rover)");
    t.push_back(DerivedNumber("control.speed_feedforward_V_per_m_s",
                              [](auto& c) -> auto& { return c.control.speed_feedforward_V_per_m_s; }, "V/(m/s)",
                              kNonNegative, "motor voltage per commanded speed",
                              "rover.motor.back_emf_constant_Vs_per_rad / rover.wheel_radius_m"));
    t.push_back(DerivedNumber("control.voltage_limit_V", [](auto& c) -> auto& { return c.control.supply_voltage_V; },
                              "V", Between(0, 1e4, true),
                              "saturation of each motor command and of both PID outputs, |V| <= limit (<= "
                              "rover.motor.supply_voltage_V)",
                              "rover.motor.supply_voltage_V"));
    t.push_back(Number<C>("control.heading_prefilter_wn_rad_s",
                          [](auto& c) -> auto& { return c.control.heading_prefilter_wn_rad_s; }, "rad/s", kNonNegative,
                          "natural frequency of the heading command prefilter (0 = none)"));
    // monitor (core/monitor/health_monitor.h), after its old preset key
    const RenamedKey monitor_preset_key{"monitor.preset", "preset",
                                        "it resets the monitor section only; preset also sets navigation.mode, "
                                        "observer.follow_waypoints and observer.knowledge"};
    Field<C> monitor_preset = Custom<C>(
        "monitor.preset", "default|paper", "", "", "",
        [monitor_preset_key](YamlMap& m, const std::string& key, C& c) {
          if (!m.Has(key)) return;
          WarnRenamedKey(m.WhereKey(key), monitor_preset_key);
          std::string name = "default";
          m.Read(key, name, {"default", "paper"});
          c.monitor = MonitorPreset(name);
        },
        [](const C&, int) { return std::optional<std::string>(); });
    monitor_preset.renamed = monitor_preset_key;
    t.push_back(monitor_preset);
    NestFields(t, "monitor", [](auto& c) -> auto& { return c.monitor; }, HealthMonitorFields());
    // scoring, after the old spellings under monitor (a file with both: the new key wins)
    FieldTable<C> scoring;
    NestFields(scoring, "scoring.detection", [](auto& c) -> auto& { return c.scoring.detection; }, DetectionFields());
    NestFields(scoring, "scoring.isolation", [](auto& c) -> auto& { return c.scoring.isolation; }, IsolationFields());
    for (const Field<C>& f : scoring) t.push_back(Renamed<C>("monitor" + f.path.substr(f.path.find('.')), f));
    t.insert(t.end(), scoring.begin(), scoring.end());
    // integrator
    t.push_back(Choice<C>("integrator.method", [](auto& c) -> auto& { return c.integrator.method; },
                          {"cvode-bdf", "dormand-prince", "rk4"}, ParseIntegrationMethod, "time integrator"));
    t.push_back(Number<C>("integrator.rtol", [](auto& c) -> auto& { return c.integrator.rtol; }, "1",
                          Between(1e-15, 1.0), "relative tolerance"));
    t.push_back(Number<C>("integrator.atol_scale", [](auto& c) -> auto& { return c.atol_scale; }, "1",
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
    t.push_back(Number<C>("integrator.restart_jump_bound", [](auto& c) -> auto& { return c.restart.jump_bound; }, "1",
                          kNonNegative, "on-jump: restart when J = h |df|_W (tolerance units) exceeds this"));
    return t;
  }();
  return table;
}

namespace {

// The dotted key a validation message starts with ("faults[0].onset_s = ..." → faults[0].onset_s).
std::string LeadingKey(const std::string& message) {
  const size_t end = message.find_first_of(" :=");
  return message.substr(0, end);
}

}  // namespace

void DeriveRunConfig(RunConfig& c) {
  const auto derive = [&c](const char* key) { return c.explicit_derived_keys.count(key) == 0; };
  RoverParameters& p = c.rover;
  if (derive("rover.body.inertia_xx_kgm2")) p.body.inertia_xx_kgm2 = p.body.DerivedInertiaXx_kgm2();
  if (derive("rover.body.inertia_yy_kgm2")) p.body.inertia_yy_kgm2 = p.body.DerivedInertiaYy_kgm2();
  if (derive("rover.body.inertia_zz_kgm2")) p.body.inertia_zz_kgm2 = p.body.DerivedInertiaZz_kgm2();
  p.geometry.DeriveLayout("rover.geometry");
  if (derive("rover.motor.torque_constant_Nm_per_A"))
    p.motor.torque_constant_Nm_per_A = p.motor.DerivedTorqueConstant_Nm_per_A();
  if (derive("rover.motor.back_emf_constant_Vs_per_rad"))
    p.motor.back_emf_constant_Vs_per_rad = p.motor.DerivedBackEmfConstant_Vs_per_rad();
  if (derive("rover.motor.wheel_inertia_kgm2")) p.motor.wheel_inertia_kgm2 = p.motor.DerivedWheelInertia_kgm2();
  // The controller from the resolved rover (overridden rover quantities included), its gains
  // tuned at the preset's rover.
  const RoverControllerParams d = DefaultControllerParams(p, RoverPreset(c.rover_preset));
  RoverControllerParams& k = c.control;
  for (auto [key, value, derived] :
       {std::tuple<const char*, double*, double>{"control.heading.kp", &k.heading.kp, d.heading.kp},
        {"control.heading.ki", &k.heading.ki, d.heading.ki},
        {"control.heading.kd", &k.heading.kd, d.heading.kd},
        {"control.speed.kp", &k.speed.kp, d.speed.kp},
        {"control.speed.ki", &k.speed.ki, d.speed.ki},
        {"control.speed.kd", &k.speed.kd, d.speed.kd},
        {"control.speed_feedforward_V_per_m_s", &k.speed_feedforward_V_per_m_s, d.speed_feedforward_V_per_m_s},
        {"control.voltage_limit_V", &k.supply_voltage_V, d.supply_voltage_V}})
    if (derive(key)) *value = derived;
  k.heading.output_min = k.speed.output_min = -k.supply_voltage_V;
  k.heading.output_max = k.speed.output_max = k.supply_voltage_V;
  if (derive("guidance.acceptance_radius_m"))
    c.guidance.acceptance_radius_m = DefaultGuidanceParams(p).acceptance_radius_m;
}

void ReadRunConfig(YamlMap& root, RunConfig& c, bool complete) {
  ReadFields(RunConfigFields(), root, c);
  try {
    DeriveRunConfig(c);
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
  return WriteFields(RunConfigFields(), c, FlowSections(), 0);
}

std::string WriteMonitorConfig(const HealthMonitorParams& p) {
  RunConfig c;
  c.monitor = p;
  FieldTable<RunConfig> monitor;
  for (const Field<RunConfig>& f : RunConfigFields())
    if (f.path.rfind("monitor.", 0) == 0) monitor.push_back(f);
  return WriteFields(monitor, c, FlowSections(), 0);
}

std::vector<ConfigKey> RunConfigKeys() {
  static const RunConfig defaults;
  return KeysOf(RunConfigFields(), defaults);
}

std::vector<RenamedKey> RunConfigRenamedKeys() { return RenamedKeysOf(RunConfigFields()); }

std::string RunConfigKeysMarkdown() {
  std::ostringstream os;
  os << "# Run-configuration keys\n\n"
     << "Every key of a run-configuration YAML file (`roverhm run|simulate CONFIG...`, a study's\n"
     << "`base:` and `config:`, `--config` overlays, and the keys a study's `vary:` samples). Every key\n"
     << "is optional; an absent key keeps the value of the previous layer (default, then each file in\n"
     << "order, then flags). `faults[]` keys belong to each item of the `faults` list. Generated by\n"
     << "`roverhm run --list-keys > docs/config_keys.md` from the field tables that also read, write\n"
     << "and range-check the keys (mission/run_config.cc assembles them; each section's table sits\n"
     << "next to its struct, e.g. core/monitor/vitals.cc); a test fails when this file differs.\n"
     << "A unit is SI; an empty unit means dimensionless (or not a quantity).\n\n"
     << ConfigKeysMarkdownTable(RunConfigKeys())
     << "\n## Old spellings\n\n"
     << "Read as the new key, with a warning on stderr that names it (once per key and run).\n\n"
     << RenamedKeysMarkdownTable(RunConfigRenamedKeys());
  return os.str();
}

}  // namespace roverhm
