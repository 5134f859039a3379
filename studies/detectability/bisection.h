// Log-spaced bisection for the smallest fault magnitude that a detector catches with a target
// probability: the core of `roverhm detectability`, a pure function of a callback
// "detection probability at magnitude m", so it is testable without simulation.
//
// Assumption: the detection probability P(m) is non-decreasing in m on the bracket [lo, hi]
// (a larger fault is no harder to see). With target p* and K steps:
//
//   1. evaluate P(hi); if P(hi) < p*: no magnitude in the bracket is detected (kAboveBracket).
//   2. L = lo (taken as failing, not evaluated), U = hi;
//      K times: m = √(L·U) (the midpoint in log m); if P(m) ≥ p* then U = m else L = m.
//   3. the answer is U, the smallest magnitude evaluated that met p*; the threshold m* with
//      P(m*) = p* lies in (L, U], whose width is U/L = (hi/lo)^(1/2^K) in ratio.
// `at_floor` says that every evaluated midpoint met p* (L is still lo, never evaluated): the
// true threshold may lie below lo, and the answer reads "≤ U".
//
// Evaluations: 1 + K. Each evaluation point is a node of a binary tree over log m, named by an
// integer (0 = hi; the midpoint of step d at the odd position k of the 2^d grid is node
// 2^(d−1) + (k−1)/2 ∈ [1, 2^K)), so bisections that share a bracket (other windows, other
// detectors) can share the Monte Carlo runs of the nodes they both visit.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace roverhm {

struct BisectionOptions {
  double lo = 0.0;             // bracket lower end, > 0 (log spacing), in the caller's unit
  double hi = 1.0;             // bracket upper end, > lo
  int steps = 4;               // K ≥ 1 bisection steps after the check of hi, ≤ kMaxBisectionSteps
  double probability = 0.95;   // target p* ∈ (0, 1]
  void Validate() const;       // throws std::invalid_argument naming the field
};
constexpr int kMaxBisectionSteps = 9;

struct BisectionEvaluation {
  int node = 0;          // tree node (see the top comment)
  double magnitude = 0;  // m of the node
  double probability = 0;  // P(m) as returned by the callback (NaN counts as not met)
  bool met = false;      // P(m) ≥ p*
};

struct BisectionResult {
  enum class Status { kFound, kAboveBracket };
  Status status = Status::kAboveBracket;
  double magnitude = 0;  // U: smallest evaluated magnitude that met p* (NaN when above bracket)
  double lower = 0;      // L: largest evaluated magnitude that did not (lo when at_floor)
  bool at_floor = false; // no evaluated magnitude failed: the threshold may be below lo
  std::vector<BisectionEvaluation> evaluations;  // in order
  std::string BriefReport() const;  // "1.2 (in (0.9, 1.2], 5 evaluations)", "> 20", "<= 0.1"
};

// Magnitude of a tree node of the bracket [lo, hi] (node 0 = hi).
double BisectionNodeMagnitude(double lo, double hi, int node);

// The bisection as a stepper, for callers that evaluate many bisections in parallel rounds:
// NextNode() is the node to evaluate next (valid while !done()), Report(p) records its P.
class LogBisection {
 public:
  explicit LogBisection(const BisectionOptions& options);  // validates
  bool done() const { return done_; }
  int NextNode() const { return node_; }
  double NextMagnitude() const { return BisectionNodeMagnitude(o_.lo, o_.hi, node_); }
  void Report(double probability);
  const BisectionResult& result() const { return result_; }

 private:
  BisectionOptions o_;
  bool done_ = false;
  int node_ = 0;       // node being evaluated
  int step_ = 0;       // midpoint steps done
  int lo_pos_ = 0, hi_pos_ = 1;  // L, U as positions on the 2^step_ grid of [lo, hi] in log m
  BisectionResult result_;
};

// Runs the whole bisection on `probability_at` (called 1 + K times at most, in order).
BisectionResult BisectMinimumMagnitude(const BisectionOptions& options,
                                       const std::function<double(double magnitude)>& probability_at);

}  // namespace roverhm
