# One GoogleTest executable per component; tests mirror the source tree
# (tests/terrain/**/*_test.cc -> roverhm_terrain_test, ...). Each TEST is registered with
# ctest through gtest_discover_tests and labelled with its component (one label: a list would be
# split by gtest_discover_tests' PROPERTIES). The sanitizer build (CMakePresets.json, preset asan,
# ROVERHM_SANITIZE) defines only the unit tests of the layers below studies/ and the reader
# loop: labels terrain, core, integrators, mission, calibration and fuzz (see below).
find_package(GTest REQUIRED)
include(GoogleTest)

add_custom_target(roverhm_tests)

# roverhm_test(NAME DIR LABELS label LIBS lib...)
function(roverhm_test name dir)
  cmake_parse_arguments(T "" "" "LABELS;LIBS;EXCLUDE" ${ARGN})
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  foreach(_ex ${T_EXCLUDE})
    list(FILTER _srcs EXCLUDE REGEX "/${_ex}/")
  endforeach()
  if(NOT _srcs)
    return()
  endif()
  set(_exe roverhm_${name}_test)
  add_executable(${_exe} ${_srcs})
  # A test's own translation units are compiled at -O1 in Release too: the code under test is
  # the layer libraries, built at the build type's level (-O3); what a test file adds is setting
  # up inputs and comparing, where -O3 only costs compile time (test_problems_test.cc: 20.5
  # CPU-s at -O3, 12.4 at -O1). Templates instantiated in a test file run at -O1 there; without
  # -ffast-math the level changes speed, not the arithmetic
  # (and the x86-64 baseline has no FMA to contract into). In the sanitizer build the test files
  # are compiled at -O0 (the layers under test at the preset's -O1): the core suite took 159
  # CPU-s to compile at -O1 and 88 at -O0, and the sanitizer tests ran as fast (40 s and 39 s).
  target_compile_options(${_exe} PRIVATE ${ROVERHM_WARNINGS} $<$<CONFIG:Release>:-O1>
                         $<$<BOOL:${ROVERHM_SANITIZE}>:-O0>)
  # Unity build (ROVERHM_UNITY, CMakeLists.txt): eight test files to a translation unit
  # (tests/calibration, 7 files at -O1: 35.3 CPU-s one by one, 11.6 CPU-s as one unit).
  roverhm_unity(${_exe})
  target_link_libraries(${_exe} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${_exe} PRIVATE
    ROVERHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ROVERHM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${_exe} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${T_LABELS})
  add_dependencies(${_exe} roverhm_gdal)  # loaded by LoadDtm at run time
  add_dependencies(roverhm_tests ${_exe})
endfunction()

roverhm_test(terrain terrain LABELS terrain LIBS roverhm_terrain)
roverhm_test(core core LABELS core LIBS roverhm_core roverhm_integrators)
roverhm_test(integrators integrators LABELS integrators LIBS roverhm_integrators)
roverhm_test(mission mission LABELS mission EXCLUDE runs LIBS roverhm_mission)
roverhm_test(calibration calibration LABELS calibration LIBS roverhm_calibration)
# The seeded mutation loop over the readers (tests/fuzz/*_test.cc): run config and study file
# (YAML) and DTM (PDS3 through GDAL). It needs the study-file reader only, not the studies layer.
roverhm_test(fuzz fuzz LABELS fuzz LIBS roverhm_study_spec)
# What the sanitizers are for is memory and undefined behaviour in the numerical layers and in
# the code that reads untrusted input; that is the set above (terrain, core, integrators,
# mission with the run-config reader, calibration, the reader loop). The studies layer (the
# commands that orchestrate those layers, result store, reports), whole missions and the
# command line as a process (kill/resume, mpirun: needs the roverhm executable) run in the
# release build only: the asan build does not define them, so building roverhm_tests there
# compiles no source of the studies layer except the study-file reader.
if(NOT ROVERHM_SANITIZE)
  roverhm_test(studies studies LABELS studies EXCLUDE runs rosbag LIBS roverhm_studies)
  # The ROS bag reader (studies/rosbag), where it is built: its tests write bags with rosbag::Bag,
  # so they see the ROS headers as the reader does. Unit tests of the reader (label studies), and
  # bag-vs-CSV runs of monitor and identify with the executable (label cli, release build only).
  function(roverhm_ros_test_deps target)
    if(NOT TARGET ${target})
      return()
    endif()
    get_target_property(_ros_includes roverhm_rosbag ROVERHM_ROS_INCLUDE_DIRS)
    get_target_property(_ros_libraries roverhm_rosbag ROVERHM_ROS_LIBRARIES)
    target_include_directories(${target} SYSTEM PRIVATE ${_ros_includes})
    target_link_libraries(${target} PRIVATE ${_ros_libraries})
  endfunction()
  if(TARGET roverhm_rosbag)
    roverhm_test(rosbag studies/rosbag LABELS studies LIBS roverhm_rosbag roverhm_studies)
    roverhm_ros_test_deps(roverhm_rosbag_test)
  endif()
  roverhm_test(simulation mission/runs LABELS simulation LIBS roverhm_mission)
  # Whole-mission ensembles of the studies layer (bench --tolerance), same label.
  roverhm_test(studies_simulation studies/runs LABELS simulation LIBS roverhm_studies)
  roverhm_test(cli cli LABELS cli EXCLUDE rosbag LIBS roverhm_studies)
  add_dependencies(roverhm_cli_test roverhm)
  if(TARGET roverhm_rosbag)
    roverhm_test(rosbag_cli cli/rosbag LABELS cli LIBS roverhm_rosbag roverhm_studies)
    roverhm_ros_test_deps(roverhm_rosbag_cli_test)
    if(TARGET roverhm_rosbag_cli_test)
      add_dependencies(roverhm_rosbag_cli_test roverhm)
    endif()
  endif()
endif()
# roverhm as a library: tests/consumer builds a separate CMake project against the build tree
# (find_package(roverhm) with CMAKE_PREFIX_PATH=build) and against an install tree
# (cmake --install build --prefix build/install), and runs it. Release build only, label cli.
if(NOT ROVERHM_SANITIZE)
  add_test(NAME roverhm_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.sh ${PROJECT_BINARY_DIR})
  # The longest single test (two CMake projects built, ~20 s) and the last one registered: a
  # high COST makes ctest -j start it first instead of leaving it as the tail of the run.
  set_tests_properties(roverhm_consumer PROPERTIES LABELS cli TIMEOUT 600 COST 1000)
endif()

# libFuzzer targets (README "Fuzzing"): -DROVERHM_FUZZ=ON with clang, which instruments every
# layer with -fsanitize=fuzzer-no-link,address (top-level CMakeLists.txt).
if(ROVERHM_FUZZ)
  foreach(_target yaml_reader:roverhm_studies dtm_reader:roverhm_terrain)
    string(REPLACE ":" ";" _pair ${_target})
    list(GET _pair 0 _reader)
    list(GET _pair 1 _lib)
    add_executable(roverhm_${_reader}_fuzzer fuzz/${_reader}_fuzzer.cc)
    target_compile_options(roverhm_${_reader}_fuzzer PRIVATE ${ROVERHM_WARNINGS} -fsanitize=fuzzer)
    target_link_options(roverhm_${_reader}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_link_libraries(roverhm_${_reader}_fuzzer PRIVATE ${_lib})
    set_target_properties(roverhm_${_reader}_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
    add_dependencies(roverhm_${_reader}_fuzzer roverhm_gdal)
  endforeach()
endif()
