#include "mission/run_config.h"

#include "core/config/number_text.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "core/guidance/angles.h"
#include "core/monitor/monitor_yaml.h"

namespace roverhm {

IntegratorOptions RunConfig::DefaultMissionIntegratorOptions() {
  IntegratorOptions o;
  o.method = IntegrationMethod::kCvodeBdf;
  o.rtol = 1e-4;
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
    if (!(v > 0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "observer.mismatch." << f << " = " << v << " is invalid (allowed: finite > 0)";
      throw std::invalid_argument(os.str());
    }
}

bool ObserverMismatch::IsExact() const {
  return mass_scale == 1 && motor_resistance_scale == 1 && motor_torque_scale == 1 &&
         friction_scale == 1;
}

void RunConfig::Validate() const {
  mission.Validate();
  terrain.synthetic.Validate();
  terrain.dtm.Validate();
  rover.Validate();
  mismatch.Validate();
  sensors.Validate();
  if (!(sample_period_s > 0) || !std::isfinite(sample_period_s))
    throw std::invalid_argument("sensors.sample_period_s must be finite and > 0");
  for (const FaultSpec& f : faults) f.Validate();
  guidance.Validate();
  control.Validate();
  monitor.Validate();
  if (!(atol_scale > 0) || !std::isfinite(atol_scale))
    throw std::invalid_argument("integrator.atol_scale must be finite and > 0");
  integrator.Validate(1);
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

void ReadPid(YamlMap m, PidParams& p) {
  m.Read("kp", p.kp, 0);
  m.Read("ki", p.ki, 0);
  m.Read("kd", p.kd, 0);
  m.Read("derivative_filter_s", p.derivative_filter_s, 0);
  m.Finish();
}

void ReadFaults(YamlMap& root, std::vector<FaultSpec>& faults) {
  if (!root.Has("faults")) return;
  YAML::Node list = root.Raw("faults");
  if (!list.IsSequence()) root.Fail("faults", "expected a list of faults");
  faults.clear();
  int i = 0;
  for (const YAML::Node& n : list) {
    YamlMap f(n, root.file(), "faults[" + std::to_string(i++) + "]");
    if (!n.IsMap()) f.Fail("type", "each fault must be a mapping");
    FaultSpec spec;
    std::string type = "none", wheel = "front-left";
    f.Read("type", type);
    try {
      spec.type = ParseFaultType(type, "type");
    } catch (const std::invalid_argument& e) {
      f.Fail("type", e.what());
    }
    f.Read("onset_s", spec.onset_s, 0);
    if (f.Has("magnitude_deg")) {
      double deg = 0;
      f.Read("magnitude_deg", deg);
      spec.magnitude = DegToRad(deg);
    }
    f.Read("magnitude", spec.magnitude);
    f.Read("wheel", wheel);
    try {
      spec.wheel = Index(ParseWheel(wheel));
      spec.Validate();
    } catch (const std::invalid_argument& e) {
      f.Fail("wheel", e.what());
    }
    f.Finish();
    faults.push_back(spec);
  }
}

}  // namespace

void ReadRunConfig(YamlMap& root, RunConfig& c) {
  long seed = static_cast<long>(c.seed), run = static_cast<long>(c.run_index);
  root.Read("seed", seed, 0, std::numeric_limits<long>::max());
  root.Read("run_index", run, 0, std::numeric_limits<long>::max());
  c.seed = static_cast<uint64_t>(seed);
  c.run_index = static_cast<uint64_t>(run);

  {
    YamlMap m = root.Child("mission");
    std::string kind = ToString(c.mission.kind);
    m.Read("kind", kind, {"straight", "serpentine", "waypoints"});
    if (kind != ToString(c.mission.kind) && kind != "waypoints")
      c.mission = MakeMission(ParseMissionKind(kind, "mission.kind"));
    c.mission.kind = ParseMissionKind(kind, "mission.kind");
    m.Read("duration_s", c.mission.duration_s, 0, 1e7, true);
    m.Read("stop_when_complete", c.stop_when_complete);
    YamlMap start = m.Child("start");
    start.Read("x_m", c.mission.start.x_m);
    start.Read("y_m", c.mission.start.y_m);
    if (start.Has("heading_deg")) {
      double deg = 0;
      start.Read("heading_deg", deg, -360, 360);
      c.mission.start_heading_rad = DegToRad(deg);
    }
    start.Finish();
    if (m.Has("waypoints")) {
      YAML::Node w = m.Raw("waypoints");
      if (!w.IsSequence() || w.size() == 0) m.Fail("waypoints", "expected a non-empty list of [x_m, y_m]");
      c.mission.waypoints.clear();
      for (const YAML::Node& p : w) {
        if (!p.IsSequence() || p.size() != 2)
          throw ConfigError(m.Where(p) + ": mission.waypoints: each waypoint is [x_m, y_m]");
        try {
          c.mission.waypoints.push_back({p[0].as<double>(), p[1].as<double>()});
        } catch (const YAML::Exception&) {
          throw ConfigError(m.Where(p) + ": mission.waypoints: coordinates must be numbers");
        }
      }
    } else if (c.mission.kind == MissionKind::kWaypoints) {
      m.Fail("kind", "mission kind 'waypoints' needs a waypoints list");
    }
    m.Finish();
  }
  {
    YamlMap t = root.Child("terrain");
    t.Read("source", c.terrain.source);
    YamlMap s = t.Child("synthetic");
    long tseed = static_cast<long>(c.terrain.synthetic.seed);
    s.Read("seed", tseed, 0, std::numeric_limits<long>::max());
    c.terrain.synthetic.seed = static_cast<uint64_t>(tseed);
    s.Read("size_x_m", c.terrain.synthetic.size_x_m, 0, 1e5, true);
    s.Read("size_y_m", c.terrain.synthetic.size_y_m, 0, 1e5, true);
    s.Read("spacing_m", c.terrain.synthetic.spacing_m, 0, 100, true);
    s.Read("fbm_rms_m", c.terrain.synthetic.fbm_rms_m, 0, 100);
    s.Read("crater_count", c.terrain.synthetic.crater_count, 0, 100000);
    s.Read("rock_count", c.terrain.synthetic.rock_count, 0, 1000000);
    s.Finish();
    YamlMap d = t.Child("dtm");
    d.Read("band", c.terrain.dtm.band, 1, 1000);
    if (d.Has("crop_m")) {
      std::vector<double> v;
      d.Read("crop_m", v);
      if (v.size() != 4) d.Fail("crop_m", "expected [x_min, x_max, y_min, y_max] in metres");
      TerrainBounds b;
      b.x_min_m = v[0];
      b.x_max_m = v[1];
      b.y_min_m = v[2];
      b.y_max_m = v[3];
      c.terrain.dtm.crop_m = b;
    }
    std::string fill = ToString(c.terrain.dtm.height_field.fill);
    d.Read("no_data_fill", fill, {"none", "nearest", "laplace"});
    c.terrain.dtm.height_field.fill = ParseNoDataFill(fill, "terrain.dtm.no_data_fill");
    d.Finish();
    t.Finish();
  }
  {
    YamlMap r = root.Child("rover");
    if (r.Has("preset")) {
      r.Read("preset", c.rover_preset, {"default", "glasgow-motor"});
      c.rover = RoverPreset(c.rover_preset);
      c.guidance = DefaultGuidanceParams(c.rover);
      c.control = DefaultControllerParams(c.rover);
    }
    r.Read("mass_kg", c.rover.body.mass_kg, 0, 1e5, true);
    r.Read("gravity_m_s2", c.rover.gravity_m_s2, 0, 100, true);
    r.Read("wheel_radius_m", c.rover.geometry.wheel_radius_m, 0, 10, true);
    r.Read("peak_friction_coefficient", c.rover.traction.peak_friction_coefficient, 0, 10, true);
    YamlMap mo = r.Child("motor");
    mo.Read("resistance_ohm", c.rover.motor.resistance_ohm, 0, 1e4, true);
    mo.Read("inductance_H", c.rover.motor.inductance_H, 0, 100, true);
    mo.Read("torque_constant_Nm_per_A", c.rover.motor.torque_constant_Nm_per_A, 0, 1e3, true);
    mo.Read("back_emf_constant_Vs_per_rad", c.rover.motor.back_emf_constant_Vs_per_rad, 0, 1e3, true);
    mo.Read("viscous_friction_Nms_per_rad", c.rover.motor.viscous_friction_Nms_per_rad, 0, 1e3);
    mo.Finish();
    r.Finish();
  }
  {
    YamlMap o = root.Child("observer");
    std::string mode = ToString(c.observer);
    o.Read("mode", mode, {"closed_loop", "open_loop", "none"});
    c.observer = ParseObserverMode(mode, "observer.mode");
    YamlMap mm = o.Child("mismatch");
    mm.Read("mass_scale", c.mismatch.mass_scale, 0, 100, true);
    mm.Read("motor_resistance_scale", c.mismatch.motor_resistance_scale, 0, 100, true);
    mm.Read("motor_torque_scale", c.mismatch.motor_torque_scale, 0, 100, true);
    mm.Read("friction_scale", c.mismatch.friction_scale, 0, 100, true);
    mm.Finish();
    o.Finish();
  }
  {
    YamlMap s = root.Child("sensors");
    s.Read("sample_period_s", c.sample_period_s, 0, 10, true);
    s.Read("heading_noise_rad", c.sensors.heading_noise_rad, 0);
    s.Read("yaw_rate_noise_rad_s", c.sensors.yaw_rate_noise_rad_s, 0);
    s.Read("forward_accel_noise_m_s2", c.sensors.forward_accel_noise_m_s2, 0);
    s.Read("position_noise_m", c.sensors.position_noise_m, 0);
    s.Read("speed_noise_m_s", c.sensors.speed_noise_m_s, 0);
    s.Read("wheel_speed_noise_rad_s", c.sensors.wheel_speed_noise_rad_s, 0);
    s.Read("heading_bias_rad", c.sensors.heading_bias_rad);
    s.Read("yaw_rate_bias_rad_s", c.sensors.yaw_rate_bias_rad_s);
    s.Read("forward_accel_bias_m_s2", c.sensors.forward_accel_bias_m_s2);
    s.Finish();
  }
  ReadFaults(root, c.faults);
  {
    YamlMap g = root.Child("guidance");
    std::string mode = ToString(c.guidance.mode);
    g.Read("mode", mode, {"direct", "lookahead"});
    c.guidance.mode = ParseLosMode(mode, "guidance.mode");
    g.Read("acceptance_radius_m", c.guidance.acceptance_radius_m, 0, 1e3, true);
    g.Read("lookahead_m", c.guidance.lookahead_m, 0, 1e3, true);
    g.Read("cruise_speed_m_s", c.guidance.cruise_speed_m_s, 0, 100, true);
    g.Finish();
  }
  {
    YamlMap k = root.Child("control");
    ReadPid(k.Child("heading"), c.control.heading);
    ReadPid(k.Child("speed"), c.control.speed);
    k.Read("speed_feedforward_V_per_m_s", c.control.speed_feedforward_V_per_m_s, 0);
    k.Read("heading_prefilter_wn_rad_s", c.control.heading_prefilter_wn_rad_s, 0);
    k.Finish();
  }
  {
    YamlMap m = root.Child("monitor");
    ReadHealthMonitorParams(m, c.monitor);
    m.Finish();
  }
  {
    YamlMap i = root.Child("integrator");
    std::string method = ToString(c.integrator.method), ls = ToString(c.integrator.linear_solver),
                jac = ToString(c.integrator.jacobian);
    i.Read("method", method, {"cvode-bdf", "dormand-prince", "rk4"});
    i.Read("linear_solver", ls, {"dense", "band", "klu", "block-dense"});
    i.Read("jacobian", jac, {"auto", "analytic", "dq"});
    c.integrator.method = ParseIntegrationMethod(method, "integrator.method");
    c.integrator.linear_solver = ParseLinearSolverKind(ls, "integrator.linear_solver");
    c.integrator.jacobian = ParseJacobianKind(jac, "integrator.jacobian");
    i.Read("rtol", c.integrator.rtol, 1e-15, 1.0);
    i.Read("atol_scale", c.atol_scale, 0, 1.0, true);
    i.Read("max_step_s", c.integrator.max_step_s, 0);
    i.Read("initial_step_s", c.integrator.initial_step_s, 0);
    i.Read("max_steps", c.integrator.max_steps, 1, std::numeric_limits<long>::max());
    i.Read("fixed_step_s", c.integrator.fixed_step_s, 0, 1, true);
    i.Finish();
  }
  root.Finish();
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(root.file() + ": " + e.what());
  }
}

RunConfig LoadRunConfig(const std::string& path) {
  RunConfig c;
  YamlMap root = YamlMap::LoadFile(path);
  ReadRunConfig(root, c);
  return c;
}


std::string WriteRunConfig(const RunConfig& c) {
  std::ostringstream y;
  y << "seed: " << c.seed << "\n"
    << "run_index: " << c.run_index << "\n"
    << "mission:\n  kind: " << ToString(c.mission.kind) << "\n  duration_s: " << RoundTripText(c.mission.duration_s)
    << "\n  stop_when_complete: " << (c.stop_when_complete ? "true" : "false")
    << "\n  start: {x_m: " << RoundTripText(c.mission.start.x_m) << ", y_m: " << RoundTripText(c.mission.start.y_m)
    << ", heading_deg: " << RoundTripText(RadToDeg(c.mission.start_heading_rad)) << "}\n  waypoints: [";
  for (size_t i = 0; i < c.mission.waypoints.size(); ++i)
    y << (i ? ", " : "") << "[" << RoundTripText(c.mission.waypoints[i].x_m) << ", "
      << RoundTripText(c.mission.waypoints[i].y_m) << "]";
  const auto& s = c.terrain.synthetic;
  y << "]\nterrain:\n  source: \"" << c.terrain.source << "\"\n  synthetic: {seed: " << s.seed
    << ", size_x_m: " << RoundTripText(s.size_x_m) << ", size_y_m: " << RoundTripText(s.size_y_m)
    << ", spacing_m: " << RoundTripText(s.spacing_m) << ", fbm_rms_m: " << RoundTripText(s.fbm_rms_m)
    << ", crater_count: " << s.crater_count << ", rock_count: " << s.rock_count << "}\n"
    << "  dtm: {band: " << c.terrain.dtm.band
    << ", no_data_fill: " << ToString(c.terrain.dtm.height_field.fill);
  if (c.terrain.dtm.crop_m) {
    const auto& b = *c.terrain.dtm.crop_m;
    y << ", crop_m: [" << RoundTripText(b.x_min_m) << ", " << RoundTripText(b.x_max_m) << ", " << RoundTripText(b.y_min_m) << ", "
      << RoundTripText(b.y_max_m) << "]";
  }
  const auto& r = c.rover;
  y << "}\nrover:\n  preset: " << c.rover_preset << "\n  mass_kg: " << RoundTripText(r.body.mass_kg)
    << "\n  gravity_m_s2: " << RoundTripText(r.gravity_m_s2) << "\n  wheel_radius_m: " << RoundTripText(r.geometry.wheel_radius_m)
    << "\n  peak_friction_coefficient: " << RoundTripText(r.traction.peak_friction_coefficient)
    << "\n  motor: {resistance_ohm: " << RoundTripText(r.motor.resistance_ohm)
    << ", inductance_H: " << RoundTripText(r.motor.inductance_H)
    << ", torque_constant_Nm_per_A: " << RoundTripText(r.motor.torque_constant_Nm_per_A)
    << ", back_emf_constant_Vs_per_rad: " << RoundTripText(r.motor.back_emf_constant_Vs_per_rad)
    << ", viscous_friction_Nms_per_rad: " << RoundTripText(r.motor.viscous_friction_Nms_per_rad) << "}\n"
    << "observer:\n  mode: " << ToString(c.observer) << "\n  mismatch: {mass_scale: "
    << RoundTripText(c.mismatch.mass_scale) << ", motor_resistance_scale: " << RoundTripText(c.mismatch.motor_resistance_scale)
    << ", motor_torque_scale: " << RoundTripText(c.mismatch.motor_torque_scale)
    << ", friction_scale: " << RoundTripText(c.mismatch.friction_scale) << "}\n";
  const auto& n = c.sensors;
  y << "sensors:\n  sample_period_s: " << RoundTripText(c.sample_period_s)
    << "\n  heading_noise_rad: " << RoundTripText(n.heading_noise_rad)
    << "\n  yaw_rate_noise_rad_s: " << RoundTripText(n.yaw_rate_noise_rad_s)
    << "\n  forward_accel_noise_m_s2: " << RoundTripText(n.forward_accel_noise_m_s2)
    << "\n  position_noise_m: " << RoundTripText(n.position_noise_m)
    << "\n  speed_noise_m_s: " << RoundTripText(n.speed_noise_m_s)
    << "\n  wheel_speed_noise_rad_s: " << RoundTripText(n.wheel_speed_noise_rad_s)
    << "\n  heading_bias_rad: " << RoundTripText(n.heading_bias_rad)
    << "\n  yaw_rate_bias_rad_s: " << RoundTripText(n.yaw_rate_bias_rad_s)
    << "\n  forward_accel_bias_m_s2: " << RoundTripText(n.forward_accel_bias_m_s2) << "\nfaults:";
  if (c.faults.empty()) y << " []";
  for (const FaultSpec& f : c.faults)
    y << "\n  - {type: " << ToString(f.type) << ", onset_s: " << RoundTripText(f.onset_s)
      << ", magnitude: " << RoundTripText(f.magnitude) << ", wheel: " << WheelName(f.wheel) << "}";
  auto pid = [&](const PidParams& p) {
    std::ostringstream o;
    o << "{kp: " << RoundTripText(p.kp) << ", ki: " << RoundTripText(p.ki) << ", kd: " << RoundTripText(p.kd)
      << ", derivative_filter_s: " << RoundTripText(p.derivative_filter_s) << "}";
    return o.str();
  };
  y << "\nguidance: {mode: " << ToString(c.guidance.mode)
    << ", acceptance_radius_m: " << RoundTripText(c.guidance.acceptance_radius_m)
    << ", lookahead_m: " << RoundTripText(c.guidance.lookahead_m)
    << ", cruise_speed_m_s: " << RoundTripText(c.guidance.cruise_speed_m_s) << "}\n"
    << "control:\n  heading: " << pid(c.control.heading) << "\n  speed: " << pid(c.control.speed)
    << "\n  speed_feedforward_V_per_m_s: " << RoundTripText(c.control.speed_feedforward_V_per_m_s)
    << "\n  heading_prefilter_wn_rad_s: " << RoundTripText(c.control.heading_prefilter_wn_rad_s) << "\n"
    << "monitor:\n" << WriteHealthMonitorParams(c.monitor, 2)
    << "integrator:\n  method: " << ToString(c.integrator.method) << "\n  rtol: " << RoundTripText(c.integrator.rtol)
    << "\n  atol_scale: " << RoundTripText(c.atol_scale) << "\n  linear_solver: " << ToString(c.integrator.linear_solver)
    << "\n  jacobian: " << ToString(c.integrator.jacobian) << "\n  max_step_s: " << RoundTripText(c.integrator.max_step_s)
    << "\n  initial_step_s: " << RoundTripText(c.integrator.initial_step_s)
    << "\n  max_steps: " << c.integrator.max_steps << "\n  fixed_step_s: " << RoundTripText(c.integrator.fixed_step_s) << "\n";
  return y.str();
}

}  // namespace roverhm
