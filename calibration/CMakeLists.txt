# Ceres fits and NLopt tuning. Until the layer has sources it is an interface target that
# forwards the mission layer, so the dependency chain stays terrain -> ... -> studies.
file(GLOB_RECURSE _calibration_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(_calibration_srcs)
  roverhm_layer(roverhm_calibration calibration)
  target_link_libraries(roverhm_calibration PUBLIC roverhm_mission PRIVATE Ceres::ceres NLopt::nlopt)
else()
  add_library(roverhm_calibration INTERFACE)
  add_library(roverhm::roverhm_calibration ALIAS roverhm_calibration)
  target_link_libraries(roverhm_calibration INTERFACE roverhm_mission)
endif()
