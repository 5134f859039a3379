#include "core/sim/time_series.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <limits>
#include <stdexcept>

namespace roverhm {

int TimeSeries::AddColumn(const std::string& name, const std::string& unit) {
  if (Find(name) >= 0) throw std::logic_error("TimeSeries: duplicate column " + name);
  if (!data_.empty()) throw std::logic_error("TimeSeries: columns must be added before rows");
  names_.push_back(name);
  units_.push_back(unit);
  return static_cast<int>(names_.size()) - 1;
}

int TimeSeries::Find(const std::string& name) const {
  for (size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

double* TimeSeries::AppendRow() {
  data_.resize(data_.size() + cols(), std::numeric_limits<double>::quiet_NaN());
  return data_.data() + data_.size() - cols();
}

std::vector<double> TimeSeries::Column(const std::string& name) const {
  const int c = Find(name);
  if (c < 0) throw std::invalid_argument("TimeSeries: no column '" + name + "'");
  std::vector<double> v(RowCount());
  for (long r = 0; r < RowCount(); ++r) v[r] = At(r, c);
  return v;
}

std::string TimeSeries::ToCsv() const {
  std::string s;
  for (size_t i = 0; i < cols(); ++i) {
    s += (i ? "," : "") + names_[i];
    if (!units_[i].empty()) s += " [" + units_[i] + "]";
  }
  s += "\n";
  // std::to_chars(general, 9) is printf's %.9g without the locale and format parsing (the
  // text is identical, "nan" and "inf" included); it was 9 % of a `run` as snprintf.
  s.reserve(s.size() + static_cast<size_t>(RowCount()) * cols() * 12);
  char buf[40];
  for (long r = 0; r < RowCount(); ++r) {
    for (size_t c = 0; c < cols(); ++c) {
      if (c) s += ',';
      const auto res = std::to_chars(buf, buf + sizeof buf, At(r, static_cast<int>(c)),
                                     std::chars_format::general, 9);
      s.append(buf, res.ptr);
    }
    s += '\n';
  }
  return s;
}

namespace {

// Fields of one CSV line, spaces around each trimmed, '\r' dropped.
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string cur;
  auto push = [&] {
    const size_t b = cur.find_first_not_of(' ');
    const size_t e = cur.find_last_not_of(' ');
    fields.push_back(b == std::string::npos ? std::string() : cur.substr(b, e - b + 1));
    cur.clear();
  };
  for (char ch : line) {
    if (ch == ',') push();
    else if (ch != '\r') cur += ch;
  }
  push();
  return fields;
}

std::string Where(const std::string& source, long line) {
  return source + ": line " + std::to_string(line);
}

}  // namespace

TimeSeries TimeSeries::FromCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  TimeSeries ts;
  if (!std::getline(in, line) || SplitFields(line) == std::vector<std::string>{""})
    throw std::invalid_argument(source + ": empty file (expected a CSV header \"name [unit],...\")");
  const std::vector<std::string> header = SplitFields(line);
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string& h = header[i];
    const size_t b = h.find(" [");
    const bool has_unit = b != std::string::npos && h.back() == ']';
    const std::string name = has_unit ? h.substr(0, b) : h;
    if (name.empty())
      throw std::invalid_argument(Where(source, 1) + ", column " + std::to_string(i + 1) +
                                  ": empty column name (expected \"name [unit]\" or \"name\")");
    if (ts.Find(name) >= 0)
      throw std::invalid_argument(Where(source, 1) + ": duplicate column '" + name + "'");
    ts.AddColumn(name, has_unit ? h.substr(b + 2, h.size() - b - 3) : "");
  }
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = SplitFields(line);
    if (static_cast<int>(f.size()) != ts.ColumnCount()) {
      const size_t first = std::min(f.size(), static_cast<size_t>(ts.ColumnCount()));
      const std::string what = f.size() < static_cast<size_t>(ts.ColumnCount())
                                   ? "missing from column '" + ts.names()[first] + "' on"
                                   : "extra after the last column '" + ts.names().back() + "'";
      throw std::invalid_argument(Where(source, n) + ": " + std::to_string(f.size()) +
                                  " fields, the header has " + std::to_string(ts.ColumnCount()) +
                                  " (" + what + ")");
    }
    double* row = ts.AppendRow();
    for (size_t i = 0; i < f.size(); ++i) {
      const std::string at = Where(source, n) + ", column '" + ts.names()[i] + "'";
      if (f[i].empty())
        throw std::invalid_argument(at + ": empty cell (expected a number; nan marks a missing value)");
      char* end = nullptr;
      row[i] = std::strtod(f[i].c_str(), &end);
      if (end == f[i].c_str() || *end != '\0')
        throw std::invalid_argument(at + ": '" + f[i] + "' is not a number");
    }
  }
  return ts;
}

TimeSeries TimeSeries::LoadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return FromCsv(ss.str(), path);
}

}  // namespace roverhm
