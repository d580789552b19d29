//! The error every subcommand returns.

use serde_json::{Value, json};
use std::fmt;

/// A command failure: a machine-readable `kind`, a message, and optional details.
#[derive(Debug)]
pub struct CliError {
    /// Short snake_case category, e.g. `out_of_reach`, `invalid_input`, `io`.
    pub kind: &'static str,
    /// Human-readable message naming what was wrong.
    pub message: String,
    /// Extra structured fields merged into the JSON error object.
    pub details: Value,
}

impl CliError {
    /// An error of `kind` with `message`.
    pub fn new(kind: &'static str, message: impl Into<String>) -> Self {
        CliError {
            kind,
            message: message.into(),
            details: Value::Null,
        }
    }

    /// Adds structured details (a JSON object).
    pub fn with_details(mut self, details: Value) -> Self {
        self.details = details;
        self
    }

    /// Invalid user input (bad flag value, malformed JSON line, ...).
    pub fn invalid(message: impl Into<String>) -> Self {
        CliError::new("invalid_input", message)
    }

    /// The JSON object printed for this error: `{"error": {"kind", "message", ...details}}`.
    pub fn to_json(&self) -> Value {
        let mut e = json!({ "kind": self.kind, "message": self.message });
        if let (Some(obj), Value::Object(extra)) = (e.as_object_mut(), &self.details) {
            for (k, v) in extra {
                obj.insert(k.clone(), v.clone());
            }
        }
        json!({ "error": e })
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.kind, self.message)
    }
}

impl std::error::Error for CliError {}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::new("io", e.to_string())
    }
}

impl From<hexapod_core::ModelError> for CliError {
    fn from(e: hexapod_core::ModelError) -> Self {
        CliError::new("model", e.to_string())
    }
}
