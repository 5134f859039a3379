# Library of studies (one per subcommand) + the `roverhm` executable (main.cc).
#
# The study-file reader (ParseStudySpec and the study targets: YAML in, StudySpec out) needs only
# the mission layer, so it is compiled once as the object library roverhm_study_spec and its
# objects go into roverhm_studies. Tests of the reader alone (the reader-mutation loop, also
# under the sanitizers) link it without building the rest of the studies layer.
set(_study_spec_srcs
  ${PROJECT_SOURCE_DIR}/studies/montecarlo/study_spec.cc
  ${PROJECT_SOURCE_DIR}/studies/montecarlo/study_targets.cc)
add_library(roverhm_study_spec OBJECT ${_study_spec_srcs})
target_include_directories(roverhm_study_spec PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_options(roverhm_study_spec PRIVATE ${ROVERHM_WARNINGS})
target_link_libraries(roverhm_study_spec PUBLIC roverhm_mission)
roverhm_unity(roverhm_study_spec)

file(GLOB_RECURSE _study_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/studies/*.cc)
list(FILTER _study_srcs EXCLUDE REGEX ".*/studies/main\\.cc$")
# The ROS bag reader is its own library (below): nothing else compiles against a ROS header.
list(FILTER _study_srcs EXCLUDE REGEX ".*/studies/rosbag/.*")
list(REMOVE_ITEM _study_srcs ${_study_spec_srcs})
add_library(roverhm_studies ${_study_srcs} $<TARGET_OBJECTS:roverhm_study_spec>)
add_library(roverhm::roverhm_studies ALIAS roverhm_studies)
roverhm_unity(roverhm_studies)
# Provenance of every output (studies/io/provenance.h): the version and the commit of the source
# tree at configure time; "unknown" outside a git checkout (a source tarball still builds).
find_package(Git QUIET)
set(ROVERHM_GIT_COMMIT unknown)
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE _git_status
    OUTPUT_VARIABLE _git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_git_status EQUAL 0 AND NOT _git_describe STREQUAL "")
    set(ROVERHM_GIT_COMMIT ${_git_describe})
  endif()
endif()
set_source_files_properties(io/provenance.cc PROPERTIES COMPILE_DEFINITIONS
  "ROVERHM_VERSION=\"${PROJECT_VERSION}\";ROVERHM_GIT_COMMIT=\"${ROVERHM_GIT_COMMIT}\"")
target_include_directories(roverhm_studies PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/roverhm>)
target_compile_options(roverhm_studies PRIVATE ${ROVERHM_WARNINGS})
target_link_libraries(roverhm_studies PUBLIC roverhm_calibration nlohmann_json::nlohmann_json CLI11::CLI11
  Threads::Threads PRIVATE SQLite::SQLite3)

add_executable(roverhm main.cc)
target_compile_options(roverhm PRIVATE ${ROVERHM_WARNINGS})
target_link_libraries(roverhm PRIVATE roverhm_studies CLI11::CLI11)
set_target_properties(roverhm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(roverhm roverhm_gdal)  # loaded by LoadDtm at run time

# MPI scale-out of `roverhm montecarlo` (optional: without MPI a study runs on threads only).
option(ROVERHM_WITH_MPI "Build roverhm montecarlo with MPI support" ON)
if(ROVERHM_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    target_link_libraries(roverhm_studies PRIVATE MPI::MPI_CXX)
    target_compile_definitions(roverhm_studies PRIVATE ROVERHM_WITH_MPI)
  else()
    message(STATUS "roverhm: MPI not found; montecarlo runs on threads only")
  endif()
endif()

# ROS 1 bag reader of `monitor` and `identify` (studies/rosbag/bag_telemetry.h): librosbag_storage
# and the message headers, isolated in roverhm_rosbag (ROS headers as private SYSTEM includes,
# the libraries by absolute path so that the exported targets need no ROS package config).
# Without the Debian packages the build configures all the same and the reader is reported
# unavailable here and by the commands.
set(ROVERHM_ROSBAG_STATUS "off (-DROVERHM_ROSBAG=OFF)")
if(ROVERHM_ROSBAG)
  find_package(RosbagStorage MODULE)
  if(RosbagStorage_FOUND)
    file(GLOB _bag_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/studies/rosbag/*.cc)
    add_library(roverhm_rosbag ${_bag_srcs})
    add_library(roverhm::roverhm_rosbag ALIAS roverhm_rosbag)
    target_include_directories(roverhm_rosbag PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/roverhm>)
    target_include_directories(roverhm_rosbag SYSTEM PRIVATE ${RosbagStorage_INCLUDE_DIRS})
    target_compile_options(roverhm_rosbag PRIVATE ${ROVERHM_WARNINGS})
    target_link_libraries(roverhm_rosbag PUBLIC roverhm_core PRIVATE ${RosbagStorage_LIBRARIES})
    target_link_libraries(roverhm_studies PRIVATE roverhm_rosbag)
    target_compile_definitions(roverhm_studies PRIVATE ROVERHM_WITH_ROSBAG)
    # For the tests, which write bags with rosbag::Bag (tests/CMakeLists.txt).
    set_target_properties(roverhm_rosbag PROPERTIES ROVERHM_ROS_INCLUDE_DIRS "${RosbagStorage_INCLUDE_DIRS}"
                                                    ROVERHM_ROS_LIBRARIES "${RosbagStorage_LIBRARIES}")
    set(ROVERHM_ROSBAG_STATUS "available")
  else()
    string(REPLACE ";" ", " _missing "${RosbagStorage_MISSING}")
    set(ROVERHM_ROSBAG_STATUS "UNAVAILABLE: not found: ${_missing}")
    message(WARNING "roverhm: the ROS bag reader is unavailable (monitor and identify read CSV logs only): "
                    "not found: ${_missing}. scripts/install_deps.sh installs the Debian packages.")
  endif()
endif()
message(STATUS "roverhm: ROS bag reader ${ROVERHM_ROSBAG_STATUS}")
