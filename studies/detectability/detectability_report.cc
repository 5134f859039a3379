#include "studies/detectability/detectability_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/config/number_text.h"
#include "core/monitor/detection_metrics.h"
#include "studies/io/finite_output.h"
#include "studies/io/atomic_file.h"
#include "studies/plot/gnuplot.h"

namespace roverhm {

namespace {

std::string Short(double v) {
  if (!std::isfinite(v)) return "nan";
  if (std::abs(v) < 1e-12) v = 0;  // a Wilson bound of 0 computed as 5.6e-17
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

std::string Percent(double v) {
  if (!std::isfinite(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, "%.0f %%", 100.0 * v);
  return b;
}

// Unit suffix as printed after a number: "°", "°/s", "" (fractions).
std::string Suffix(const FaultSweep& f) {
  if (f.Unit() == "deg") return "°";
  if (f.Unit() == "deg/s") return "°/s";
  return "";
}

std::string UnitName(const FaultSweep& f) {
  if (f.type == FaultType::kMotorDegradation) return "fraction of torque lost";
  if (f.type == FaultType::kFriction) return "fractional friction increase";
  if (f.type == FaultType::kMotorFailure) return "detection probability";
  return f.Unit();
}

const char* StatusName(const CellAnswer& c, const FaultSweep& f) {
  if (!f.has_magnitude) return "probability";
  if (c.bisection.status == BisectionResult::Status::kAboveBracket) return "above-bracket";
  return c.bisection.at_floor ? "at-floor" : "found";
}

// The cell's answer as text: "1.2°", "<= 0.05°", "> 20°", "35 %".
std::string AnswerText(const CellAnswer& c, const FaultSweep& f) {
  if (!f.has_magnitude) return Percent(c.probability.rate());
  if (c.bisection.status == BisectionResult::Status::kAboveBracket) return "> " + Short(f.hi) + Suffix(f);
  return (c.bisection.at_floor ? "<= " : "") + Short(c.bisection.magnitude) + Suffix(f);
}

std::string Interval(const CellAnswer& c, const FaultSweep& f) {
  if (!f.has_magnitude) {
    const WilsonInterval ci = WilsonScoreInterval(c.probability.k, c.probability.n);
    return c.probability.n ? "[" + Short(ci.lower) + ", " + Short(ci.upper) + "]" : "–";
  }
  if (c.bisection.status == BisectionResult::Status::kAboveBracket) return "(" + Short(f.hi) + ", ∞)";
  return "(" + Short(c.bisection.lower) + ", " + Short(c.bisection.magnitude) + "]";
}

std::string Evaluations(const CellAnswer& c) {
  std::string s;
  for (const NodeEvaluation& e : c.evaluations) {
    if (!s.empty()) s += "; ";
    if (std::isfinite(e.magnitude)) s += Short(e.magnitude) + ": ";
    s += std::to_string(e.detected.k) + "/" + std::to_string(e.detected.n);
  }
  return s;
}

std::vector<const CellAnswer*> CellsOf(const DetectabilityResult& r, int fault, AlarmFamily fam, int window) {
  std::vector<const CellAnswer*> out;
  for (const CellAnswer& c : r.cells)
    if (c.fault == fault && c.family == fam && c.window == window) out.push_back(&c);
  return out;
}

std::string Rate(const Count& c) {
  if (c.n == 0) return "–";
  const WilsonInterval ci = WilsonScoreInterval(c.k, c.n);
  return Short(c.rate()) + " [" + Short(ci.lower) + ", " + Short(ci.upper) + "] (" + std::to_string(c.k) + "/" +
         std::to_string(c.n) + ")";
}

// "within 1 s: 1.2° on straight (0.8–1.2° over 4 cells), 2.5° on serpentine (…)"
std::string WindowAnswer(const DetectabilitySpec& spec, const DetectabilityResult& r, int fault, AlarmFamily fam,
                         int window) {
  const FaultSweep& f = spec.faults[static_cast<size_t>(fault)];
  std::string line = "within " + RoundTripText(spec.windows_s[static_cast<size_t>(window)]) + " s: ";
  bool first = true;
  for (MissionKind mission : spec.missions) {
    std::vector<const CellAnswer*> cells;
    for (const CellAnswer* c : CellsOf(r, fault, fam, window))
      if (spec.settings[static_cast<size_t>(c->setting)].mission == mission) cells.push_back(c);
    if (cells.empty()) continue;
    line += first ? "" : ", ";
    first = false;
    const std::string n = std::to_string(cells.size());
    if (!f.has_magnitude) {
      Count pooled;
      double lo = INFINITY, hi = -INFINITY;
      for (const CellAnswer* c : cells) {
        pooled.k += c->probability.k;
        pooled.n += c->probability.n;
        if (c->probability.n) {
          lo = std::min(lo, c->probability.rate());
          hi = std::max(hi, c->probability.rate());
        }
      }
      line += Percent(pooled.rate()) + " of runs on " + ToString(mission);
      if (cells.size() > 1 && std::isfinite(lo) && lo != hi)
        line += " (" + Percent(lo) + "–" + Percent(hi) + " over " + n + " cells)";
      continue;
    }
    long above = 0;
    bool floor = false;
    double lo = INFINITY, hi = -INFINITY;
    for (const CellAnswer* c : cells) {
      if (c->bisection.status == BisectionResult::Status::kAboveBracket) {
        ++above;
        continue;
      }
      floor = floor || c->bisection.at_floor;
      lo = std::min(lo, c->bisection.magnitude);
      hi = std::max(hi, c->bisection.magnitude);
    }
    if (above > 0) {
      line += "> " + Short(f.hi) + Suffix(f) + " on " + ToString(mission) + " (not detected at the bracket's top in " +
              std::to_string(above) + " of " + n + " cells";
      if (above < static_cast<long>(cells.size())) line += "; " + Short(lo) + "–" + Short(hi) + Suffix(f) + " in the others";
      line += ")";
    } else {
      line += Short(hi) + Suffix(f) + " on " + ToString(mission);
      if (cells.size() > 1 && lo != hi)
        line += " (" + Short(lo) + "–" + Short(hi) + Suffix(f) + " over " + n + " cells" +
                (floor ? "; some at the bracket floor" : "") + ")";
      else if (cells.size() > 1)
        line += std::string(" (all ") + n + " cells" + (floor ? ", at the bracket floor: may be smaller" : "") + ")";
      else if (floor) line += " (at the bracket floor: may be smaller)";
    }
  }
  return line;
}

}  // namespace

std::vector<std::string> DetectabilityAnswers(const DetectabilitySpec& spec, const DetectabilityResult& r) {
  std::vector<std::string> lines;
  for (AlarmFamily fam : kAlarmFamilies)
    for (size_t fi = 0; fi < spec.faults.size(); ++fi) {
      const FaultSweep& f = spec.faults[fi];
      std::string line = f.Name() + " (" + ToString(fam) + " alarms";
      if (IsWheelFault(f.type)) line += std::string(", ") + WheelName(f.wheel) + " wheel";
      line += f.has_magnitude ? "; smallest magnitude detected in >= " + Percent(spec.probability) + " of runs): "
                              : "; detection probability): ";
      for (size_t w = 0; w < spec.windows_s.size(); ++w)
        line += (w ? "; " : "") + WindowAnswer(spec, r, static_cast<int>(fi), fam, static_cast<int>(w));
      lines.push_back(line);
    }
  return lines;
}

std::string DetectabilityMarkdown(const DetectabilitySpec& spec, const DetectabilityResult& r,
                                  const std::string& title) {
  std::ostringstream os;
  os << "# " << title << "\n\n";
  os << "Study `" << spec.source << "` (seed " << spec.seed << "): " << spec.runs
     << " Monte Carlo runs per evaluated magnitude and per fault-free setting; target probability p* = "
     << RoundTripText(spec.probability) << "; windows";
  for (double w : spec.windows_s) os << " " << RoundTripText(w) << " s";
  os << "; log-spaced bisection, " << spec.bisection_steps << " steps after the check of the bracket's top ("
     << 1 + spec.bisection_steps << " evaluations per cell at most); " << spec.settings.size()
     << " settings (onset × mission × roughness). A run is detected when its first alarm is at or after the onset "
        "and within the window, and it raised no alarm before the onset; alarm = any monitor column named alarm_* "
        "(adaptive) or static_alarm_* (static) while monitor_active = 1. The answer is the smallest evaluated "
        "magnitude with P >= p*; the interval (L, U] holds the magnitude where P crosses p*.\n\n";
  os << "Runs stored: " << r.stored_runs << " (" << r.failed_runs << " not ok, left out of every rate); "
     << "sum of per-run wall time " << Short(r.stored_wall_s) << " s. This invocation: " << r.executed
     << " runs in " << Short(r.wall_s) << " s wall, " << r.rounds << " rounds.\n\n";
  os << "## Answers\n\n";
  for (const std::string& line : DetectabilityAnswers(spec, r)) os << "* " << line << "\n";
  os << "\n## Fault-free level per setting (the false-alarm rate the answers are held at)\n\n"
     << "| mission | onset [s] | roughness [m] | alarms | runs | false alarm before onset [95 %] (k/n) |";
  for (double w : spec.windows_s) os << " P(\"detected\" within " << RoundTripText(w) << " s), no fault |";
  os << "\n|---|---|---|---|---|---|";
  for (size_t w = 0; w < spec.windows_s.size(); ++w) os << "---|";
  os << "\n";
  for (size_t s = 0; s < spec.settings.size(); ++s)
    for (AlarmFamily fam : kAlarmFamilies) {
      const Setting& st = spec.settings[s];
      const FaultFreeLevel& l = r.fault_free.at({static_cast<int>(s), fam});
      os << "| " << ToString(st.mission) << " | " << RoundTripText(st.onset_s) << " | " << RoundTripText(st.roughness_m)
         << " | " << ToString(fam) << " | " << l.runs << (l.failed ? " (" + std::to_string(l.failed) + " not ok)" : "")
         << " | " << Rate(l.false_alarm) << " |";
      for (const Count& c : l.chance_detection) os << " " << Percent(c.rate()) << " |";
      os << "\n";
    }
  for (size_t fi = 0; fi < spec.faults.size(); ++fi) {
    const FaultSweep& f = spec.faults[fi];
    os << "\n## " << f.Name() << " (" << UnitName(f);
    if (f.has_magnitude) os << "; bracket [" << RoundTripText(f.lo) << ", " << RoundTripText(f.hi) << "]";
    if (IsWheelFault(f.type)) os << "; " << WheelName(f.wheel) << " wheel";
    os << ")\n\n| mission | onset [s] | roughness [m] | alarms | window [s] | "
       << (f.has_magnitude ? "minimum magnitude | interval | evaluations (magnitude: detected/ok runs) |"
                           : "detection probability | 95 % interval | detected/ok runs |")
       << "\n|---|---|---|---|---|---|---|---|\n";
    for (const CellAnswer& c : r.cells) {
      if (c.fault != static_cast<int>(fi)) continue;
      const Setting& st = spec.settings[static_cast<size_t>(c.setting)];
      os << "| " << ToString(st.mission) << " | " << RoundTripText(st.onset_s) << " | " << RoundTripText(st.roughness_m)
         << " | " << ToString(c.family) << " | " << RoundTripText(spec.windows_s[static_cast<size_t>(c.window)]) << " | "
         << AnswerText(c, f) << " | " << Interval(c, f) << " | " << Evaluations(c) << " |\n";
    }
  }
  return os.str();
}

std::string DetectabilityCsv(const DetectabilitySpec& spec, const DetectabilityResult& r) {
  std::ostringstream os;
  os << "fault,unit,wheel,mission,onset_s,roughness_m,alarms,window_s,status,min_magnitude,lower,bracket_lo,"
        "bracket_hi,detected,ok_runs,probability,fault_free_runs,fault_free_false_alarm_rate,"
        "fault_free_chance_detection,evaluations\n";
  for (const CellAnswer& c : r.cells) {
    const FaultSweep& f = spec.faults[static_cast<size_t>(c.fault)];
    const Setting& st = spec.settings[static_cast<size_t>(c.setting)];
    const FaultFreeLevel& l = r.fault_free.at({c.setting, c.family});
    const bool found = f.has_magnitude && c.bisection.status == BisectionResult::Status::kFound;
    os << f.Name() << "," << f.Unit() << "," << (IsWheelFault(f.type) ? WheelName(f.wheel) : "") << ","
       << ToString(st.mission) << "," << RoundTripText(st.onset_s) << "," << RoundTripText(st.roughness_m) << ","
       << ToString(c.family) << "," << RoundTripText(spec.windows_s[static_cast<size_t>(c.window)]) << ","
       << StatusName(c, f) << "," << (found ? RoundTripText(c.bisection.magnitude) : "") << ","
       << (found ? RoundTripText(c.bisection.lower) : "") << ","
       << (f.has_magnitude ? RoundTripText(f.lo) : "") << "," << (f.has_magnitude ? RoundTripText(f.hi) : "") << ","
       << (f.has_magnitude ? "" : std::to_string(c.probability.k)) << ","
       << (f.has_magnitude ? "" : std::to_string(c.probability.n)) << ","
       << (f.has_magnitude ? "" : RoundTripText(c.probability.rate())) << "," << l.runs << ","
       << RoundTripText(l.false_alarm.rate()) << ","
       << RoundTripText(l.chance_detection[static_cast<size_t>(c.window)].rate()) << ",\"" << Evaluations(c)
       << "\"\n";
  }
  return os.str();
}

nlohmann::json DetectabilityJson(const DetectabilitySpec& spec, const DetectabilityResult& r) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j;
  j["source"] = spec.source;
  j["seed"] = spec.seed;
  j["runs_per_evaluation"] = spec.runs;
  j["probability"] = spec.probability;
  j["windows_s"] = spec.windows_s;
  j["bisection_steps"] = spec.bisection_steps;
  j["answers"] = DetectabilityAnswers(spec, r);
  j["cost"] = {{"stored_runs", r.stored_runs}, {"failed_runs", r.failed_runs},
               {"stored_wall_s_sum", r.stored_wall_s}, {"executed", r.executed},
               {"wall_s", r.wall_s}, {"rounds", r.rounds}};
  nlohmann::json ff = nlohmann::json::array();
  for (const auto& [key, l] : r.fault_free) {
    const Setting& st = spec.settings[static_cast<size_t>(key.first)];
    nlohmann::json chance = nlohmann::json::array();
    for (size_t w = 0; w < spec.windows_s.size(); ++w)
      chance.push_back({{"window_s", spec.windows_s[w]}, {"k", l.chance_detection[w].k}, {"n", l.chance_detection[w].n}});
    ff.push_back({{"mission", ToString(st.mission)}, {"onset_s", st.onset_s}, {"roughness_m", st.roughness_m},
                  {"alarms", ToString(key.second)}, {"runs", l.runs}, {"failed", l.failed},
                  {"false_alarm", {{"k", l.false_alarm.k}, {"n", l.false_alarm.n}}}, {"chance_detection", chance}});
  }
  j["fault_free"] = ff;
  nlohmann::json cells = nlohmann::json::array();
  for (const CellAnswer& c : r.cells) {
    const FaultSweep& f = spec.faults[static_cast<size_t>(c.fault)];
    const Setting& st = spec.settings[static_cast<size_t>(c.setting)];
    nlohmann::json e = {{"fault", f.Name()}, {"unit", f.Unit()}, {"mission", ToString(st.mission)},
                        {"onset_s", st.onset_s}, {"roughness_m", st.roughness_m}, {"alarms", ToString(c.family)},
                        {"window_s", spec.windows_s[static_cast<size_t>(c.window)]}, {"status", StatusName(c, f)}};
    if (IsWheelFault(f.type)) e["wheel"] = WheelName(f.wheel);
    if (f.has_magnitude) {
      e["bracket"] = {f.lo, f.hi};
      const bool found = c.bisection.status == BisectionResult::Status::kFound;
      e["min_magnitude"] = found ? num(c.bisection.magnitude) : nlohmann::json();
      e["lower"] = found ? num(c.bisection.lower) : nlohmann::json();
    } else {
      e["detected"] = c.probability.k;
      e["ok_runs"] = c.probability.n;
    }
    nlohmann::json ev = nlohmann::json::array();
    for (const NodeEvaluation& n : c.evaluations)
      ev.push_back({{"node", n.node}, {"magnitude", num(n.magnitude)}, {"detected", n.detected.k}, {"ok_runs", n.detected.n}});
    e["evaluations"] = ev;
    cells.push_back(e);
  }
  j["cells"] = cells;
  return j;
}

void WriteDetectabilityReport(const DetectabilitySpec& spec, const DetectabilityResult& r,
                              const Provenance& provenance, const std::string& dir, const std::string& title) {
  WriteFileAtomically(dir + "/summary.md", DetectabilityMarkdown(spec, r, title) + "\n" + provenance.ToMarkdown());
  WriteFileAtomically(dir + "/summary.csv", DetectabilityCsv(spec, r));
  nlohmann::json js = DetectabilityJson(spec, r);
  js["provenance"] = provenance.ToJson();
  WriteJsonAtomically(dir + "/summary.json", js);
  const size_t no = spec.onsets_s.size(), nr = spec.roughness_m.size();
  for (size_t fi = 0; fi < spec.faults.size(); ++fi) {
    const FaultSweep& f = spec.faults[fi];
    plot::Figure fig;
    fig.title = title + ": " + f.Name() + (f.has_magnitude ? " — minimum magnitude detected in >= " +
                                                                 Percent(spec.probability) + " of runs"
                                                           : " — detection probability");
    fig.columns = static_cast<int>(spec.windows_s.size() * spec.missions.size());
    fig.panel_width_px = 420;
    fig.panel_height_px = 340;
    for (AlarmFamily fam : kAlarmFamilies)
      for (size_t w = 0; w < spec.windows_s.size(); ++w)
        for (MissionKind mission : spec.missions) {
          plot::Panel p;
          p.title = std::string(ToString(fam)) + " alarms, within " + RoundTripText(spec.windows_s[w]) + " s, " +
                    ToString(mission);
          p.x_label = "fault onset [s]";
          p.y_label = "terrain roughness (fBm RMS) [m]";
          p.key = plot::KeyPlacement::kNone;
          plot::Raster& ra = p.raster;
          ra.palette = plot::Raster::Palette::kHeat;
          ra.nx = static_cast<int>(no);
          ra.ny = static_cast<int>(nr);
          ra.values.assign(no * nr, NAN);
          ra.cell_labels.assign(no * nr, "");
          if (f.has_magnitude) {
            ra.label = "log10 magnitude" + (f.Unit().empty() ? std::string() : " [" + f.Unit() + "]");
            ra.value_min = std::log10(f.lo);
            ra.value_max = std::log10(f.hi);
          } else {
            ra.label = "detection probability";
            ra.value_min = 0;
            ra.value_max = 1;
          }
          for (const CellAnswer* c : CellsOf(r, static_cast<int>(fi), fam, static_cast<int>(w))) {
            const Setting& st = spec.settings[static_cast<size_t>(c->setting)];
            if (st.mission != mission) continue;
            const size_t i = static_cast<size_t>(
                std::find(spec.onsets_s.begin(), spec.onsets_s.end(), st.onset_s) - spec.onsets_s.begin());
            const size_t jr = static_cast<size_t>(
                std::find(spec.roughness_m.begin(), spec.roughness_m.end(), st.roughness_m) - spec.roughness_m.begin());
            const size_t k = jr * no + i;
            if (!f.has_magnitude) {
              ra.values[k] = c->probability.rate();
            } else if (c->bisection.status == BisectionResult::Status::kFound) {
              ra.values[k] = std::log10(c->bisection.magnitude);
            }
            std::string text = AnswerText(*c, f);
            // The plot's labels are plain text: "°" may be missing from a font, so spell it.
            for (std::string from : {std::string("°/s"), std::string("°")}) {
              const std::string to = from == "°" ? " deg" : " deg/s";
              for (size_t pos; (pos = text.find(from)) != std::string::npos;) text.replace(pos, from.size(), to);
            }
            ra.cell_labels[k] = text;
          }
          for (size_t i = 0; i < no; ++i)
            p.x_tick_labels.push_back({static_cast<double>(i), RoundTripText(spec.onsets_s[i])});
          for (size_t jr = 0; jr < nr; ++jr)
            p.y_tick_labels.push_back({static_cast<double>(jr), RoundTripText(spec.roughness_m[jr])});
          p.x_min = -0.5;
          p.x_max = static_cast<double>(no) - 0.5;
          p.y_min = -0.5;
          p.y_max = static_cast<double>(nr) - 0.5;
          fig.panels.push_back(p);
        }
    const std::string stem = "map_" + f.Name();
    const plot::RenderReport rr = plot::RenderFigure(fig, dir + "/" + stem);
    if (!rr.ok) std::fprintf(stderr, "detectability: %s not rendered: %s\n", stem.c_str(), rr.message.c_str());
  }
}

}  // namespace roverhm
