//! The logger of an instance: the log categories of the model description, the per-category
//! debug-logging switches, and where messages go. Safe Rust: the importer's C callback is
//! wrapped in a [`Sink`] by [`crate::ffi`].

use fmi_rs::fmi2::types::fmi2Status;

/// The log categories of `modelDescription.xml` (name, description), all accepted by
/// `fmi2SetDebugLogging`.
pub const LOG_CATEGORIES: [(&str, &str); 7] = [
    ("logEvents", "Information messages of the model"),
    ("logStatusWarning", "Warnings (fmi2Warning); always logged"),
    ("logStatusDiscard", "Discarded steps and calls (fmi2Discard); always logged"),
    ("logStatusError", "Errors (fmi2Error), e.g. a call in the wrong state or an invalid value; always logged"),
    ("logStatusFatal", "Fatal errors (fmi2Fatal), e.g. a panic in the model; always logged"),
    ("logCalls", "Trace of every FMI function call with its arguments"),
    ("logAll", "All categories"),
];

/// A log category, by its position in [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusDiscard = 2,
    StatusError = 3,
    StatusFatal = 4,
    Calls = 5,
    All = 6,
}

impl Category {
    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].0
    }

    pub(crate) fn c_name(self) -> &'static std::ffi::CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusDiscard => c"logStatusDiscard",
            Category::StatusError => c"logStatusError",
            Category::StatusFatal => c"logStatusFatal",
            Category::Calls => c"logCalls",
            Category::All => c"logAll",
        }
    }

    /// The category of a message sent with `status`; `None` for `fmi2OK` / `fmi2Pending`.
    pub(crate) fn of_status(status: fmi2Status) -> Option<Self> {
        match status {
            fmi2Status::Warning => Some(Category::StatusWarning),
            fmi2Status::Discard => Some(Category::StatusDiscard),
            fmi2Status::Error => Some(Category::StatusError),
            fmi2Status::Fatal => Some(Category::StatusFatal),
            fmi2Status::Ok | fmi2Status::Pending => None,
        }
    }

    pub(crate) fn by_name(name: &str) -> Option<Self> {
        use Category::*;
        [Events, StatusWarning, StatusDiscard, StatusError, StatusFatal, Calls, All]
            .into_iter()
            .find(|c| c.name() == name)
    }
}

/// Where log messages go: (status, category, message), the message as the model wrote it.
/// The C layer ([`crate::ffi`]) wraps the importer's callback in one.
pub type Sink = Box<dyn Fn(fmi2Status, &str, &str)>;

/// The logger of an instance: the callback plus the per-category debug-logging switches.
pub struct Logger {
    sink: Option<Sink>,
    instance_name: String,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    /// A logger calling a Rust closure with (status, category, message).
    pub fn from_fn(instance_name: &str, f: impl Fn(fmi2Status, &str, &str) + 'static) -> Self {
        Self::with_sink(Some(Box::new(f)), instance_name)
    }

    /// A logger that drops every message.
    pub fn silent(instance_name: &str) -> Self {
        Self::with_sink(None, instance_name)
    }

    fn with_sink(sink: Option<Sink>, instance_name: &str) -> Self {
        Self { sink, instance_name: instance_name.to_owned(), enabled: [false; LOG_CATEGORIES.len()] }
    }

    /// The instance name the messages are sent with.
    pub fn instance_name(&self) -> &str {
        &self.instance_name
    }

    /// Whether `fmi2OK` messages of `category` are sent. (`logAll` is no switch of its own:
    /// `fmi2SetDebugLogging` with it switches every category.)
    pub fn enabled(&self, category: Category) -> bool {
        self.enabled[category as usize]
    }

    pub(crate) fn set_all(&mut self, on: bool) {
        self.enabled = [on; LOG_CATEGORIES.len()];
    }

    pub(crate) fn set(&mut self, category: Category, on: bool) {
        self.enabled[category as usize] = on;
    }

    /// Sends `message`; `fmi2OK` messages only if `category` is enabled, all others always.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        if matches!(status, fmi2Status::Ok | fmi2Status::Pending) && !self.enabled(category) {
            return;
        }
        if let Some(sink) = &self.sink {
            sink(status, category.name(), message);
        }
    }
}

/// A message as the FMI logger expects it: `#` is the start of a value-reference escape
/// (`#r12#`), so a literal one is written `##`; the message is a printf format, so `%` is
/// written `%%`; NUL characters cannot be passed at all.
pub fn escape_message(message: &str) -> String {
    let mut out = String::with_capacity(message.len() + 8);
    for c in message.chars() {
        match c {
            '#' => out.push_str("##"),
            '%' => out.push_str("%%"),
            '\0' => out.push_str("\\0"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn message_escaping() {
        assert_eq!(escape_message("50% of #r1# and 100%"), "50%% of ##r1## and 100%%");
        assert_eq!(escape_message("nul\0here"), "nul\\0here");
        assert_eq!(escape_message("plain"), "plain");
    }
}
