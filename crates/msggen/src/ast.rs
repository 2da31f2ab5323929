//! The parsed form of a `.msg` file: fields, constants and their types.

use std::fmt;
use std::path::PathBuf;

/// A primitive (built-in) ROS 2 interface type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Primitive {
    /// `bool`
    Bool,
    /// `byte` (IDL `octet`)
    Byte,
    /// `char` (IDL `uint8` since ROS 2 Foxy)
    Char,
    /// `int8`
    Int8,
    /// `uint8`
    Uint8,
    /// `int16`
    Int16,
    /// `uint16`
    Uint16,
    /// `int32`
    Int32,
    /// `uint32`
    Uint32,
    /// `int64`
    Int64,
    /// `uint64`
    Uint64,
    /// `float32`
    Float32,
    /// `float64`
    Float64,
    /// `string`, optionally bounded (`string<=N`)
    String(Option<u64>),
    /// `wstring`, optionally bounded (`wstring<=N`)
    WString(Option<u64>),
}

impl Primitive {
    /// Parses a primitive type name (`float64`, `string<=10`, ...); `None` if it is not one.
    pub fn from_name(name: &str) -> Option<Result<Primitive, String>> {
        let simple = match name {
            "bool" => Primitive::Bool,
            "byte" => Primitive::Byte,
            "char" => Primitive::Char,
            "int8" => Primitive::Int8,
            "uint8" => Primitive::Uint8,
            "int16" => Primitive::Int16,
            "uint16" => Primitive::Uint16,
            "int32" => Primitive::Int32,
            "uint32" => Primitive::Uint32,
            "int64" => Primitive::Int64,
            "uint64" => Primitive::Uint64,
            "float32" => Primitive::Float32,
            "float64" => Primitive::Float64,
            "string" => Primitive::String(None),
            "wstring" => Primitive::WString(None),
            _ => {
                for (prefix, wide) in [("string<=", false), ("wstring<=", true)] {
                    if let Some(bound) = name.strip_prefix(prefix) {
                        return Some(parse_bound(bound).map(|n| {
                            if wide {
                                Primitive::WString(Some(n))
                            } else {
                                Primitive::String(Some(n))
                            }
                        }));
                    }
                }
                return None;
            }
        };
        Some(Ok(simple))
    }

    /// True for `string`/`wstring` (bounded or not).
    pub fn is_string(self) -> bool {
        matches!(self, Primitive::String(_) | Primitive::WString(_))
    }

    /// True for the integer types (including `byte` and `char`).
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            Primitive::Byte
                | Primitive::Char
                | Primitive::Int8
                | Primitive::Uint8
                | Primitive::Int16
                | Primitive::Uint16
                | Primitive::Int32
                | Primitive::Uint32
                | Primitive::Int64
                | Primitive::Uint64
        )
    }

    /// True for `float32`/`float64`.
    pub fn is_float(self) -> bool {
        matches!(self, Primitive::Float32 | Primitive::Float64)
    }

    /// Inclusive value range of an integer type, `None` for the others.
    pub fn integer_range(self) -> Option<(i128, i128)> {
        let r = match self {
            Primitive::Int8 => (i8::MIN as i128, i8::MAX as i128),
            Primitive::Byte | Primitive::Char | Primitive::Uint8 => (0, u8::MAX as i128),
            Primitive::Int16 => (i16::MIN as i128, i16::MAX as i128),
            Primitive::Uint16 => (0, u16::MAX as i128),
            Primitive::Int32 => (i32::MIN as i128, i32::MAX as i128),
            Primitive::Uint32 => (0, u32::MAX as i128),
            Primitive::Int64 => (i64::MIN as i128, i64::MAX as i128),
            Primitive::Uint64 => (0, u64::MAX as i128),
            _ => return None,
        };
        Some(r)
    }
}

fn parse_bound(text: &str) -> Result<u64, String> {
    match text.parse::<u64>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!(
            "invalid bound `{text}` (expected a positive integer)"
        )),
    }
}

