# A project outside roverhm that uses it as a library: configure with
#   cmake -S tests/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=<roverhm build or install tree>
# (tests/consumer/check.sh does so against both trees; README "Using roverhm from another
# CMake project" shows main.cc and run_results.cc).
cmake_minimum_required(VERSION 3.22)
project(roverhm_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(roverhm 0.1 REQUIRED)
add_executable(first_alarm main.cc)
target_link_libraries(first_alarm PRIVATE roverhm::roverhm_mission)
add_executable(run_results run_results.cc)
target_link_libraries(run_results PRIVATE roverhm::roverhm_mission)
