// Shared helpers of the plant tests: deterministic random numbers and model construction.
#pragma once

#include <cstdint>
#include <memory>
#include <random>

#include "core/plant/rover_model.h"
#include "terrain/analytic_terrain.h"

namespace roverhm {
namespace plant_test {

// Uniform in [lo, hi) from mt19937_64 bits (the engine's output is fixed by the standard;
// <random> distributions are not), so failures replay identically everywhere.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : gen_(seed) {}
  double operator()(double lo, double hi) {
    const double u = static_cast<double>(gen_() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }

 private:
  std::mt19937_64 gen_;
};

inline std::shared_ptr<const RoverModel> MakeModel(std::shared_ptr<const Terrain> terrain,
                                                   RoverParameters p = DefaultRoverParameters()) {
  return std::make_shared<const RoverModel>(p, std::move(terrain));
}

// The level plane z = 0 (PlaneTerrain::Flat()) as the shared terrain of a model.
inline std::shared_ptr<const Terrain> Flat() { return std::make_shared<PlaneTerrain>(PlaneTerrain::Flat()); }

}  // namespace plant_test
}  // namespace roverhm
