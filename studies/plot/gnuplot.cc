#include "studies/plot/gnuplot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "studies/io/atomic_file.h"

extern char** environ;

namespace roverhm {
namespace plot {

namespace {

// "#rrggbb" exactly (it is pasted into the script, so nothing else may pass).
bool IsHexColor(const std::string& c) {
  if (c.size() != 7 || c[0] != '#') return false;
  for (size_t i = 1; i < c.size(); ++i)
    if (!std::isxdigit(static_cast<unsigned char>(c[i]))) return false;
  return true;
}

// "<path>.tmp.<pid>", the naming of studies/io/atomic_file.cc, for gnuplot's own outputs.
std::string TemporarySibling(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

// Moves gnuplot's rendering `from` (a temporary) to `to` through WriteFileAtomically, after
// checking that it is complete: gnuplot does not always fail when its terminal's write does.
void Publish(const std::string& from, const std::string& to, const std::string& trailer) {
  std::string bytes;
  {
    std::ifstream in(from, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    bytes = os.str();
  }
  std::error_code ec;
  std::filesystem::remove(from, ec);
  const size_t end = bytes.find_last_not_of(" \n\r");
  const bool complete = end != std::string::npos && end + 1 >= trailer.size() &&
                        bytes.compare(end + 1 - trailer.size(), trailer.size(), trailer) == 0;
  if (!complete)
    throw std::runtime_error("cannot write '" + to + "': gnuplot's output is incomplete (" +
                             std::to_string(bytes.size()) + " bytes; disk full?)");
  WriteFileAtomically(to, bytes);
}

bool Plottable(double v, bool log_axis) { return std::isfinite(v) && (!log_axis || v > 0.0); }

// Number of plottable points of a series on its panel's axes.
size_t PlottablePoints(const Series& s, const Panel& p) {
  size_t n = 0;
  for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
    if (Plottable(s.x[i], p.log_x) && Plottable(s.y[i], p.log_y)) ++n;
  return n;
}

// The shortest text that reads back as exactly v (std::to_chars without a precision), as
// %.17g did with more digits and snprintf's format parsing, which dominated the cost of a
// plot with a terrain raster (docs/numerics.md §7.3).
std::string FormatDouble(double v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

bool HasRaster(const Panel& p) {
  return p.raster.nx > 0 && p.raster.ny > 0 &&
         p.raster.values.size() == static_cast<size_t>(p.raster.nx) * p.raster.ny;
}

std::string OneLine(std::string label) {
  std::replace_if(
      label.begin(), label.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return label;
}

std::string ShortNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", v);
  return buffer;
}

// Excursions of a series above a panel's clipping level: one per maximal run of consecutive
// plottable samples above y_max, with the run's first and last x and its peak (x, value).
struct Excursion {
  double x_first, x_last, x_peak, peak;
};
std::vector<Excursion> ClippedPeaks(const Series& s, const Panel& p) {
  std::vector<Excursion> runs;
  if (!p.mark_clipped || !std::isfinite(p.y_max) || p.log_y) return runs;
  bool inside = false;
  for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
    if (!Plottable(s.x[i], p.log_x) || !Plottable(s.y[i], false)) continue;
    if (s.y[i] > p.y_max) {
      if (!inside) runs.push_back({s.x[i], s.x[i], s.x[i], s.y[i]});
      Excursion& e = runs.back();
      e.x_last = s.x[i];
      if (s.y[i] > e.peak) {
        e.x_peak = s.x[i];
        e.peak = s.y[i];
      }
      inside = true;
    } else {
      inside = false;
    }
  }
  return runs;
}

// Vertical offset between the clipped-excursion bars of successive series, as a fraction of
// the y range (a 4 px bar on a ~350 px axis: 0.015 keeps neighbours just apart).
constexpr double kClipBarStep = 0.015;

// The lower end of a panel's y range, as far as the data file needs it (clip bars): the fixed
// y_min, else the smallest plottable y.
double AxisLow(const Panel& p) {
  if (std::isfinite(p.y_min)) return p.y_min;
  double low = INFINITY;
  for (const Series& s : p.series)
    for (double y : s.y)
      if (Plottable(y, p.log_y)) low = std::min(low, y);
  return std::isfinite(low) && low < p.y_max ? low : p.y_max - 1.0;
}

// The data file: per panel, its raster (if any) then, per series that has plottable points,
// one index block and, when the series is clipped, one block of its clipped peaks (x, y_max).
std::string MakeData(const Figure& figure) {
  std::ostringstream os;
  int block = 0;
  auto begin_block = [&](size_t p, const std::string& what) {
    if (block > 0) os << "\n\n";
    os << "# index " << block << ": panel " << p << ", " << OneLine(what) << "\n";
    ++block;
  };
  for (size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    if (HasRaster(panel)) {
      begin_block(p, "raster");
      const Raster& r = panel.raster;
      for (int j = 0; j < r.ny; ++j) {
        for (int i = 0; i < r.nx; ++i) {
          const double v = r.values[static_cast<size_t>(j) * r.nx + i];
          os << FormatDouble(r.x0 + i * r.dx) << ' ' << FormatDouble(r.y0 + j * r.dy) << ' '
             << (std::isfinite(v) ? FormatDouble(v) : std::string("NaN")) << '\n';
        }
        os << '\n';
      }
    }
    int clipped = 0;
    for (const Series& s : panel.series) {
      if (PlottablePoints(s, panel) == 0) continue;
      begin_block(p, s.label);
      for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
        if (Plottable(s.x[i], panel.log_x) && Plottable(s.y[i], panel.log_y))
          os << FormatDouble(s.x[i]) << ' ' << FormatDouble(s.y[i]) << '\n';
      const auto runs = ClippedPeaks(s, panel);
      if (runs.empty()) continue;
      // Where the series is above the top edge: a bar along it, and a triangle at each peak.
      // The k-th clipped series of the panel sits k bar widths lower, so bars do not hide
      // each other.
      const double level = panel.y_max - kClipBarStep * clipped++ * (panel.y_max - AxisLow(panel));
      begin_block(p, s.label + ", clipped excursions below the top edge");
      for (const Excursion& e : runs)
        os << FormatDouble(e.x_first) << ' ' << FormatDouble(level) << '\n'
           << FormatDouble(e.x_last) << ' ' << FormatDouble(level) << "\n\n";
      begin_block(p, s.label + ", clipped peaks");
      for (const Excursion& e : runs) os << FormatDouble(e.x_peak) << ' ' << FormatDouble(level) << '\n';
    }
  }
  os << '\n';
  return os.str();
}

// ---- layout: the pixel size of a panel's plot area, to choose tick steps ----
// Estimates for the Sans 10 terminals: line height, title, x tick labels + x label.
constexpr double kLineHeightPx = 15.0;
constexpr double kTitlePx = 28.0;
constexpr double kXAxisPx = 45.0;
constexpr double kKeySamplePx = 40.0;   // a key entry's line sample and its gaps
constexpr double kColorBoxPx = 90.0;    // a raster's colour bar with its labels
constexpr double kYLabelPx = 40.0;      // rotated y label and gaps, besides the tick labels

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Valid() const { return lo <= hi; }
};

// Number of key entries of a panel (series with data, markers, notes).
int KeyEntries(const Panel& p, size_t* widest_chars) {
  int n = 0;
  size_t widest = 0;
  auto add = [&](const std::string& text) {
    ++n;
    widest = std::max(widest, text.size());
  };
  for (const Series& s : p.series)
    if (PlottablePoints(s, p) > 0) add(s.label + " (clipped; peak 0.000)");
  for (const Marker& m : p.markers) add(m.label);
  for (const std::string& note : p.notes) add(note);
  *widest_chars = widest;
  return n;
}

// Key rows of a below-the-plot key in a panel cell width_px wide.
int KeyRowsBelow(const Panel& p, double width_px) {
  size_t widest = 0;
  const int n = KeyEntries(p, &widest);
  if (n == 0) return 0;
  const double entry_px = static_cast<double>(widest) * kCharWidthPx + kKeySamplePx;
  const int columns = std::max(1, static_cast<int>((width_px - 20.0) / entry_px));
  return (n + columns - 1) / columns;
}

// Ranges and tick steps in the script: 12 significant digits (0.05, not 0.050000000000000003).
std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.12g", v);
  return buffer;
}

std::string TickFormat(const Ticks& t) { return "'%." + std::to_string(t.decimals) + "f'"; }

// Axis settings (range, tics, format) of one panel.
std::string AxisCommands(const Figure& figure, const Panel& panel) {
  Range xr, yr;
  if (HasRaster(panel)) {
    const Raster& r = panel.raster;
    xr.Add(r.x0);
    xr.Add(r.x0 + (r.nx - 1) * r.dx);
    yr.Add(r.y0);
    yr.Add(r.y0 + (r.ny - 1) * r.dy);
  }
  for (const Series& s : panel.series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (Plottable(s.x[i], panel.log_x) && Plottable(s.y[i], panel.log_y)) {
        xr.Add(s.x[i]);
        yr.Add(s.y[i]);
      }
  for (const Marker& m : panel.markers) xr.Add(m.x);
  for (const TickLabel& t : panel.x_tick_labels) xr.Add(t.at);
  for (const TickLabel& t : panel.y_tick_labels) yr.Add(t.at);
  if (std::isfinite(panel.x_min)) xr.lo = panel.x_min;
  if (std::isfinite(panel.x_max)) xr.hi = panel.x_max;
  if (std::isfinite(panel.y_min)) yr.lo = panel.y_min;
  if (std::isfinite(panel.y_max)) yr.hi = panel.y_max;
  for (Range* r : {&xr, &yr}) {
    if (!r->Valid()) *r = Range{0.0, 1.0};
    if (r->hi - r->lo <= 1e-12 * std::max(1.0, std::abs(r->lo))) {
      const double pad = std::max(1.0, std::abs(r->lo) * 0.1);
      r->lo -= pad;
      r->hi += pad;
    }
  }
  // Plot area: the panel cell less title, x axis, key rows below, y labels, colour bar.
  const double cell_w = figure.panel_width_px, cell_h = figure.panel_height_px;
  const int key_rows = panel.key == KeyPlacement::kBelow ? KeyRowsBelow(panel, cell_w) : 0;
  double h = cell_h - kTitlePx - kXAxisPx - (key_rows > 0 ? key_rows * kLineHeightPx + 8.0 : 0.0);
  h = std::max(h, 60.0);
  Ticks yt = ChooseTicks(yr.lo, yr.hi, h, false);
  const int y_chars = panel.log_y ? 5 : TickLabelChars(yr.lo, yr.hi, yt);
  double w = cell_w - kYLabelPx - y_chars * kCharWidthPx - 20.0 - (HasRaster(panel) ? kColorBoxPx : 0.0);
  w = std::max(w, 60.0);
  const bool extend_x = panel.equal_axes;
  if (panel.equal_axes && !panel.log_x && !panel.log_y) {
    // size ratio -1: one scale for both axes, the tighter one.
    const double ppu = std::min(w / (xr.hi - xr.lo), h / (yr.hi - yr.lo));
    w = ppu * (xr.hi - xr.lo);
    h = ppu * (yr.hi - yr.lo);
    yt = ChooseTicks(yr.lo, yr.hi, h, false);
  }
  std::ostringstream os;
  auto extend = [](Range r, const Ticks& t, bool fixed_lo, bool fixed_hi) {
    if (!fixed_lo) r.lo = std::floor(r.lo / t.step + 1e-9) * t.step;
    if (!fixed_hi) r.hi = std::ceil(r.hi / t.step - 1e-9) * t.step;
    return r;
  };
  if (!panel.y_tick_labels.empty()) {
    os << "set yrange [" << Number(yr.lo) << ":" << Number(yr.hi) << "]\nset ytics (";
    for (size_t i = 0; i < panel.y_tick_labels.size(); ++i)
      os << (i ? ", " : "") << QuoteGnuplotString(panel.y_tick_labels[i].text) << " "
         << Number(panel.y_tick_labels[i].at);
    os << ")\n";
  } else if (!panel.log_y) {
    // Extending to whole ticks changes the span a little: choose again on the final range.
    Range e = extend(yr, yt, std::isfinite(panel.y_min), std::isfinite(panel.y_max));
    yt = ChooseTicks(e.lo, e.hi, h * (e.hi - e.lo) / (yr.hi - yr.lo), false);
    e = extend(yr, yt, std::isfinite(panel.y_min), std::isfinite(panel.y_max));
    os << "set yrange [" << Number(e.lo) << ":" << Number(e.hi) << "]\n"
       << "set ytics " << Number(yt.step) << "\nset format y " << TickFormat(yt) << "\n";
  } else {
    os << "set ytics autofreq\nset format y '%.0e'\n";
  }
  if (!panel.x_tick_labels.empty()) {
    os << "set xrange [" << Number(xr.lo) << ":" << Number(xr.hi) << "]\nset xtics (";
    for (size_t i = 0; i < panel.x_tick_labels.size(); ++i)
      os << (i ? ", " : "") << QuoteGnuplotString(panel.x_tick_labels[i].text) << " "
         << Number(panel.x_tick_labels[i].at);
    os << ")\n";
  } else if (!panel.log_x) {
    const Ticks xt = ChooseTicks(xr.lo, xr.hi, w, true);
    const Range e = extend_x ? extend(xr, xt, std::isfinite(panel.x_min), std::isfinite(panel.x_max)) : xr;
    os << "set xrange [" << Number(e.lo) << ":" << Number(e.hi) << "]\n"
       << "set xtics " << Number(xt.step) << "\nset format x " << TickFormat(xt) << "\n";
  } else {
    os << "set xtics autofreq\nset format x '%.0e'\n";
  }
  return os.str();
}

std::string KeyCommand(KeyPlacement k) {
  switch (k) {
    case KeyPlacement::kBelow:
      return "set key on below center horizontal Left reverse noautotitle samplen 3 nobox noopaque height 1\n";
    case KeyPlacement::kTopLeft:
      return "set key on inside left top vertical Left reverse noautotitle samplen 3 opaque box\n";
    case KeyPlacement::kTopRight:
      return "set key on inside right top vertical Left reverse noautotitle samplen 3 opaque box\n";
    case KeyPlacement::kBottomLeft:
      return "set key on inside left bottom vertical Left reverse noautotitle samplen 3 opaque box\n";
    case KeyPlacement::kBottomRight:
      return "set key on inside right bottom vertical Left reverse noautotitle samplen 3 opaque box\n";
    case KeyPlacement::kNone:
      break;
  }
  return "set key off\n";
}

std::string MakeBody(const Figure& figure, const std::string& data_path) {
  std::ostringstream os;
  const int count = static_cast<int>(figure.panels.size());
  const int columns = figure.columns > 0 ? std::min(figure.columns, count) : count;
  const int rows = (count + columns - 1) / columns;
  const bool multiplot = count > 1 || !figure.title.empty();
  if (multiplot) {
    os << "set multiplot layout " << rows << "," << columns;
    if (!figure.title.empty()) os << " title " << QuoteGnuplotString(figure.title);
    os << "\n";
  }
  int block = 0;
  for (const Panel& panel : figure.panels) {
    os << "unset logscale\nunset label\nunset arrow\nset xrange [*:*]\nset yrange [*:*]\n";
    if (panel.log_x) os << "set logscale x 10\n";
    if (panel.log_y) os << "set logscale y 10\n";
    os << AxisCommands(figure, panel);
    os << "set title " << QuoteGnuplotString(panel.title) << "\n";
    os << "set xlabel " << QuoteGnuplotString(panel.x_label) << "\n";
    os << "set ylabel " << QuoteGnuplotString(panel.y_label) << "\n";
    os << "set grid\n" << KeyCommand(panel.key);
    os << (panel.equal_axes ? "set size ratio -1\n" : "set size noratio\n");
    std::vector<std::string> clauses;
    if (HasRaster(panel)) {
      const Raster& r = panel.raster;
      os << (r.palette == Raster::Palette::kHeat
                 ? "set palette defined (0 '#30123b', 0.35 '#2f6fb0', 0.65 '#3fb68a', 1 '#f9e721')\n"
                 : "set palette defined (0 '#3b2a1a', 0.5 '#b0885a', 1 '#f3e3c3')\n")
         << "set cblabel " << QuoteGnuplotString(r.label) << "\n";
      if (std::isfinite(r.value_min) || std::isfinite(r.value_max))
        os << "set cbrange [" << (std::isfinite(r.value_min) ? Number(r.value_min) : std::string("*"))
           << ":" << (std::isfinite(r.value_max) ? Number(r.value_max) : std::string("*")) << "]\n";
      else
        os << "set cbrange [*:*]\n";
      if (r.cell_labels.size() == r.values.size()) {
        int label = 1;
        for (int j = 0; j < r.ny; ++j)
          for (int i = 0; i < r.nx; ++i) {
            const std::string& text = r.cell_labels[static_cast<size_t>(j) * r.nx + i];
            if (text.empty()) continue;
            os << "set label " << label++ << " " << QuoteGnuplotString(text) << " at "
               << Number(r.x0 + i * r.dx) << "," << Number(r.y0 + j * r.dy)
               << " center front textcolor rgb '#000000' boxed\n";
          }
        if (label > 1) os << "set style textbox opaque fillcolor rgb '#ffffff' noborder\n";
      }
      // A heat map is drawn as filled boxes (gnuplot's image needs a grid of at least 2 x 2,
      // and a cell without a value stays blank); a height map as an image.
      clauses.push_back(
          QuoteGnuplotString(data_path) + " index " + std::to_string(block) +
          (r.palette == Raster::Palette::kHeat
               ? " using 1:2:(" + Number(0.5 * std::abs(r.dx)) + "):(" + Number(0.5 * std::abs(r.dy)) +
                     "):3 with boxxyerror fillcolor palette fillstyle solid 1.0 noborder notitle"
               : std::string(" using 1:2:3 with image notitle")));
      ++block;
    }
    for (const Series& s : panel.series) {
      if (PlottablePoints(s, panel) == 0) continue;
      const char* with =
          s.steps ? "steps" : (s.line && s.points ? "linespoints" : (s.line ? "lines" : "points"));
      const double point_size = s.point_size > 0 ? s.point_size : 0.8;
      std::string style = std::string(" using 1:2 with ") + with +
                          (s.points && !s.steps ? " pointsize " + ShortNumber(point_size) : std::string());
      const std::string color = IsHexColor(s.color) ? " linecolor rgb '" + s.color + "'" : "";
      style += color;
      style += s.dashed ? " dashtype 2" : " dashtype 1";
      if (s.point_type > 0) style += " pointtype " + std::to_string(s.point_type);
      const auto runs = ClippedPeaks(s, panel);
      std::string title = s.label;
      if (!runs.empty()) {
        double peak = runs.front().peak;
        for (const Excursion& e : runs) peak = std::max(peak, e.peak);
        title += " (clipped; peak " + ShortNumber(peak) + ")";
      }
      clauses.push_back(QuoteGnuplotString(data_path) + " index " + std::to_string(block) + style +
                        " title " + QuoteGnuplotString(title));
      ++block;
      if (runs.empty()) continue;
      clauses.push_back(QuoteGnuplotString(data_path) + " index " + std::to_string(block) +
                        " using 1:2 with lines linewidth 4" + color + " notitle");
      ++block;
      clauses.push_back(QuoteGnuplotString(data_path) + " index " + std::to_string(block) +
                        " using 1:2 with points pointtype 9 pointsize 1.4" + color + " notitle");
      ++block;
    }
    if (clauses.empty()) {
      // Keep the layout: an empty frame that says so.
      os << "unset logscale\nset xrange [0:1]\nset yrange [0:1]\nset xtics autofreq\n"
            "set ytics autofreq\nset format x '% g'\nset format y '% g'\n"
            "set label 1 'no plottable data' at graph 0.5,0.5 center\n"
            "plot 2 notitle\n";
      continue;
    }
    int arrow = 1;
    for (const Marker& m : panel.markers) {
      if (!std::isfinite(m.x)) continue;
      const std::string color = IsHexColor(m.color) ? m.color : std::string("#000000");
      const std::string style = " linecolor rgb '" + color + "' dashtype " +
                                std::to_string(std::max(1, m.dash_type)) + " linewidth 1.5";
      os << "set arrow " << arrow++ << " from " << Number(m.x) << ", graph 0 to " << Number(m.x)
         << ", graph 1 nohead front" << style << "\n";
      clauses.push_back("keyentry with lines" + style + " title " + QuoteGnuplotString(m.label));
    }
    for (const std::string& note : panel.notes)
      clauses.push_back("keyentry with lines linecolor bgnd title " + QuoteGnuplotString(note));
    os << "plot ";
    for (size_t i = 0; i < clauses.size(); ++i) os << (i ? ", \\\n     " : "") << clauses[i];
    os << "\n";
  }
  if (multiplot) os << "unset multiplot\n";
  return os.str();
}

std::string ReadTail(const std::filesystem::path& path, size_t max_chars) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  if (s.size() > max_chars) s = "..." + s.substr(s.size() - max_chars);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// Runs `gnuplot script` without a shell, stdout+stderr to log. Returns "" or an error text.
std::string RunGnuplot(const std::string& script, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program = "gnuplot";
  std::string script_arg = script;
  char* argv[] = {program.data(), script_arg.data(), nullptr};
  pid_t pid = 0;
  const int spawn_error = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) return std::string("cannot start gnuplot: ") + std::strerror(spawn_error);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return std::string("waitpid(gnuplot) failed: ") + std::strerror(errno);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  std::ostringstream os;
  if (WIFEXITED(status))
    os << "gnuplot exited with status " << WEXITSTATUS(status);
  else
    os << "gnuplot was killed by signal " << WTERMSIG(status);
  const std::string tail = ReadTail(log, 600);
  if (!tail.empty()) os << ": " << tail;
  return os.str();
}

}  // namespace

int TickLabelChars(double lo, double hi, const Ticks& ticks) {
  int widest = 1;
  for (double v : {lo, hi, std::floor(lo / ticks.step) * ticks.step, std::ceil(hi / ticks.step) * ticks.step}) {
    if (!std::isfinite(v)) continue;
    char buffer[64];
    const int n = std::snprintf(buffer, sizeof(buffer), "%.*f", ticks.decimals, v);
    widest = std::max(widest, n);
  }
  return widest;
}

Ticks ChooseTicks(double lo, double hi, double length_px, bool horizontal) {
  Ticks t;
  const double span = hi - lo;
  if (!(span > 0) || !std::isfinite(span) || !(length_px > 0)) return t;
  const double px_per_unit = length_px / span;
  // Start one decade below the step that would give one tick per 4 px and walk up the
  // 1-2-2.5-5 ladder until the spacing fits the labels.
  const double first_exponent = std::floor(std::log10(4.0 / px_per_unit)) - 1.0;
  static const double kMantissa[] = {1.0, 2.0, 2.5, 5.0};
  for (int decade = 0; decade < 40; ++decade) {
    const double base = std::pow(10.0, first_exponent + decade);
    for (double m : kMantissa) {
      Ticks c;
      c.step = m * base;
      // Decimals the step needs: 0.25 -> 2, 2.5 -> 1, 20 -> 0.
      const double exponent = std::floor(std::log10(c.step) + 1e-9);
      c.decimals = std::max(0, static_cast<int>(-exponent) + (m == 2.5 ? 1 : 0));
      const double need_px =
          horizontal ? (TickLabelChars(lo, hi, c) + kTickGapChars) * kCharWidthPx : kMinVerticalTickSpacingPx;
      if (c.step * px_per_unit >= need_px) return c;
    }
  }
  t.step = span;
  return t;
}

bool GnuplotAvailable() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string QuoteGnuplotString(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "''";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += ' ';
    } else {
      out += c;
    }
  }
  out += "'";
  return out;
}

