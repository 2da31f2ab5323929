//! Shared ROS 2 plumbing over ros2-client: participant from the environment, QoS presets, /clock, diagnostics, rosout.
