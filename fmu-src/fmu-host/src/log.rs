//! Capturing an instance's log lines, per instance, without global state.
//!
//! Each instance gets its own [`LogSink`] and passes its address as the
//! `componentEnvironment`. The C logger (`src/logger.c`) formats the FMU's printf-style
//! message and calls the sink's first field, `sink`, with the finished text.

use std::ffi::{CStr, c_char, c_int, c_void};
use std::sync::Mutex;

use crate::ffi::{
    CallbackFunctions, ComponentEnvironment, FmiString, RawStatus, Status, calloc, fmu_host_logger,
    free,
};

/// One call of the logger callback.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogLine {
    pub instance_name: Option<String>,
    pub status: RawStatus,
    pub category: Option<String>,
    /// The format string the FMU passed (this project's FMUs always pass `"%s"`).
    pub format: Option<String>,
    /// The formatted message; `None` if the format was NULL or did not format.
    pub message: Option<String>,
}

impl LogLine {
    pub fn status(&self) -> Option<Status> {
        Status::from_raw(self.status)
    }

    pub fn text(&self) -> &str {
        self.message.as_deref().unwrap_or("")
    }

    pub fn category(&self) -> &str {
        self.category.as_deref().unwrap_or("")
    }
}

impl std::fmt::Display for LogLine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let status = self.status().map_or_else(
            || format!("status {}", self.status),
            |s| s.name().to_owned(),
        );
        write!(
            f,
            "[{status}] [{}] {}: {}",
            self.category(),
            self.instance_name.as_deref().unwrap_or("<NULL>"),
            self.text()
        )
    }
}

type SinkFn =
    extern "C" fn(ComponentEnvironment, FmiString, RawStatus, FmiString, FmiString, *const c_char);

/// Where the log lines of one instance go. `#[repr(C)]`: the C logger reads `sink` as the
/// first field of whatever `componentEnvironment` points to.
#[repr(C)]
pub struct LogSink {
    sink: SinkFn,
    lines: Mutex<Vec<LogLine>>,
}

/// # Safety
/// `pointer` must be NULL or a NUL-terminated string.
unsafe fn owned(pointer: *const c_char) -> Option<String> {
    if pointer.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by contract.
        Some(
            unsafe { CStr::from_ptr(pointer) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}

/// The non-variadic callback that `src/logger.c` calls with the formatted message.
extern "C" fn sink(
    environment: ComponentEnvironment,
    instance_name: FmiString,
    status: RawStatus,
    category: FmiString,
    format: FmiString,
    message: *const c_char,
) {
    // Nothing here may unwind into C: the work is plain copying, and a poisoned lock is
    // taken over rather than unwrapped.
    // SAFETY: `environment` is the `LogSink` whose address this crate passed as the
    // componentEnvironment (the C logger returns early on NULL), alive as long as its instance;
    // the strings are NULL or NUL-terminated, from the FMU and from logger.c.
    let (sink, line) = unsafe {
        (
            &*(environment as *const LogSink),
            LogLine {
                instance_name: owned(instance_name),
                status,
                category: owned(category),
                format: owned(format),
                message: owned(message),
            },
        )
    };
    sink.lines
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .push(line);
}

impl LogSink {
    /// A new, empty sink, boxed so that its address (the componentEnvironment) stays put.
    pub fn new() -> Box<LogSink> {
        Box::new(LogSink {
            sink,
            lines: Mutex::new(Vec::new()),
        })
    }

    /// The pointer to pass as `componentEnvironment`.
    pub fn environment(&self) -> ComponentEnvironment {
        self as *const LogSink as *mut c_void
    }

    /// Removes and returns the lines logged so far.
    pub fn take(&self) -> Vec<LogLine> {
        std::mem::take(
            &mut *self
                .lines
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner()),
        )
    }

    /// Adds a line (for the FMI 3.0 callback, which needs no C).
    pub fn push(&self, line: LogLine) {
        self.lines
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .push(line);
    }

    /// Whether any line is buffered, without taking them.
    pub fn is_empty(&self) -> bool {
        self.lines
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .is_empty()
    }

    /// The callback table of an instance that logs into this sink. With `memory`, the
    /// optional allocation callbacks are libc's `calloc`/`free`; without, NULL (allowed: the
    /// FMUs declare canNotUseMemoryManagementFunctions).
    pub fn callbacks(&self, memory: bool) -> CallbackFunctions {
        CallbackFunctions {
            logger: Some(fmu_host_logger),
            allocate_memory: if memory { Some(calloc) } else { None },
            free_memory: if memory { Some(free) } else { None },
            step_finished: None,
            component_environment: self.environment(),
        }
    }
}

/// The log category names of FMI 2.0 that these FMUs declare, in the FMUs' order.
pub const CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

/// Lines' statuses, for assertions.
pub fn statuses(lines: &[LogLine]) -> Vec<c_int> {
    lines.iter().map(|l| l.status).collect()
}
