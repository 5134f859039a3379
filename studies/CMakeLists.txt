# Library of studies (one per subcommand) + the `roverhm` executable (main.cc).
file(GLOB_RECURSE _study_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/studies/*.cc)
list(FILTER _study_srcs EXCLUDE REGEX ".*/studies/main\\.cc$")
add_library(roverhm_studies ${_study_srcs})
add_library(roverhm::roverhm_studies ALIAS roverhm_studies)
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
