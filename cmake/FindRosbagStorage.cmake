# FindRosbagStorage: the ROS 1 bag API (rosbag::Bag, rosbag::View of Debian's librosbag-storage-dev)
# and the message headers the bag reader decodes (libsensor-msgs-dev, libnav-msgs-dev,
# libstd-msgs-dev, libgeometry-msgs-dev). Found by header and library, not through the packages'
# catkin/ament configs: those need the ament Python tools at configure time and pull in the ROS
# build system.
#
# Sets RosbagStorage_FOUND, RosbagStorage_INCLUDE_DIRS (to be used as SYSTEM includes: the
# headers are not warning-clean), RosbagStorage_LIBRARIES (absolute paths), and
# RosbagStorage_MISSING (what was not found, each with the Debian package that provides it).
set(RosbagStorage_MISSING "")
set(RosbagStorage_INCLUDE_DIRS "")
set(RosbagStorage_LIBRARIES "")

# header  path-suffix  Debian package. rosbag/bag.h includes pluginlib, which includes
# class_loader, rcutils, rcpputils and ament_index_cpp from their own include/<name>/ folders.
set(_rosbag_headers
  "rosbag/bag.h||librosbag-storage-dev"
  "ros/time.h||libroscpp-core-dev"
  "ros/serialization.h||libroscpp-core-dev"
  "console_bridge/console.h||libconsole-bridge-dev"
  "pluginlib/class_loader.hpp|pluginlib|pluginlib-dev"
  "class_loader/class_loader.hpp|class_loader|libclass-loader-dev"
  "rcutils/types.h|rcutils|librcutils-dev"
  "rcpputils/filesystem_helper.hpp|rcpputils|librcpputils-dev"
  "ament_index_cpp/get_resource.hpp|ament_index_cpp|libament-index-cpp-dev"
  "tinyxml2.h||libtinyxml2-dev"
  "sensor_msgs/Imu.h||libsensor-msgs-dev"
  "sensor_msgs/JointState.h||libsensor-msgs-dev"
  "nav_msgs/Odometry.h||libnav-msgs-dev"
  "std_msgs/Float64MultiArray.h||libstd-msgs-dev"
  "std_msgs/Int32.h||libstd-msgs-dev"
  "geometry_msgs/Twist.h||libgeometry-msgs-dev")
foreach(_entry ${_rosbag_headers})
  string(REPLACE "|" ";" _parts "${_entry}")
  list(GET _parts 0 _header)
  list(GET _parts 1 _suffix)
  list(GET _parts 2 _package)
  string(MAKE_C_IDENTIFIER "${_header}" _id)
  if(_suffix)
    find_path(RosbagStorage_${_id}_DIR ${_header} PATH_SUFFIXES ${_suffix})
  else()
    find_path(RosbagStorage_${_id}_DIR ${_header})
  endif()
  mark_as_advanced(RosbagStorage_${_id}_DIR)
  if(RosbagStorage_${_id}_DIR)
    list(APPEND RosbagStorage_INCLUDE_DIRS ${RosbagStorage_${_id}_DIR})
  else()
    list(APPEND RosbagStorage_MISSING "${_header} (${_package})")
  endif()
endforeach()

# The libraries rosbag::Bag and the message (de)serialisation link against.
foreach(_entry rosbag_storage|librosbag-storage-dev rostime|libroscpp-core-dev
               roscpp_serialization|libroscpp-core-dev cpp_common|libroscpp-core-dev
               console_bridge|libconsole-bridge-dev)
  string(REPLACE "|" ";" _parts "${_entry}")
  list(GET _parts 0 _lib)
  list(GET _parts 1 _package)
  find_library(RosbagStorage_${_lib}_LIBRARY ${_lib})
  mark_as_advanced(RosbagStorage_${_lib}_LIBRARY)
  if(RosbagStorage_${_lib}_LIBRARY)
    list(APPEND RosbagStorage_LIBRARIES ${RosbagStorage_${_lib}_LIBRARY})
  else()
    list(APPEND RosbagStorage_MISSING "lib${_lib} (${_package})")
  endif()
endforeach()

list(REMOVE_DUPLICATES RosbagStorage_INCLUDE_DIRS)
if(RosbagStorage_MISSING)
  set(RosbagStorage_FOUND FALSE)
else()
  set(RosbagStorage_FOUND TRUE)
endif()
