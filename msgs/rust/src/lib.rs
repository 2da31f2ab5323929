//! Rust types for riskmerge_msgs and the standard ROS 2 messages it uses, generated at build time from the .msg files.
