#include "core/control/pid.h"

#include "core/config/validation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace roverhm {

void PidParams::Validate(const char* name) const {
  for (auto [f, v] : {std::pair<const char*, double>{"kp", kp}, {"ki", ki}, {"kd", kd}})
    if (!std::isfinite(v) || v < 0) ThrowInvalidField(name, f, v, "finite >= 0");
  if (!(derivative_filter_s >= 0) || !std::isfinite(derivative_filter_s))
    ThrowInvalidField(name, "derivative_filter_s", derivative_filter_s, "finite >= 0");
  if (!(output_min < output_max)) ThrowInvalidField(name, "output_min", output_min, "< output_max");
}

Pid::Pid(const PidParams& p) : p_(p) { p_.Validate("pid"); }

void Pid::Reset() {
  integral_ = prev_error_ = derivative_ = 0.0;
  first_ = true;
}

double Pid::Update(double e, double T) {
  if (first_) {
    derivative_ = 0.0;
    first_ = false;
  } else {
    derivative_ = (p_.derivative_filter_s * derivative_ + (e - prev_error_)) /
                  (p_.derivative_filter_s + T);
  }
  prev_error_ = e;
  return Output(e, T);
}

double Pid::Update(double e, double e_rate, double T) {
  // Same first-order filter, fed the measured rate instead of the sample difference / T.
  derivative_ = (p_.derivative_filter_s * derivative_ + T * e_rate) / (p_.derivative_filter_s + T);
  first_ = false;
  prev_error_ = e;
  return Output(e, T);
}

double Pid::Output(double e, double T) {
  const double trial_integral = integral_ + T * e;
  const double u_trial = p_.kp * e + p_.ki * trial_integral + p_.kd * derivative_;
  const bool windup = (u_trial > p_.output_max && e > 0) || (u_trial < p_.output_min && e < 0);
  if (!windup) integral_ = trial_integral;
  const double u = p_.kp * e + p_.ki * integral_ + p_.kd * derivative_;
  return std::clamp(u, p_.output_min, p_.output_max);
}

}  // namespace roverhm
