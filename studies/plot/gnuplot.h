// Gnuplot: render line plots to PNG and SVG through the `gnuplot` program.
//
// A Figure is one or more Panels (drawn side by side / in a grid with `set multiplot layout`),
// each with a title, axis labels, optional log10 axes and a list of Series (x, y) drawn as
// lines with points. RenderFigure writes, next to the requested output stem,
//   <stem>.dat   the data, one gnuplot "index" block per series (two blank lines between),
//   <stem>.gp    the script (kept so a figure can be restyled by hand),
//   <stem>.png   pngcairo rendering,   <stem>.svg   SVG rendering,
// each atomically (studies/io/atomic_file.h for the text files; gnuplot renders into
// "<file>.tmp.<pid>" temporaries that are renamed into place once it has succeeded).
//
// Reading at a glance:
//   * the key (legend) sits below the panel or inside one of its corners (Panel::key), never
//     beside it, so a panel's width is its plot's;
//   * linear axes get their tick step from the axis range and the panel's size in pixels
//     (ChooseTicks): the smallest 1-2-2.5-5 x 10^k step whose labels, printed with just the
//     decimals the step needs, leave a gap between neighbours (no "80100120140");
//   * vertical Markers (fault onset, first alarm) are drawn across the panel and named in the
//     key, notes add key lines without a sample ("static: no alarm");
//   * a fixed y range (Panel::y_min/y_max) can clip spikes; with mark_clipped every excursion
//     of a series above y_max is marked by a filled triangle on the top edge at its peak and the
//     series' key entry gives the largest clipped value, so a 5 deg threshold stays readable
//     next to 180 deg spikes without hiding that they happened;
//   * a categorical x axis names its ticks (Panel::x_tick_labels).
//
// Safety: gnuplot is started with posix_spawnp and an argument vector (no shell), so paths
// and labels are never interpreted by /bin/sh. Inside the script every path and label is a
// single-quoted gnuplot string — gnuplot performs no backquote (command) substitution or
// escape processing in single quotes — with ' doubled and control characters replaced by
// spaces; the terminals use `noenhanced` so ^ _ @ & { } in labels print literally.
// Points with a non-finite coordinate, or a non-positive one on a log axis, are left out
// (gnuplot would warn about, or misplace, them).
//
// Every file goes through studies/io/atomic_file.h: gnuplot renders into temporaries, which are
// read back, checked complete (a PNG ends with its IEND chunk, an SVG with </svg>) and written
// atomically to their names. A file that cannot be written fully (disk full, I/O error, a
// target that is not a regular file) throws (std::runtime_error or OutputRefusedError: the
// command fails, exit code 2 or 3). A missing gnuplot or a failing script is a value: ok =
// false with a message naming the cause (the data and script are written, so the plot can be
// made later by `gnuplot <stem>.gp`).
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace roverhm {
namespace plot {

struct Series {
  std::string label;
  std::vector<double> x, y;  // same length
  std::string color;         // "#rrggbb", or empty for gnuplot's cycle (anything else ignored)
  bool dashed = false;       // dashed line instead of solid
  int point_type = 0;        // gnuplot point type, 0 = automatic
  bool line = true;          // draw the connecting line
  bool points = true;        // draw point markers (off for dense time series)
  double point_size = 0.8;   // gnuplot pointsize, > 0
  bool steps = false;        // staircase (y_i holds until x_{i+1}: empirical CDFs), no points
};

// Where a panel's key (legend) goes: below the plot (the default: it never covers data), inside
// a corner (where the data leave room, e.g. the lower right of an ROC plot), or nowhere.
enum class KeyPlacement { kBelow, kTopLeft, kTopRight, kBottomLeft, kBottomRight, kNone };

// A vertical line at x across the whole panel (fault onset, first alarm), named in the key.
struct Marker {
  double x = 0;
  std::string label;   // key entry
  std::string color;   // "#rrggbb", or empty for black
  int dash_type = 2;   // gnuplot dashtype: 1 solid, 2 dashed, 3 dotted, 4 dash-dot
};

// A named tick of a categorical x axis.
struct TickLabel {
  double at = 0;
  std::string text;
};

// A regular grid of values drawn as a colour image under the series (terrain height maps):
// value(i, j) at (x0 + i dx, y0 + j dy), stored row by row in j (values[j * nx + i]).
struct Raster {
  double x0 = 0, dx = 1, y0 = 0, dy = 1;
  int nx = 0, ny = 0;
  std::vector<double> values;  // nx * ny, non-finite = not drawn
  std::string label;           // colour-bar label
  // Colour scale: kTerrain (brown, height maps) or kHeat (dark blue = low … yellow = high,
  // heat maps of a study's cells); fixed bounds (NaN = the data's), e.g. to share one scale
  // between the panels of a figure.
  enum class Palette { kTerrain, kHeat } palette = Palette::kTerrain;
  double value_min = NAN, value_max = NAN;
  // Text printed at each cell's centre (nx * ny in the order of values; empty = none), e.g.
  // the value a heat-map cell stands for.
  std::vector<std::string> cell_labels;
};

struct Panel {
  std::string title;
  std::string x_label, y_label;
  bool log_x = false, log_y = false;
  bool equal_axes = false;     // same scale on x and y (maps)
  std::vector<Series> series;
  Raster raster;               // drawn first when nx, ny > 0
  KeyPlacement key = KeyPlacement::kBelow;
  // Fixed axis bounds; NaN = from the data (x: the data's extent; y and map axes: extended to
  // the enclosing ticks). Linear axes only.
  double x_min = NAN, x_max = NAN, y_min = NAN, y_max = NAN;
  bool mark_clipped = false;             // with a finite y_max: mark excursions above it
  std::vector<Marker> markers;
  std::vector<std::string> notes;        // key lines without a sample
  std::vector<TickLabel> x_tick_labels;  // replaces the numeric x ticks when non-empty
  std::vector<TickLabel> y_tick_labels;  // replaces the numeric y ticks when non-empty
};

struct Figure {
  std::string title;          // overall title (multiplot title), may be empty
  std::vector<Panel> panels;  // at least one
  int columns = 0;            // panels per row; 0 = all in one row
  int panel_width_px = 640;   // size of one panel, > 0
  int panel_height_px = 480;
};

struct RenderReport {
  bool ok = false;
  std::string message;                                     // why not, when !ok
  std::string data_path, script_path, png_path, svg_path;  // files actually written
};

// Tick step and label decimals of a linear axis showing [lo, hi] on length_px pixels.
// Horizontal axes need each step to span the widest label plus a gap of kTickGapChars
// characters (kCharWidthPx each, Sans 10); vertical axes need kMinVerticalTickSpacingPx.
struct Ticks {
  double step = 1;
  int decimals = 0;  // printf "%.<decimals>f"
};
constexpr double kCharWidthPx = 7.0;
constexpr double kTickGapChars = 1.5;
constexpr double kMinVerticalTickSpacingPx = 28.0;
Ticks ChooseTicks(double lo, double hi, double length_px, bool horizontal);

// Width in characters of the widest tick label of [lo, hi] printed with `ticks`.
int TickLabelChars(double lo, double hi, const Ticks& ticks);

// True when an executable `gnuplot` is on PATH.
bool GnuplotAvailable();

// The script text for `figure` reading data from data_path and writing png_path/svg_path
// (exposed for tests).
std::string MakeGnuplotScript(const Figure& figure, const std::string& data_path,
                              const std::string& png_path, const std::string& svg_path);

// Quotes s as a gnuplot single-quoted string literal (see the top comment).
std::string QuoteGnuplotString(const std::string& s);

// Writes <stem>.dat, <stem>.gp and renders <stem>.png and <stem>.svg.
RenderReport RenderFigure(const Figure& figure, const std::string& output_stem);

}  // namespace plot
}  // namespace roverhm
