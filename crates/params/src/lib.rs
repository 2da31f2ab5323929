//! ROS 2 parameter files (YAML) and --ros-args command lines, with errors that name the file, key and allowed range.
