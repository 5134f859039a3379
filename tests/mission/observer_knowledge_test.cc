// What the observer's model is built from (mission/mission_runner.h): the nominal soil and the
// onboard map of the realistic observer, the run's soil and terrain of the oracle, and the
// mismatch factors on top of either.
#include <memory>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mission/mission_runner.h"
#include "terrain/analytic_terrain.h"
#include "terrain/onboard_map.h"

namespace roverhm {
namespace {

RunConfig RunOnWetterSoil() {
  RunConfig c;
  c.rover.traction.peak_friction_coefficient = 0.68;  // the run's soil, as a study samples it
  c.mismatch.friction_scale = 0.8;
  c.mismatch.mass_scale = 1.03;
  return c;
}

TEST(ObserverKnowledge, RealisticObserverHasTheNominalSoilAndTheMismatch) {
  const RunConfig c = RunOnWetterSoil();
  const RoverParameters p = ObserverParameters(c);
  EXPECT_EQ(p.traction.peak_friction_coefficient, c.observer_knowledge.soil_peak_friction_coefficient);
  EXPECT_EQ(p.traction.peak_friction_coefficient, 0.6);  // the default preset's
  // Rolling resistance is the rover's C_rr with the mismatch, as for the oracle.
  EXPECT_EQ(p.traction.rolling_resistance_coefficient, c.rover.traction.rolling_resistance_coefficient * 0.8);
  EXPECT_EQ(p.body.mass_kg, c.rover.body.mass_kg * 1.03);
}

TEST(ObserverKnowledge, OracleObserverHasTheRunsSoil) {
  RunConfig c = RunOnWetterSoil();
  c.observer_knowledge.SetAll(false);
  const RoverParameters p = ObserverParameters(c);
  EXPECT_EQ(p.traction.peak_friction_coefficient, 0.68);
  EXPECT_EQ(p.traction.rolling_resistance_coefficient, c.rover.traction.rolling_resistance_coefficient * 0.8);
  EXPECT_EQ(p.body.mass_kg, c.rover.body.mass_kg * 1.03);
}

TEST(ObserverKnowledge, RealisticObserverDrivesOnTheOnboardMap) {
  RunConfig c;
  c.observer_knowledge.map_spacing_m = 2.0;
  const std::shared_ptr<const Terrain> truth = BuildTerrain(c.terrain);
  const std::shared_ptr<const Terrain> map = ObserverTerrain(c, truth);
  ASSERT_NE(map, truth);
  const auto* field = dynamic_cast<const HeightField*>(map.get());
  ASSERT_NE(field, nullptr);
  const HeightField expected = MakeOnboardMap(dynamic_cast<const HeightField&>(*truth), 2.0);
  EXPECT_EQ(field->Geometry().rows, expected.Geometry().rows);
  EXPECT_EQ(field->Geometry().spacing_x_m, 2.0);
  EXPECT_EQ(field->Heights(), expected.Heights());
  const TerrainBounds a = truth->Bounds(), b = map->Bounds();
  EXPECT_NEAR(b.x_max_m, a.x_max_m, 1e-12);  // n·(L/n) to a few ulps of 40 m
  EXPECT_NEAR(b.y_min_m, a.y_min_m, 1e-12);
  // The oracle's terrain is the truth itself, not a copy.
  c.observer_knowledge.onboard_map = false;
  EXPECT_EQ(ObserverTerrain(c, truth), truth);
}

TEST(ObserverKnowledge, OnboardMapNeedsAHeightField) {
  const RunConfig c;
  const auto plane = std::make_shared<PlaneTerrain>(PlaneTerrain::Flat());
  try {
    ObserverTerrain(c, plane);
    FAIL() << "an onboard map of an analytic terrain";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("observer.map.source"));
  }
}

}  // namespace
}  // namespace roverhm
