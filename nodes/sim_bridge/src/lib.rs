//! Freeway traffic simulator with on-ramp merge (pure logic of the sim_bridge node).
