// TimeSeries: named, unit-carrying columns of per-sample values (one row per sample instant),
// the in-memory form of timeseries.csv. A mission's columns are the signal schema
// (core/sim/signals.h); the Signal overloads read them by id. A telemetry log read with
// FromCsv may hold any subset of them (or other columns).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "core/sim/signals.h"

namespace roverhm {

class TimeSeries {
 public:
  // Adds a column; returns its index. Names must be unique.
  int AddColumn(const std::string& name, const std::string& unit);
  int ColumnCount() const { return static_cast<int>(names_.size()); }
  long RowCount() const { return cols() ? static_cast<long>(data_.size() / cols()) : 0; }
  int Find(const std::string& name) const;  // -1 if absent

  // Capacity for `rows` rows of the current columns (AppendRow then does not reallocate).
  void ReserveRows(long rows) { data_.reserve(static_cast<size_t>(std::max(rows, 0L)) * cols()); }
  // Appends a row of NaNs and returns a pointer to fill (valid until the next AppendRow).
  double* AppendRow();
  double At(long row, int col) const { return data_[row * cols() + col]; }
  std::vector<double> Column(const std::string& name) const;  // throws if absent
  // The column of a schema signal (per-wheel signals: of one wheel); throws if absent.
  int Find(Signal s) const { return Find(ColumnName(s)); }
  std::vector<double> Column(Signal s) const { return Column(ColumnName(s)); }
  std::vector<double> Column(Signal s, Wheel w) const { return Column(ColumnName(s, w)); }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::string>& units() const { return units_; }

  // CSV with a header "name [unit]" (unitless: "name") and %.9g values ("nan", "inf" for
  // non-finite ones).
  std::string ToCsv() const;
  // Inverse of ToCsv (telemetry logs in the same layout: header "name [unit]" or "name",
  // comma-separated numbers; spaces around a cell are ignored; blank lines are skipped; "nan"
  // marks a missing value). Throws std::invalid_argument naming the source, the line and the
  // column: an empty or duplicate header name, a row with the wrong number of fields, an
  // empty cell, a cell that is not a number (quoting the text found).
  static TimeSeries FromCsv(const std::string& text, const std::string& source_name);
  static TimeSeries LoadCsv(const std::string& path);

 private:
  size_t cols() const { return names_.size(); }
  std::vector<std::string> names_, units_;
  std::vector<double> data_;
};

}  // namespace roverhm
