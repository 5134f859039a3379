// The whole-mission tests' terrain: the default one (TerrainConfig{}) built once per test process
// and shared by every run, and a run of a configuration on it.
#pragma once

#include <memory>

#include "mission/mission_runner.h"

namespace roverhm {
namespace runs_test {

inline std::shared_ptr<const Terrain> SharedTerrain() {
  static const std::shared_ptr<const Terrain> t = BuildTerrain(TerrainConfig{});
  return t;
}

inline RunResult Simulate(const RunConfig& c) {
  RunOptions o;
  o.terrain = SharedTerrain();
  return RunMission(c, o);
}

}  // namespace runs_test
}  // namespace roverhm
