#include "studies/detectability/bisection.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/config/number_text.h"

namespace roverhm {

void BisectionOptions::Validate() const {
  if (!(std::isfinite(lo) && lo > 0))
    throw std::invalid_argument("bracket lower end = " + RoundTripText(lo) + " is invalid (must be > 0: log spacing)");
  if (!(std::isfinite(hi) && hi > lo))
    throw std::invalid_argument("bracket upper end = " + RoundTripText(hi) + " is invalid (must be > the lower end " +
                                RoundTripText(lo) + ")");
  if (steps < 1 || steps > kMaxBisectionSteps)
    throw std::invalid_argument("bisection steps = " + std::to_string(steps) + " is invalid (allowed 1 … " +
                                std::to_string(kMaxBisectionSteps) + ")");
  if (!(probability > 0 && probability <= 1))
    throw std::invalid_argument("probability = " + RoundTripText(probability) + " is invalid (allowed (0, 1])");
}

double BisectionNodeMagnitude(double lo, double hi, int node) {
  if (node <= 0) return hi;
  int depth = 0;  // node ∈ [2^(depth−1), 2^depth)
  while ((1 << depth) <= node) ++depth;
  const int k = 2 * (node - (1 << (depth - 1))) + 1;  // odd position on the 2^depth grid
  const double q = static_cast<double>(k) / static_cast<double>(1 << depth);
  return std::exp(std::log(lo) + q * (std::log(hi) - std::log(lo)));
}

LogBisection::LogBisection(const BisectionOptions& options) : o_(options) {
  o_.Validate();
  result_.lower = o_.lo;
  result_.magnitude = NAN;
}

void LogBisection::Report(double probability) {
  if (done_) throw std::logic_error("LogBisection::Report after the bisection is done");
  BisectionEvaluation e;
  e.node = node_;
  e.magnitude = NextMagnitude();
  e.probability = probability;
  e.met = probability >= o_.probability;  // NaN: not met
  result_.evaluations.push_back(e);
  if (node_ == 0) {
    if (!e.met) {
      result_.status = BisectionResult::Status::kAboveBracket;
      done_ = true;
      return;
    }
    result_.status = BisectionResult::Status::kFound;
    result_.magnitude = o_.hi;
  } else {
    // The evaluated midpoint is position 2·lo_pos_+1 of the grid one level finer.
    const int mid = 2 * lo_pos_ + 1;
    lo_pos_ *= 2;
    hi_pos_ *= 2;
    ++step_;
    if (e.met) {
      hi_pos_ = mid;
      result_.magnitude = e.magnitude;
    } else {
      lo_pos_ = mid;
      result_.lower = e.magnitude;
    }
  }
  if (step_ >= o_.steps) {
    done_ = true;
    result_.at_floor = lo_pos_ == 0;
    return;
  }
  // Next midpoint: position 2·lo_pos_+1 on the 2^(step_+1) grid → node 2^step_ + lo_pos_.
  node_ = (1 << step_) + lo_pos_;
}

std::string BisectionResult::BriefReport() const {
  std::ostringstream os;
  os.precision(3);
  if (status == Status::kAboveBracket) {
    os << "> " << (evaluations.empty() ? NAN : evaluations.front().magnitude);
    return os.str();
  }
  if (at_floor) os << "<= " << magnitude;
  else os << magnitude << " (in (" << lower << ", " << magnitude << "])";
  os << ", " << evaluations.size() << " evaluations";
  return os.str();
}

BisectionResult BisectMinimumMagnitude(const BisectionOptions& options,
                                       const std::function<double(double)>& probability_at) {
  LogBisection b(options);
  while (!b.done()) b.Report(probability_at(b.NextMagnitude()));
  return b.result();
}

}  // namespace roverhm
