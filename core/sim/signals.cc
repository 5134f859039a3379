#include "core/sim/signals.h"

#include <stdexcept>

namespace roverhm {

const char* ToString(SignalBlock block) {
  switch (block) {
    case SignalBlock::kRover: return "rover";
    case SignalBlock::kObserver: return "observer";
    case SignalBlock::kMonitor: return "monitor";
  }
  return "?";
}

std::string ColumnName(Signal s) {
  const SignalSpec& spec = Spec(s);
  if (spec.per_wheel)
    throw std::logic_error(std::string("ColumnName: signal '") + spec.name +
                           "' is per wheel; name the wheel");
  return spec.name;
}

std::string ColumnName(Signal s, int wheel_index) {
  const SignalSpec& spec = Spec(s);
  if (!spec.per_wheel)
    throw std::logic_error(std::string("ColumnName: signal '") + spec.name +
                           "' is not per wheel");
  return std::string(spec.name) + "_" + WheelName(wheel_index);
}

std::vector<SignalColumn> SignalColumns(bool observer, bool monitor) {
  std::vector<SignalColumn> cols;
  for (const SignalSpec& spec : kSignals) {
    if ((spec.block == SignalBlock::kObserver && !observer) ||
        (spec.block == SignalBlock::kMonitor && !monitor))
      continue;
    if (spec.per_wheel) {
      for (int w = 0; w < kWheelCount; ++w)
        cols.push_back({spec.id, w, ColumnName(spec.id, w), spec.unit});
    } else {
      cols.push_back({spec.id, -1, spec.name, spec.unit});
    }
  }
  return cols;
}

std::string SignalTableMarkdown() {
  std::string s = "| column | unit | block | meaning |\n|---|---|---|---|\n";
  for (const SignalSpec& spec : kSignals) {
    const std::string name = spec.per_wheel ? std::string(spec.name) + "_<wheel>" : spec.name;
    const std::string unit = *spec.unit ? spec.unit : "–";
    std::string meaning;  // a '|' inside a cell must be escaped
    for (const char* c = spec.meaning; *c; ++c)
      meaning += *c == '|' ? std::string("\\|") : std::string(1, *c);
    s += "| `" + name + "` | " + unit + " | " + ToString(spec.block) + " | " + meaning + " |\n";
  }
  return s;
}

ResidualSignals ResidualSignalsOf(int c) {
  using S = Signal;
  const ResidualChannel ch = ChannelAt(c);
  if (c < 0 || c >= kResidualChannelCount)
    throw std::out_of_range("ResidualSignalsOf: residual channel " + std::to_string(c));
  switch (ch.family) {
    case ResidualFamily::kHeading:
      return {S::kHeadingResidual, S::kHeadingThreshold, S::kHeadingAlarm, S::kHeadingStaticAlarm};
    case ResidualFamily::kVelocity:
      return {S::kVelocityResidual, S::kVelocityThreshold, S::kVelocityAlarm, S::kVelocityStaticAlarm};
    case ResidualFamily::kWheelSpeed:
      return {S::kWheelSpeedResidual, S::kWheelSpeedThreshold, S::kWheelSpeedAlarm,
              S::kWheelSpeedStaticAlarm, ch.index};
    case ResidualFamily::kMotorCurrent:
      return {S::kMotorCurrentResidual, S::kMotorCurrentThreshold, S::kMotorCurrentAlarm,
              S::kMotorCurrentStaticAlarm, ch.index};
    case ResidualFamily::kEffort:
      if (ch.index == 0)
        return {S::kEffortResidualLeft, S::kEffortThresholdLeft, S::kEffortAlarmLeft,
                S::kEffortStaticAlarmLeft};
      return {S::kEffortResidualRight, S::kEffortThresholdRight, S::kEffortAlarmRight,
              S::kEffortStaticAlarmRight};
  }
  throw std::out_of_range("ResidualSignalsOf: residual channel " + std::to_string(c));
}

}  // namespace roverhm