impl fmt::Display for Primitive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Primitive::Bool => "bool",
            Primitive::Byte => "byte",
            Primitive::Char => "char",
            Primitive::Int8 => "int8",
            Primitive::Uint8 => "uint8",
            Primitive::Int16 => "int16",
            Primitive::Uint16 => "uint16",
            Primitive::Int32 => "int32",
            Primitive::Uint32 => "uint32",
            Primitive::Int64 => "int64",
            Primitive::Uint64 => "uint64",
            Primitive::Float32 => "float32",
            Primitive::Float64 => "float64",
            Primitive::String(None) => "string",
            Primitive::WString(None) => "wstring",
            Primitive::String(Some(n)) => return write!(f, "string<={n}"),
            Primitive::WString(Some(n)) => return write!(f, "wstring<={n}"),
        };
        f.write_str(s)
    }
}

/// A reference to another message type, `package/msg/Name`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TypeRef {
    /// Package name, e.g. `std_msgs`.
    pub package: String,
    /// Type name, e.g. `Header`.
    pub name: String,
}

impl TypeRef {
    /// Builds a reference.
    pub fn new(package: impl Into<String>, name: impl Into<String>) -> Self {
        TypeRef {
            package: package.into(),
            name: name.into(),
        }
    }

    /// The full ROS 2 name, `package/msg/Name`.
    pub fn full_name(&self) -> String {
        format!("{}/msg/{}", self.package, self.name)
    }
}

impl fmt::Display for TypeRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/msg/{}", self.package, self.name)
    }
}

/// The element type of a field: a primitive or a nested message.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// A built-in type.
    Primitive(Primitive),
    /// A nested message. `spelled` is how the `.msg` file wrote it (`Header`, `pkg/Type`,
    /// `Type`), which rosbag2 uses verbatim in its `MSG:` delimiter lines.
    Nested {
        /// The resolved type.
        target: TypeRef,
        /// The spelling in the source file, resolved to `pkg/Type` for same-package names.
        spelled: String,
    },
}

/// Array-ness of a field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ArrayKind {
    /// A single value.
    Scalar,
    /// `T[N]`
    Fixed(u64),
    /// `T[<=N]`
    Bounded(u64),
    /// `T[]`
    Unbounded,
}

/// The full type of a field.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FieldType {
    /// Element type.
    pub base: BaseType,
    /// Array-ness.
    pub array: ArrayKind,
}

/// A literal value from a `.msg` file (constant value or field default).
#[derive(Debug, Clone, PartialEq)]
pub enum Literal {
    /// `true`/`false`
    Bool(bool),
    /// An integer (range-checked against the declared type).
    Int(i128),
    /// A floating-point number (finite).
    Float(f64),
    /// A string.
    Str(String),
    /// An array default, `[a, b, c]`.
    Array(Vec<Literal>),
}

/// A field of a message.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Field name (snake_case).
    pub name: String,
    /// Field type.
    pub ty: FieldType,
    /// Default value from the `.msg` file, if any.
    pub default: Option<Literal>,
    /// Comment text attached to the field (lines above and the trailing comment).
    pub doc: String,
    /// 1-based line number in the source file.
    pub line: usize,
}

/// A constant declared in a message (`uint8 FOO=1`).
#[derive(Debug, Clone, PartialEq)]
pub struct Constant {
    /// Constant name (UPPER_SNAKE).
    pub name: String,
    /// Constant type (primitive, never an array).
    pub ty: Primitive,
    /// Value.
    pub value: Literal,
    /// Comment text attached to the constant.
    pub doc: String,
    /// 1-based line number in the source file.
    pub line: usize,
}

/// One parsed `.msg` file.
#[derive(Debug, Clone, PartialEq)]
pub struct MessageSpec {
    /// The type this file defines.
    pub type_ref: TypeRef,
    /// Fields in declaration order.
    pub fields: Vec<Field>,
    /// Constants in declaration order.
    pub constants: Vec<Constant>,
    /// Leading comment block of the file (message documentation).
    pub doc: String,
    /// The file's text, verbatim (what rosbag2 stores as the definition).
    pub text: String,
    /// Where it was read from (for error messages).
    pub path: PathBuf,
}
