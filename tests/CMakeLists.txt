# One GoogleTest executable per component; tests mirror the source tree
# (tests/terrain/**/*_test.cc -> roverhm_terrain_test, ...). Each TEST is registered with
# ctest through gtest_discover_tests and labelled with its component (one label: a list would be
# split by gtest_discover_tests' PROPERTIES). The sanitizer run (CMakePresets.json, preset asan)
# skips the labels simulation (whole missions) and cli (the roverhm executable as a process).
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
  target_compile_options(${_exe} PRIVATE ${ROVERHM_WARNINGS})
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
roverhm_test(studies studies LABELS studies EXCLUDE runs LIBS roverhm_studies)
# The seeded mutation loop over the YAML and DTM readers (tests/fuzz/*_test.cc).
roverhm_test(fuzz fuzz LABELS fuzz LIBS roverhm_studies)
# Whole missions and the command line as a process (kill/resume, mpirun: needs the roverhm
# executable) run in the release build only: under the sanitizers they take minutes and the
# mpirun test cannot run, so the asan build does not define them at all.
if(NOT ROVERHM_SANITIZE)
  roverhm_test(simulation mission/runs LABELS simulation LIBS roverhm_mission)
  # Whole-mission ensembles of the studies layer (bench --tolerance), same label.
  roverhm_test(studies_simulation studies/runs LABELS simulation LIBS roverhm_studies)
  roverhm_test(cli cli LABELS cli LIBS roverhm_studies)
  add_dependencies(roverhm_cli_test roverhm)
endif()
# roverhm as a library: tests/consumer builds a separate CMake project against the build tree
# (find_package(roverhm) with CMAKE_PREFIX_PATH=build) and against an install tree
# (cmake --install build --prefix build/install), and runs it. Release build only, label cli.
if(NOT ROVERHM_SANITIZE)
  add_test(NAME roverhm_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(roverhm_consumer PROPERTIES LABELS cli TIMEOUT 600)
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
