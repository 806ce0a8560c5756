//! Logging through the importer's callback, with FMI's standard categories.

use std::ffi::CString;

use std::borrow::Cow;

use crate::ffi::{CallbackLogger, ComponentEnvironment, Status};
use crate::fmi3;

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

    pub fn description(self) -> &'static str {
        match self {
            Category::Events => "Initialization, steps that end early, state save and restore",
            Category::StatusWarning => "Messages of calls that return fmi2Warning",
            Category::StatusDiscard => "Messages of calls that return fmi2Discard",
            Category::StatusError => "Messages of calls that return fmi2Error (always logged)",
            Category::StatusFatal => "Messages of calls that return fmi2Fatal (always logged)",
            Category::All => "Every FMI call with its arguments",
        }
    }

    pub fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// The importer's logging callback, of the FMI version it instantiated through.
#[derive(Clone, Copy)]
pub enum Callback {
    /// `fmi2CallbackLogger`: printf-style and variadic.
    Fmi2(CallbackLogger),
    /// `fmi3LogMessageCallback`: the message as it is. The instance's log lines name FMI 2.0
    /// functions and states; they are put into FMI 3.0's words on the way out.
    Fmi3(fmi3::ffi::LogMessageCallback),
}

/// The importer's logger and which categories it asked for. `repr(C)` because it is part of
/// the instance header that every FMU of this layer reads the same way.
#[repr(C)]
pub struct Logger {
    callback: Callback,
    environment: ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; 6],
}

impl Logger {
    /// With `logging_on` every category is enabled; without it, only the messages that
    /// explain a non-OK status (warnings, discards, errors).
    pub fn new(
        callback: CallbackLogger,
        environment: ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        Self::with_callback(
            Callback::Fmi2(callback),
            environment,
            instance_name,
            logging_on,
        )
    }

    /// [`Logger::new`] for any FMI version's callback.
    pub fn with_callback(
        callback: Callback,
        environment: ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        let mut logger = Logger {
            callback,
            environment,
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
        if !self.is_enabled(category) {
            return;
        }
        let message = match self.callback {
            Callback::Fmi2(_) => Cow::Borrowed(message),
            Callback::Fmi3(_) => fmi3::vocabulary::translate(message),
        };
        // Interior NULs would cut the message short; show them instead.
        let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        let category = CString::new(category.name()).unwrap_or_default();
        let callback = match self.callback {
            Callback::Fmi2(Some(callback)) => callback,
            Callback::Fmi3(Some(callback)) => {
                // SAFETY: `callback` is the importer's non-NULL fmi3LogMessageCallback; the
                // strings are live and NUL-terminated for the whole call.
                unsafe {
                    callback(
                        self.environment,
                        status as std::ffi::c_int,
                        category.as_ptr(),
                        message.as_ptr(),
                    );
                }
                return;
            }
            Callback::Fmi2(None) | Callback::Fmi3(None) => return,
        };
        // SAFETY: `callback` is the importer's non-NULL logger, checked at instantiation; every
        // pointer passed is a live NUL-terminated string owned here for the whole call, and the
        // format "%s" consumes exactly the one string argument given after it.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
