//! IDM and MPC (Clarabel) controllers (pure logic of the controller node).
