# roverhm: stiff-ODE toolkit for rover health monitoring and fault detection.
# Dependency direction (each layer sees only those to its left):
#   terrain -> core -> integrators -> mission -> calibration -> studies (CLI `roverhm`)
cmake_minimum_required(VERSION 3.22)
project(roverhm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROVERHM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ROVERHM_UNITY "Compile the sources of each library layer and test suite eight to a translation unit" ON)
option(ROVERHM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ROVERHM_WERROR "Treat compiler warnings as errors" ON)
option(ROVERHM_FUZZ "Build the libFuzzer targets tests/fuzz/*_fuzzer.cc (clang only)" OFF)
option(ROVERHM_ROSBAG "Read ROS 1 bags in monitor and identify (Debian librosbag-storage-dev and the message packages; without them the build configures and the reader is unavailable)" ON)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# Link with lld where the compiler can use it (Debian package lld, in scripts/install_deps.sh):
# every test executable links the whole static stack, and GNU ld spends most of a link reading
# it. Without lld the default linker is used; the objects and results are the same.
option(ROVERHM_LLD "Link with lld (-fuse-ld=lld) when the compiler accepts it" ON)
if(ROVERHM_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld ROVERHM_HAVE_LLD)
  if(ROVERHM_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  else()
    message(STATUS "roverhm: lld not found, linking with the default linker")
  endif()
endif()

if(ROVERHM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Fuzzing: every layer instrumented for coverage and ASan, the targets linked with libFuzzer.
if(ROVERHM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ROVERHM_FUZZ needs clang (libFuzzer): CC=clang-14 CXX=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(GDAL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own targets only.
set(ROVERHM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow=local -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")  # the fuzz build: -Wshadow=local is GCC's spelling
  list(REMOVE_ITEM ROVERHM_WARNINGS -Wshadow=local)
endif()
if(ROVERHM_WERROR)
  list(APPEND ROVERHM_WARNINGS -Werror)
endif()

include(GNUInstallDirs)
# Unity build (ROVERHM_UNITY, default ON): a target's sources are compiled eight to a translation
# unit, so Eigen, yaml-cpp, nlohmann/json, CLI11, gtest and the project headers are parsed, and
# their inline templates instantiated and optimised, once per eight files instead of once per
# file. CI builds from a fresh clone without ccache twice (Release and the sanitizers), so this is
# most of its build time (measured in scripts/test.sh's comment). The files of a target therefore
# share a namespace: a helper in an anonymous namespace must have a name no other file of the
# same target uses. -DROVERHM_UNITY=OFF compiles file by file, e.g. to edit one file quickly.
function(roverhm_unity target)
  if(ROVERHM_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()
# Helper: a layer library whose sources are the .cc files of its folder tree.
function(roverhm_layer name dir)
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cc)
  add_library(${name} ${_srcs})
  add_library(roverhm::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/roverhm>)
  target_compile_options(${name} PRIVATE ${ROVERHM_WARNINGS})
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
  roverhm_unity(${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${name})
endfunction()

add_subdirectory(terrain)
add_subdirectory(core)
add_subdirectory(integrators)
add_subdirectory(mission)
add_subdirectory(calibration)
add_subdirectory(studies)

if(ROVERHM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- install + export: find_package(roverhm) from another project ----
# Two trees provide the same package: the build tree (CMAKE_PREFIX_PATH=build: roverhmConfig.cmake
# and roverhmTargets.cmake written by export() below, headers from the source tree) and an install
# tree (cmake --install build --prefix P: P/lib/cmake/roverhm, headers in P/include/roverhm).
# tests/consumer/check.sh builds a consumer against both.
include(CMakePackageConfigHelpers)
set(ROVERHM_LAYERS roverhm_terrain roverhm_core roverhm_integrators roverhm_mission roverhm_calibration roverhm_studies)
if(TARGET roverhm_rosbag)  # linked by roverhm_studies (static), so it is exported with it
  list(APPEND ROVERHM_LAYERS roverhm_rosbag)
endif()
install(TARGETS ${ROVERHM_LAYERS} roverhm EXPORT roverhmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The GDAL module LoadDtm loads on first use (terrain/dtm_gdal_module.h); not linked by anyone.
install(TARGETS roverhm_gdal LIBRARY DESTINATION ${ROVERHM_GDAL_MODULE_DESTINATION})
foreach(_dir terrain core integrators mission calibration studies)
  install(DIRECTORY ${_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/roverhm/${_dir}
    FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT roverhmTargets NAMESPACE roverhm::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/roverhm)
export(EXPORT roverhmTargets NAMESPACE roverhm::
  FILE ${CMAKE_CURRENT_BINARY_DIR}/roverhmTargets.cmake)
# The static layers carry their private dependencies as link-only entries, so the config must
# find each one again; MPI only when studies/ linked it (found there, in the subdirectory's scope).
get_target_property(_studies_links roverhm_studies LINK_LIBRARIES)
if("MPI::MPI_CXX" IN_LIST _studies_links)
  set(ROVERHM_CONFIG_NEEDS_MPI TRUE)
else()
  set(ROVERHM_CONFIG_NEEDS_MPI FALSE)
endif()
configure_package_config_file(cmake/roverhmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/roverhmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/roverhm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/roverhmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/roverhmConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/roverhmConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/roverhm)
