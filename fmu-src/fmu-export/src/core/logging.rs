//! Logging through the importer's callback, with FMI's standard categories. The core does
//! not know the callback's C type: the front end that instantiated gives the logger a
//! [`Sink`], a function of its own that calls the importer's callback as its standard says.

use std::ffi::{CStr, CString, c_void};

use super::status::Status;
use super::words::Words;

/// The log categories declared in `<LogCategories>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    All,
}

impl Category {
    pub const ALL: [Category; 6] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::All,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::All => "logAll",
        }
    }

    /// The `description` of `<Category>`, naming statuses in `words`.
    pub fn description(self, words: &Words) -> String {
        let returning =
            |status: Status| format!("Messages of calls that return {}", words.status(status));
        match self {
            Category::Events => {
                "Initialization, steps that end early, state save and restore".to_owned()
            }
            Category::StatusWarning => returning(Status::Warning),
            Category::StatusDiscard => returning(Status::Discard),
            Category::StatusError => format!("{} (always logged)", returning(Status::Error)),
            Category::StatusFatal => format!("{} (always logged)", returning(Status::Fatal)),
            Category::All => "Every FMI call with its arguments".to_owned(),
        }
    }

    pub fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Where a logger's lines go: `write` is the front end's function that hands one line to
/// the importer's `callback` (kept untyped here; NULL for none) with its `environment`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Sink {
    pub write: unsafe fn(&Sink, instance_name: &CStr, Status, category: &CStr, message: &CStr),
    pub callback: *const c_void,
    pub environment: *mut c_void,
}

/// The importer's logger and which categories it asked for. `repr(C)` because it is part of
/// the instance header that every FMU of this layer reads the same way.
#[repr(C)]
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    enabled: [bool; 6],
}

impl Logger {
    /// With `logging_on` every category is enabled; without it, only the messages that
    /// explain a non-OK status (warnings, discards, errors).
    pub fn new(sink: Sink, instance_name: CString, logging_on: bool) -> Self {
        let mut logger = Logger {
            sink,
            instance_name,
            enabled: [false; 6],
        };
        logger.set_all(logging_on);
        if !logging_on {
            for category in [Category::StatusWarning, Category::StatusDiscard] {
                logger.enabled[category.index()] = true;
            }
        }
        logger
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("<instance>")
    }

    pub fn set_all(&mut self, on: bool) {
        self.enabled = [on; 6];
    }

    pub fn set(&mut self, category: Category, on: bool) {
        self.enabled[category.index()] = on;
    }

    /// Errors and fatal errors are always logged: their reason must never be lost.
    pub fn is_enabled(&self, category: Category) -> bool {
        matches!(category, Category::StatusError | Category::StatusFatal)
            || self.enabled[category.index()]
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.is_enabled(category) || self.sink.callback.is_null() {
            return;
        }
        // Interior NULs would cut the message short; show them instead.
        let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        let category = CString::new(category.name()).unwrap_or_default();
        // SAFETY: `write` is the function the front end that made this logger paired with its
        // non-NULL `callback`; the strings are live for the whole call.
        unsafe { (self.sink.write)(&self.sink, &self.instance_name, status, &category, &message) };
    }
}
