//! Parser and code generator for ROS 2 .msg files: Rust types, ros2msg schema text, RIHS01 type hashes.
