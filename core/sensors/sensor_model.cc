#include "core/sensors/sensor_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

void SensorParams::Validate() const {
  const std::pair<const char*, double> noise[] = {
      {"heading_noise_rad", heading_noise_rad}, {"yaw_rate_noise_rad_s", yaw_rate_noise_rad_s},
      {"forward_accel_noise_m_s2", forward_accel_noise_m_s2}, {"position_noise_m", position_noise_m},
      {"speed_noise_m_s", speed_noise_m_s}, {"wheel_speed_noise_rad_s", wheel_speed_noise_rad_s},
      {"motor_current_noise_A", motor_current_noise_A}};
  for (auto [f, v] : noise)
    if (!(v >= 0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "sensors." << f << " = " << v << " is invalid (allowed: finite >= 0)";
      throw std::invalid_argument(os.str());
    }
  for (auto [f, v] : {std::pair<const char*, double>{"heading_bias_rad", heading_bias_rad},
                      {"yaw_rate_bias_rad_s", yaw_rate_bias_rad_s},
                      {"forward_accel_bias_m_s2", forward_accel_bias_m_s2}})
    if (!std::isfinite(v)) {
      std::ostringstream os;
      os << "sensors." << f << " = " << v << " is invalid (allowed: finite)";
      throw std::invalid_argument(os.str());
    }
}

SensorParams SensorParams::Ideal() {
  SensorParams p;
  p.heading_noise_rad = p.yaw_rate_noise_rad_s = p.forward_accel_noise_m_s2 = 0.0;
  p.position_noise_m = p.speed_noise_m_s = p.wheel_speed_noise_rad_s = 0.0;
  p.motor_current_noise_A = 0.0;
  return p;
}

SensorModel::SensorModel(const SensorParams& p, uint64_t seed, uint64_t run)
    : p_(p),
      heading_(seed, run, "sensor:heading"),
      yaw_rate_(seed, run, "sensor:yaw-rate"),
      accel_(seed, run, "sensor:forward-accel"),
      position_(seed, run, "sensor:position"),
      speed_(seed, run, "sensor:speed"),
      wheels_(seed, run, "sensor:wheels"),
      currents_(seed, run, "sensor:motor-currents") {
  p_.Validate();
}

Measurement SensorModel::Sample(long k, double t, const TrueSignals& s) const {
  const auto kk = static_cast<uint64_t>(k);
  Measurement m;
  m.t_s = t;
  m.heading_rad =
      WrapAngle(s.heading_rad + p_.heading_bias_rad + p_.heading_noise_rad * heading_.Normal(kk));
  m.yaw_rate_rad_s =
      s.yaw_rate_rad_s + p_.yaw_rate_bias_rad_s + p_.yaw_rate_noise_rad_s * yaw_rate_.Normal(kk);
  m.forward_accel_m_s2 = s.forward_accel_m_s2 + p_.forward_accel_bias_m_s2 +
                         p_.forward_accel_noise_m_s2 * accel_.Normal(kk);
  m.x_m = s.x_m + p_.position_noise_m * position_.Normal(kk, 0);
  m.y_m = s.y_m + p_.position_noise_m * position_.Normal(kk, 1);
  m.speed_m_s = s.speed_m_s + p_.speed_noise_m_s * speed_.Normal(kk);
  for (int w = 0; w < 6; ++w)
    m.wheel_speed_rad_s[w] =
        s.wheel_speed_rad_s[w] +
        p_.wheel_speed_noise_rad_s * wheels_.Normal(kk * 3 + static_cast<uint64_t>(w / 2), w % 2);
  for (int w = 0; w < 6; ++w)
    m.motor_current_A[w] =
        s.motor_current_A[w] +
        p_.motor_current_noise_A * currents_.Normal(kk * 3 + static_cast<uint64_t>(w / 2), w % 2);
  return m;
}

}  // namespace roverhm
