//! The status of a call.

/// What a call returns, numbered as both standards number `fmi2Status` and `fmi3Status`
/// (FMI 3.0 has no `Pending`), so that a front end passes it on as its number.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}
