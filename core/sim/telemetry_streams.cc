#include "core/sim/telemetry_streams.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace roverhm {

namespace {


std::string MessageAt(const std::string& source, const TelemetryStream& s, size_t m) {
  return source + ": " + s.label + ": message " + std::to_string(m + 1) + " (t = " + LogSeconds(s.t_s[m]) + ")";
}

void CheckStream(const TelemetryStream& s, const std::string& source) {
  if (s.columns.size() != s.units.size() || s.values.size() != s.t_s.size() * s.columns.size())
    throw std::logic_error("TelemetryStream " + s.label + ": columns, units and values do not fit");
  if (s.t_s.empty()) throw std::invalid_argument(source + ": " + s.label + ": no messages");
  for (size_t m = 0; m < s.Messages(); ++m) {
    if (!std::isfinite(s.t_s[m]))
      throw std::invalid_argument(source + ": " + s.label + ": message " + std::to_string(m + 1) +
                                  ": time is not finite");
    if (m > 0 && !(s.t_s[m] > s.t_s[m - 1]))
      throw std::invalid_argument(MessageAt(source, s, m) + ": time is not after the previous message's " +
                                  LogSeconds(s.t_s[m - 1]) + " (a stream's times must increase strictly)");
    for (size_t c = 0; c < s.columns.size(); ++c)
      if (!std::isfinite(s.Value(m, c)))
        throw std::invalid_argument(MessageAt(source, s, m) + ": " + s.columns[c] + " is " +
                                    (std::isnan(s.Value(m, c)) ? "NaN" : "infinite") +
                                    " (the monitor does not interpolate missing values)");
  }
}

// The clock's grid from its message `start` on, with MakeLogGrid's messages naming the stream.
LogGrid ClockGrid(const TelemetryStream& clock, size_t start, const TelemetryLogOptions& o,
                  const std::string& source) {
  const std::vector<double> t(clock.t_s.begin() + static_cast<long>(start), clock.t_s.end());
  std::string label = source + ": " + clock.label + " (the log's clock; row r is its message ";
  label += start == 0 ? "r)" : std::to_string(start) + " + r)";
  return MakeLogGrid(t, o, label, "time");
}

}  // namespace

