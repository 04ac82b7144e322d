//! The errors a model hook returns; the layer maps them to fmi2Discard / fmi2Error.

/// How bad a failure inside a model hook is; mapped to `fmi2Discard` / `fmi2Error`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// The step could not be completed, the instance stays usable (`fmi2Discard`).
    Discard,
    /// The instance cannot go on (`fmi2Error`).
    Error,
}

/// An error raised by a model hook; the layer logs `message` through the logger callback.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelError {
    pub severity: Severity,
    pub message: String,
}

impl ModelError {
    pub fn error(message: impl Into<String>) -> Self {
        Self { severity: Severity::Error, message: message.into() }
    }
    pub fn discard(message: impl Into<String>) -> Self {
        Self { severity: Severity::Discard, message: message.into() }
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ModelError {}

pub type ModelResult<T = ()> = Result<T, ModelError>;
