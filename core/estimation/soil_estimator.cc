#include "core/estimation/soil_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "core/config/validation.h"
#include "core/plant/wheel_laws.h"

namespace roverhm {

namespace {
// A wheel carrying less than this fraction of W/6 (lifted by a rock, airborne) is left out: its
// equation divides by a load the map-based observer does not know well.
constexpr double kMinLoadFraction = 0.25;
}  // namespace

void SoilEstimatorParams::Validate(const std::string& name) const { CheckFields(SoilEstimatorFields(), *this, name); }

bool SoilEstimatorParams::operator==(const SoilEstimatorParams& o) const {
  return time_constant_s == o.time_constant_s && slip_gate == o.slip_gate &&
         prior_peak_friction_sd == o.prior_peak_friction_sd &&
         prior_rolling_resistance_sd == o.prior_rolling_resistance_sd && equation_noise == o.equation_noise &&
         speed_bandwidth_rad_s == o.speed_bandwidth_rad_s && min_speed_m_s == o.min_speed_m_s;
}

const FieldTable<SoilEstimatorParams>& SoilEstimatorFields() {
  static const FieldTable<SoilEstimatorParams> table = [] {
    using P = SoilEstimatorParams;
    FieldTable<P> t;
    t.push_back(Number<P>("time_constant_s", [](auto& p) -> auto& { return p.time_constant_s; }, "s",
                          Between(0, 1e6, true),
                          "forgetting time constant tau of the soil estimate (lambda = exp(-T_s/tau)): how fast it "
                          "follows a soil change, and how slowly it absorbs anything else"));
    t.push_back(Number<P>("slip_gate", [](auto& p) -> auto& { return p.slip_gate; }, "1", Between(0, 10),
                          "observer slip |s| above which a wheel's equation informs the peak friction (below: rolling "
                          "resistance only)"));
    t.push_back(Number<P>("prior_peak_friction_sd", [](auto& p) -> auto& { return p.prior_peak_friction_sd; }, "1",
                          Between(0, 10, true),
                          "prior standard deviation of the peak friction around the nominal soil (information floor)"));
    t.push_back(Number<P>("prior_rolling_resistance_sd",
                          [](auto& p) -> auto& { return p.prior_rolling_resistance_sd; }, "1", Between(0, 10, true),
                          "prior standard deviation of the rolling-resistance coefficient (information floor)"));
    t.push_back(Number<P>("equation_noise", [](auto& p) -> auto& { return p.equation_noise; }, "1",
                          Between(0, 10, true),
                          "standard deviation of one wheel's load equation (in friction-coefficient units)"));
    t.push_back(Number<P>("speed_bandwidth_rad_s", [](auto& p) -> auto& { return p.speed_bandwidth_rad_s; },
                          "rad/s", Between(0, 1e6, true),
                          "bandwidth of the ground-speed filter (speed sensor corrected by the integrated "
                          "accelerometer) the slips are computed from"));
    t.push_back(Number<P>("min_speed_m_s", [](auto& p) -> auto& { return p.min_speed_m_s; }, "m/s",
                          Between(0, 100),
                          "ground speed below which the soil estimate is held (no update, no forgetting): the "
                          "start from rest and stops, where the wheel equations are not the steady ones"));
    return t;
  }();
  return table;
}

Eigen::Vector2d SoilEstimatorData::StandardDeviation() const {
  const Eigen::Matrix2d p = information.inverse();
  return {std::sqrt(std::max(0.0, p(0, 0))), std::sqrt(std::max(0.0, p(1, 1)))};
}

void SoilRegressionUpdate(double lambda, const Eigen::Matrix2d& prior_information, double sigma,
                          const SoilEquation* equations, int count, Eigen::Vector2d& theta,
                          Eigen::Matrix2d& information) {
  information = lambda * information + (1.0 - lambda) * prior_information;
  if (count <= 0) return;
  const double w = 1.0 / (sigma * sigma);
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  for (int e = 0; e < count; ++e) {
    const SoilEquation& q = equations[e];
    information.noalias() += w * q.phi * q.phi.transpose();
    gradient += w * q.phi * (q.y - q.phi.dot(theta));
  }
  theta += information.ldlt().solve(gradient);
}

SoilEstimator::SoilEstimator(const SoilEstimatorParams& params, const RoverParameters& observer,
                             const SoilContact& nominal)
    : params_(params), rover_(observer), nominal_(nominal) {
  params_.Validate();
  rover_.Validate("observer");
  prior_information_ = Eigen::Vector2d(1.0 / (params_.prior_peak_friction_sd * params_.prior_peak_friction_sd),
                                       1.0 / (params_.prior_rolling_resistance_sd *
                                              params_.prior_rolling_resistance_sd))
                           .asDiagonal();
}

void SoilEstimator::Initialise(SoilEstimatorData& data) const {
  data = SoilEstimatorData{};
  data.theta = {nominal_.peak_friction_coefficient, nominal_.rolling_resistance_coefficient};
  data.information = prior_information_;
}

void SoilEstimator::Update(SoilEstimatorData& data, const SoilSample& sample) const {
  const Measurement& m = *sample.real;
  const RoverOutputs& obs = *sample.observer;
  const double T = sample.sample_period_s;
  const TractionParameters& tr = rover_.traction;
  const MotorParameters& motor = rover_.motor;
  const double r = rover_.geometry.wheel_radius_m;

  // Ground speed: the speed sensor, corrected by the trapezoid-integrated accelerometer.
  if (data.samples == 0) {
    data.speed_m_s = m.speed_m_s;
  } else {
    const double predicted = data.speed_m_s + 0.5 * T * (data.accel_m_s2 + m.forward_accel_m_s2);
    const double gain = 1.0 - std::exp(-params_.speed_bandwidth_rad_s * T);
    data.speed_m_s = predicted + gain * (m.speed_m_s - predicted);
  }
  data.accel_m_s2 = m.forward_accel_m_s2;

  std::array<SoilEstimatorData::Wheel, kWheelCount> now{};
  for (int i = 0; i < kWheelCount; ++i) {
    SoilEstimatorData::Wheel& w = now[static_cast<size_t>(i)];
    w.omega_rad_s = m.wheel_speed_rad_s[static_cast<size_t>(i)];
    const double rim = r * w.omega_rad_s;
    const double vt = data.speed_m_s - m.yaw_rate_rad_s * rover_.geometry.wheel_y_m[static_cast<size_t>(i)];
    w.static_load = MotorWheelTorque(motor, 1.0, m.motor_current_A[static_cast<size_t>(i)], w.omega_rad_s) -
                    motor.viscous_friction_Nms_per_rad * w.omega_rad_s;
    w.traction_shape = TractionShape(tr, WheelSlip(tr, rim, vt));
    w.rolling_shape = RollingShape(tr, rim);
    w.normal_N = obs.wheels[static_cast<size_t>(i)].normal_force_N;
    w.observer_slip = obs.wheels[static_cast<size_t>(i)].slip;
  }

  data.used_wheel = {-1, -1};
  const bool moving = std::abs(data.speed_m_s) >= params_.min_speed_m_s;
  if (data.samples > 0 && moving) {
    const double min_load = kMinLoadFraction * rover_.Weight_N() / kWheelCount;
    SoilEquation equations[2];
    int count = 0;
    for (int side = 0; side < 2; ++side) {
      struct Candidate {
        int wheel;
        double error;
        SoilEquation eq;
        bool informs_friction;
      } c[3];
      int n = 0;
      for (int i = 3 * side; i < 3 * side + 3; ++i) {
        const SoilEstimatorData::Wheel& a = data.wheel[static_cast<size_t>(i)];
        const SoilEstimatorData::Wheel& b = now[static_cast<size_t>(i)];
        if (!(a.normal_N >= min_load && b.normal_N >= min_load)) continue;
        const double load = 0.5 * (a.normal_N + b.normal_N);
        SoilEquation q;
        q.y = (0.5 * (a.static_load + b.static_load) -
               motor.wheel_inertia_kgm2 * (b.omega_rad_s - a.omega_rad_s) / T) /
              (r * load);
        q.phi = {0.5 * (a.normal_N * a.traction_shape + b.normal_N * b.traction_shape) / load,
                 0.5 * (a.normal_N * a.rolling_shape + b.normal_N * b.rolling_shape) / load};
        if (!std::isfinite(q.y) || !q.phi.allFinite()) continue;
        c[n++] = {i, q.y - q.phi.dot(data.theta), q,
                  0.5 * (std::abs(a.observer_slip) + std::abs(b.observer_slip)) >= params_.slip_gate};
      }
      if (n < 3) continue;  // a median needs the side's three wheels
      std::sort(c, c + 3, [](const Candidate& x, const Candidate& y) { return x.error < y.error; });
      SoilEquation q = c[1].eq;
      if (c[1].informs_friction) {
        ++data.friction_equations;
      } else {
        q.y -= data.theta(0) * q.phi(0);
        q.phi(0) = 0.0;
        ++data.resistance_equations;
      }
      data.used_wheel[static_cast<size_t>(side)] = c[1].wheel;
      equations[count++] = q;
    }
    SoilRegressionUpdate(std::exp(-T / params_.time_constant_s), prior_information_, params_.equation_noise,
                         equations, count, data.theta, data.information);
    data.theta(0) = std::clamp(data.theta(0), kMinPeakFriction, kMaxPeakFriction);
    data.theta(1) = std::clamp(data.theta(1), 0.0, kMaxRollingResistance);
  }
  data.wheel = now;
  ++data.samples;
}

}  // namespace roverhm