std::string MakeGnuplotScript(const Figure& figure, const std::string& data_path,
                              const std::string& png_path, const std::string& svg_path) {
  const int count = std::max<int>(1, static_cast<int>(figure.panels.size()));
  const int columns = figure.columns > 0 ? std::min(figure.columns, count) : count;
  const int rows = (count + columns - 1) / columns;
  const int width = figure.panel_width_px * columns;
  const int height = figure.panel_height_px * rows + (figure.title.empty() ? 0 : 40);
  const std::string body = MakeBody(figure, data_path);
  std::ostringstream os;
  os << "# Generated by roverhm (studies/plot/gnuplot.cc); run: gnuplot <this file>\n";
  os << "set terminal pngcairo size " << width << "," << height << " noenhanced font 'Sans,10'\n";
  os << "set output " << QuoteGnuplotString(png_path) << "\n";
  os << body;
  os << "set terminal svg size " << width << "," << height
     << " noenhanced dynamic font 'Sans,10'\n";
  os << "set output " << QuoteGnuplotString(svg_path) << "\n";
  os << body;
  os << "unset output\n";
  return os.str();
}

RenderReport RenderFigure(const Figure& figure, const std::string& output_stem) {
  RenderReport report;
  if (figure.panels.empty()) {
    report.message = "RenderFigure: figure has no panels";
    return report;
  }
  if (figure.panel_width_px <= 0 || figure.panel_height_px <= 0) {
    report.message = "RenderFigure: panel size must be positive";
    return report;
  }
  const std::string data = output_stem + ".dat";
  const std::string script = output_stem + ".gp";
  const std::string png = output_stem + ".png";
  const std::string svg = output_stem + ".svg";
  const std::string png_tmp = TemporarySibling(png);
  const std::string svg_tmp = TemporarySibling(svg);
  {
    const std::filesystem::path parent = std::filesystem::path(output_stem).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    WriteFileAtomically(data, MakeData(figure));
    report.data_path = data;
    // The kept script names the final files; the one run renders into temporaries.
    WriteFileAtomically(script, MakeGnuplotScript(figure, data, png, svg));
    report.script_path = script;
    if (!GnuplotAvailable()) {
      report.message =
          "gnuplot not found on PATH (install gnuplot-nox); data and script written to " + data +
          " and " + script;
      return report;
    }
    const std::string run_script = TemporarySibling(script);
    WriteFileAtomically(run_script, MakeGnuplotScript(figure, data, png_tmp, svg_tmp));
    const std::string log = output_stem + ".gnuplot.log";
    const std::string error = RunGnuplot(run_script, log);
    std::error_code ec;
    std::filesystem::remove(run_script, ec);
    if (!error.empty()) {
      std::filesystem::remove(png_tmp, ec);
      std::filesystem::remove(svg_tmp, ec);
      report.message = error + " (log: " + log + ")";
      return report;
    }
    std::filesystem::remove(log, ec);
    try {
      Publish(png_tmp, png, std::string("IEND\xae\x42\x60\x82", 8));
      report.png_path = png;
      Publish(svg_tmp, svg, "</svg>");
    } catch (...) {
      std::filesystem::remove(png_tmp, ec);
      std::filesystem::remove(svg_tmp, ec);
      throw;
    }
    report.svg_path = svg;
    report.ok = true;
  }
  return report;
}

}  // namespace plot
}  // namespace roverhm
