#include "studies/io/finite_output.h"

#include <cmath>
#include <sstream>

#include "core/sim/signals.h"
#include "studies/io/atomic_file.h"
#include "studies/io/exit_codes.h"

namespace roverhm {

namespace {

void Walk(const nlohmann::json& j, const std::string& path, const std::string& what) {
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (!std::isfinite(v))
      throw WorkFailedError(what + ": " + (path.empty() ? std::string("the value") : path) + " is " +
                            (std::isnan(v) ? "NaN" : "infinite") + " (a number is required; not written)");
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) Walk(it.value(), path.empty() ? it.key() : path + "." + it.key(), what);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) Walk(j[i], path + "[" + std::to_string(i) + "]", what);
  }
}

}  // namespace

void RequireFiniteComputedColumns(const TimeSeries& series, const std::string& what) {
  const int t_col = series.Find(Signal::kTime);
  for (const SignalColumn& c : SignalColumns(true, true)) {
    if (Spec(c.signal).block == SignalBlock::kRover) continue;
    const int col = series.Find(c.name);
    if (col < 0) continue;
    for (long r = 0; r < series.RowCount(); ++r) {
      const double v = series.At(r, col);
      if (std::isfinite(v)) continue;
      std::ostringstream os;
      os << what << ": column '" << c.name << "' is " << (std::isnan(v) ? "NaN" : "infinite");
      if (t_col >= 0) os << " at t = " << series.At(r, t_col) << " s";
      os << " (row " << r + 1 << "): a parameter outside the range where this signal is defined, or an "
         << "overflow; no output written";
      throw WorkFailedError(os.str());
    }
  }
}

void RequireFiniteJson(const nlohmann::json& j, const std::string& what) { Walk(j, "", what); }

void WriteJsonAtomically(const std::string& path, const nlohmann::json& j) {
  RequireFiniteJson(j, path);
  WriteFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace roverhm