MergedTelemetry MergeTelemetryStreams(const std::vector<TelemetryStream>& streams, size_t clock,
                                      const TelemetryLogOptions& o, const std::string& source) {
  o.Validate();
  if (clock >= streams.size()) throw std::logic_error("MergeTelemetryStreams: no clock stream");
  std::set<std::string> names = {"t"};
  for (const TelemetryStream& s : streams) {
    for (const std::string& c : s.columns)
      if (!names.insert(c).second) throw std::logic_error("MergeTelemetryStreams: column '" + c + "' twice");
    CheckStream(s, source);
  }
  const TelemetryStream& c = streams[clock];

  // Instants of every stream on the grid from clock message `start` (as doubles: a message far
  // from t_0 is far, not an overflow); rows kept; repeated while the first row is not usable.
  size_t start = 0;
  LogGrid g;
  std::vector<uint8_t> keep;
  std::vector<std::vector<double>> instants(streams.size());
  MergedTelemetry out;
  for (;;) {
    g = ClockGrid(c, start, o, source);
    const double t0 = c.t_s[start], period = g.log_period_s;
    const long rows = static_cast<long>(g.k.size());
    // The instant at which every stream has delivered a message.
    double need = 0;
    size_t latest = clock;
    for (size_t i = 0; i < streams.size(); ++i) {
      if (i == clock) continue;
      instants[i].resize(streams[i].Messages());
      for (size_t m = 0; m < streams[i].Messages(); ++m)
        instants[i][m] = std::round((streams[i].t_s[m] - t0) / period);
      if (instants[i][0] > need) {
        need = instants[i][0];
        latest = i;
      }
    }
    long first = 0;
    while (first < rows && static_cast<double>(g.k[static_cast<size_t>(first)]) < need) ++first;
    if (first == rows)
      throw std::invalid_argument(source + ": " + streams[latest].label + ": its first message (t = " +
                                  LogSeconds(streams[latest].t_s[0]) + ") is after the last message of the clock, " +
                                  c.label + " (t = " + LogSeconds(c.t_s.back()) + "): the streams do not overlap");
    if (first > 0) {
      start += static_cast<size_t>(first);
      continue;
    }
    // Gaps of the other streams remove the clock rows strictly between; a stream that ended
    // more than gap_s before a row removes that row and every later one.
    keep.assign(static_cast<size_t>(rows), 1);
    out.stream_gaps.clear();
    long cut = rows;  // first row removed at the end
    std::vector<std::string> end_warnings;
    for (size_t i = 0; i < streams.size(); ++i) {
      if (i == clock) continue;
      const TelemetryStream& s = streams[i];
      const std::vector<double>& k = instants[i];
      for (size_t m = 1; m < s.Messages(); ++m) {
        const double a = k[m - 1], b = k[m];
        if (b <= 0 || a >= static_cast<double>(g.k.back())) continue;  // outside the rows
        if (!((b - a) * g.period_s > o.gap_s * (1 + 1e-9))) continue;
        if (s.t_s[m] - s.t_s[m - 1] > o.max_gap_s) {
          std::ostringstream os;
          os << MessageAt(source, s, m) << ": gap of " << LogSeconds(s.t_s[m] - s.t_s[m - 1])
             << " after the previous message is longer than log.max_gap_s = " << o.max_gap_s
             << " s: the monitor cannot bridge it (split the bag at the gap, or raise log.max_gap_s)";
          throw std::invalid_argument(os.str());
        }
        StreamGap gap;
        gap.stream = s.label;
        gap.t_before_s = s.t_s[m - 1];
        gap.t_after_s = s.t_s[m];
        for (long r = 0; r < rows; ++r) {
          const double kr = static_cast<double>(g.k[static_cast<size_t>(r)]);
          if (kr > a && kr < b && keep[static_cast<size_t>(r)]) {
            keep[static_cast<size_t>(r)] = 0;
            ++gap.rows_removed;
          }
        }
        if (gap.rows_removed > 0) out.stream_gaps.push_back(gap);
      }
      const double last = k.back();
      for (long r = 0; r < cut; ++r) {
        if (!((static_cast<double>(g.k[static_cast<size_t>(r)]) - last) * g.period_s > o.gap_s * (1 + 1e-9))) continue;
        if (r == 0)
          throw std::invalid_argument(source + ": " + s.label + ": its last message (t = " + LogSeconds(s.t_s.back()) +
                                      ") is more than log.gap_s before the clock's first message used, " + c.label +
                                      " (t = " + LogSeconds(c.t_s[start]) + "): the streams do not overlap");
        cut = r;
        std::ostringstream os;
        os << source << ": " << s.label << " ends at t = " << LogSeconds(s.t_s.back()) << ", before the clock's last "
           << "message (t = " << LogSeconds(c.t_s.back()) << "): the log is cut at t = "
           << LogSeconds(c.t_s[start + static_cast<size_t>(r)]);
        end_warnings.push_back(os.str());
        break;
      }
    }
    if (!keep[0]) {  // a gap of some stream covers the first row: start after it
      long r = 0;
      while (r < rows && !keep[static_cast<size_t>(r)]) ++r;
      if (r == rows)
        throw std::invalid_argument(source + ": every row of the clock, " + c.label + ", falls in a gap of another stream");
      start += static_cast<size_t>(r);
      continue;
    }
    out.removed_trailing_rows = 0;
    for (long r = cut; r < rows; ++r) {
      out.removed_trailing_rows += keep[static_cast<size_t>(r)];
      keep[static_cast<size_t>(r)] = 0;
    }
    if (out.removed_trailing_rows > 0 && !end_warnings.empty()) out.warnings.push_back(end_warnings.back());
    break;
  }
  out.skipped_leading_rows = static_cast<long>(start);

  // The rows: the clock's message, and each other stream's newest message on or before the
  // row's instant.
  TimeSeries& series = out.series;
  series.AddColumn("t", "s");
  for (const TelemetryStream& s : streams)
    for (size_t j = 0; j < s.columns.size(); ++j) series.AddColumn(s.columns[j], s.units[j]);
  long kept = 0;
  for (uint8_t f : keep) kept += f;
  series.ReserveRows(kept);
  std::vector<size_t> at(streams.size(), 0);
  std::vector<double> kept_t;
  kept_t.reserve(static_cast<size_t>(kept));
  for (size_t r = 0; r < keep.size(); ++r) {
    if (!keep[r]) continue;
    const double kr = static_cast<double>(g.k[r]);
    double* row = series.AppendRow();
    row[0] = c.t_s[start + r];
    kept_t.push_back(row[0]);
    int col = 1;
    for (size_t i = 0; i < streams.size(); ++i) {
      const TelemetryStream& s = streams[i];
      size_t m = start + r;
      if (i != clock) {
        while (at[i] + 1 < s.Messages() && instants[i][at[i] + 1] <= kr) ++at[i];
        m = at[i];
      }
      for (size_t j = 0; j < s.columns.size(); ++j) row[col++] = s.Value(m, j);
    }
  }
  // The rows left must still form a log: removed rows may have joined the clock's own gaps into
  // one longer than max_gap_s.
  MakeLogGrid(kept_t, o, source + ": " + c.label + " (the log's clock, after the other streams' gaps)", "time");
  for (const TelemetryStream& s : streams) out.streams.push_back({s.label, static_cast<long>(s.Messages())});
  return out;
}

}  // namespace roverhm
