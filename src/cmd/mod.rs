//! One module per subcommand.

pub mod bag;
pub mod experiment;
pub mod fit;
pub mod gaps;
pub mod params;
pub mod risk;
pub mod run;
pub mod soak;
pub mod topic;

/// Exit code for an error: 2 for bad input or configuration (the user can fix it), 1 otherwise.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if e.chain().any(|c| c.is::<UsageError>()) {
        2
    } else {
        1
    }
}

/// An error in what the user gave us (a file, a column, a value): exit code 2.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}
