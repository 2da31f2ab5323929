//! ROS 2 `.msg` files to Rust, without a ROS installation.
//!
//! The riskmerge suite speaks ROS 2 over DDS and records MCAP bags, so for each message it needs
//! (a) a Rust type whose CDR encoding is byte-identical to ROS 2's, (b) the `ros2msg` schema
//! text rosbag2 writes into MCAP files, and (c) the RIHS01 type-description hash ROS 2 Iron+
//! advertises. This crate reads `.msg` files ([`parser`]), resolves references across
//! packages ([`MessageSet`]), and produces the three: [`generate_rust`], [`ros2msg_text`],
//! [`rihs01`]. It is used by the build script of `riskmerge_msgs`, so nothing about a message
//! is written twice.

#![warn(missing_docs)]

pub mod ast;
mod codegen;
pub mod error;
pub mod hash;
pub mod literal;
pub mod names;
pub mod parser;
pub mod schema;
pub mod set;

pub use ast::{
    ArrayKind, BaseType, Constant, Field, FieldType, Literal, MessageSpec, Primitive, TypeRef,
};
pub use codegen::{generate_rust, generate_rust_in};
pub use error::{CodegenError, LoadError, ParseError};
pub use hash::{rihs01, type_description_json};
pub use parser::parse_message;
pub use schema::ros2msg_text;
pub use set::MessageSet;

#[cfg(test)]
mod tests;
