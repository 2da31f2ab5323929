//! Merge FSM and lane-change decisions (pure logic of the planner node).
