//! Where a C call becomes a call of an [`Instance`]: the check that a handle is an instance
//! of this FMU and front end, the panic containment, and the argument conversions both front
//! ends use. Every FMI function of a front end runs its body through [`enter`].

use std::any::Any;
use std::cell::Cell;
use std::ffi::{CStr, c_char, c_void};
use std::hash::Hasher;
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

use fnv::FnvHasher;

use super::instance::{Header, INSTANCE_MAGIC, Instance, Refusal};
use super::logging::{Category, Logger};
use super::machine;
use super::model::Model;
use super::status::Status;
use super::unload;
use super::words::Words;

/// What an instance of one front end carries to be recognised: the GUID (FMI 2.0) or the
/// instantiation token (FMI 3.0) of its modelDescription, and that text's 64-bit FNV-1a hash,
/// which the instance header holds.
pub struct Identity {
    pub token: String,
    pub hash: u64,
}

impl Identity {
    pub fn new(token: String) -> Self {
        let hash = token_hash(&token);
        Identity { token, hash }
    }
}

/// The hash of a GUID or instantiation token (64-bit FNV-1a), stored in the header.
pub fn token_hash(token: &str) -> u64 {
    let mut hasher = FnvHasher::default();
    hasher.write(token.as_bytes());
    hasher.finish()
}

thread_local! {
    /// Set while this binary runs an FMI call on this thread: its panics are reported
    /// through the FMI logger instead of the host's stderr.
    static INSIDE_FMI_CALL: Cell<bool> = const { Cell::new(false) };
    /// The message of the panic being caught, from `Box::into_raw`: a raw pointer, because
    /// a thread-local with a destructor would make this thread run code of the binary at
    /// its exit, after the importer may have unloaded it.
    static PANIC_MESSAGE: Cell<*mut String> = const { Cell::new(std::ptr::null_mut()) };
}

/// Chains a panic hook in front of the host's: panics inside this binary's FMI calls are
/// recorded for the logger; all others go to the previous hook. The hook lives in this
/// binary's own std; [`unload::release`](super::unload::release) frees it when the binary
/// is unloaded.
pub fn install_panic_hook() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if INSIDE_FMI_CALL.with(Cell::get) {
                let location = info
                    .location()
                    .map(|l| format!(" at {}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                let text = payload_text(info.payload());
                let message = Box::into_raw(Box::new(format!("{text}{location}")));
                let earlier = PANIC_MESSAGE.replace(message);
                if !earlier.is_null() {
                    // SAFETY: from `Box::into_raw` above, replaced and so no longer shared.
                    drop(unsafe { Box::from_raw(earlier) });
                }
            } else {
                previous(info);
            }
        }));
    });
}

fn payload_text(payload: &(dyn Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        (*text).to_owned()
    } else if let Some(text) = payload.downcast_ref::<String>() {
        text.clone()
    } else {
        "a panic without a message".to_owned()
    }
}

/// Runs `body`, turning a panic into `Err(message)`.
pub fn catch_panic<T>(body: impl FnOnce() -> T) -> Result<T, String> {
    let outer = INSIDE_FMI_CALL.with(|flag| flag.replace(true));
    let result = panic::catch_unwind(AssertUnwindSafe(body));
    INSIDE_FMI_CALL.with(|flag| flag.set(outer));
    result.map_err(|payload| {
        let message = PANIC_MESSAGE.replace(std::ptr::null_mut());
        if message.is_null() {
            payload_text(&*payload)
        } else {
            // SAFETY: from `Box::into_raw` in the hook, taken out of the cell just now.
            *unsafe { Box::from_raw(message) }
        }
    })
}

/// The instance behind the handle `c`, or `None`: NULL, not an instance of this layer, or
/// one of another FMU or front end (that one is told so through its own logger).
///
/// # Safety
/// `c` must be NULL or a handle returned by an instantiation function of an FMU built with
/// this layer that has not been freed.
pub unsafe fn instance<'a, M: Model>(
    (words, identity): (&Words, &Identity),
    c: *mut c_void,
    function: &str,
) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: by the contract above, `c` points to an `Instance` of this layer, whose first
    // field is the `#[repr(C)]` `Header`, identical in every FMU built with it.
    let header = unsafe { &*(c as *const Header) };
    if header.magic != INSTANCE_MAGIC {
        return None;
    }
    if header.identity_hash != identity.hash {
        header.logger.log(
            Status::Error,
            Category::StatusError,
            &format!(
                "{function}: this component was instantiated from another FMU, not from {} ({} {}), \
                 or through the other FMI version's functions; pass each FMU its own instances",
                M::INFO.model_identifier,
                words.identity,
                identity.token,
            ),
        );
        return None;
    }
    // SAFETY: magic and identity match, so `c` is an `Instance<M>` of this binary's model.
    Some(unsafe { &mut *(c as *mut Instance<M>) })
}

/// Runs the body of `function` on the instance behind `c`: a refusal (`Err`) is logged as
/// an error prefixed with the function's name, and a panic leaves the instance in the
/// Error state. A handle that is not an instance of this FMU and front end is refused.
///
/// # Safety
/// As for [`instance`].
pub unsafe fn enter<M: Model>(
    front_end: (&Words, &Identity),
    c: *mut c_void,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Refusal>,
) -> Status {
    // SAFETY: forwarded contract.
    let Some(instance) = (unsafe { instance::<M>(front_end, c, function) }) else {
        return Status::Error;
    };
    let pointer: *mut Instance<M> = instance;
    // SAFETY: `pointer` is the live instance; the closure holds the only borrow.
    match catch_panic(|| body(unsafe { &mut *pointer })) {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            // SAFETY: the closure's borrow has ended.
            unsafe { &*pointer }.log_error(function, &message);
            Status::Error
        }
        Err(message) => {
            // SAFETY: the closure's borrow ended when the panic unwound out of it.
            unsafe { &mut *pointer }.enter_error_state(function, &message);
            Status::Error
        }
    }
}

/// Frees the instance behind `c` (`function` names the front end's free function): only in
/// the phases that allow it, and never one of another FMU or front end.
///
/// # Safety
/// As for [`instance`]; `c` must not be used afterwards.
pub unsafe fn free<M: Model>(front_end: (&Words, &Identity), c: *mut c_void, function: &str) {
    // SAFETY: forwarded contract.
    let Some(instance) = (unsafe { instance::<M>(front_end, c, function) }) else {
        return;
    };
    let pointer: *mut Instance<M> = instance;
    let _ = catch_panic(|| {
        // SAFETY: live instance, only borrow.
        let instance = unsafe { &mut *pointer };
        if !machine::FREE_INSTANCE.contains(instance.phase()) {
            let phase = front_end.0.phase(instance.phase());
            instance.log_error(function, &format!("not allowed in state {phase}"));
            return;
        }
        instance.trace(|| format!("{function}()"));
        instance.retire();
        // SAFETY: made by `Box::into_raw` at instantiation; the importer gives it up here.
        drop(unsafe { Box::from_raw(pointer) });
        unload::instance_freed();
    });
}

/// The C array `pointer` of `length` values, named `argument` in a refusal of a NULL
/// pointer with a non-zero length.
///
/// # Safety
/// A non-NULL `pointer` must point to `length` initialized values.
pub unsafe fn slice<'a, T>(
    pointer: *const T,
    length: usize,
    argument: &str,
) -> Result<&'a [T], Refusal> {
    if length == 0 {
        Ok(&[])
    } else if pointer.is_null() {
        Err(null_argument(argument, length))
    } else {
        // SAFETY: non-NULL and, by contract, `length` readable values.
        Ok(unsafe { std::slice::from_raw_parts(pointer, length) })
    }
}

/// [`slice`] of `length` writable values.
///
/// # Safety
/// A non-NULL `pointer` must point to `length` writable values.
pub unsafe fn slice_mut<'a, T>(
    pointer: *mut T,
    length: usize,
    argument: &str,
) -> Result<&'a mut [T], Refusal> {
    if length == 0 {
        Ok(&mut [])
    } else if pointer.is_null() {
        Err(null_argument(argument, length))
    } else {
        // SAFETY: non-NULL and, by contract, `length` writable values.
        Ok(unsafe { std::slice::from_raw_parts_mut(pointer, length) })
    }
}

/// The refusal of a NULL array with a non-zero length.
pub fn null_argument(argument: &str, length: usize) -> Refusal {
    format!("{argument} is NULL but its length is {length}")
}

/// A C string as text, `None` for NULL or text that is not UTF-8.
///
/// # Safety
/// A non-NULL `text` must be a NUL-terminated string.
pub unsafe fn string<'a>(text: *const c_char) -> Option<&'a str> {
    if text.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated by contract.
    unsafe { CStr::from_ptr(text) }.to_str().ok()
}

/// The `count` category names behind `categories`, for both front ends.
///
/// # Safety
/// `count` C strings behind `categories`, or `categories` NULL.
pub unsafe fn category_names<'a>(
    categories: *const *const c_char,
    count: usize,
) -> Result<Vec<&'a str>, Refusal> {
    // SAFETY: forwarded contract.
    let pointers = unsafe { slice(categories, count, "categories") }?;
    let mut names = Vec::with_capacity(count);
    for (i, &pointer) in pointers.iter().enumerate() {
        // SAFETY: each entry NULL or a NUL-terminated string, by contract.
        match unsafe { string(pointer) } {
            Some(name) => names.push(name),
            None => return Err(format!("categories[{i}] is NULL or not UTF-8")),
        }
    }
    Ok(names)
}

/// Stores the answer of a call that hands one back through an out-pointer.
pub fn answered<T>(result: Result<T, Refusal>, write: impl FnOnce(T)) -> Result<Status, Refusal> {
    result.map(|value| {
        write(value);
        Status::Ok
    })
}

/// What both front ends' instantiation functions log a refusal with: the function's name
/// and the logger made of the importer's callback for an instance name.
pub struct Instantiation<L: Fn(&str) -> Logger> {
    pub function: &'static str,
    pub logger: L,
}

impl<L: Fn(&str) -> Logger> Instantiation<L> {
    /// Logs why the instance `name` is not made; the NULL handle.
    pub fn refuse(&self, name: &str, message: String) -> *mut c_void {
        let line = format!("{}: {message}", self.function);
        (self.logger)(name).log(Status::Error, Category::StatusError, &line);
        std::ptr::null_mut()
    }

    /// The NULL handle, after the refusal's log line, unless the importer passed this
    /// binary's identity (`expected`, called `identity`) as the argument `argument` (`given`);
    /// `other_causes` adds to the causes the line names.
    pub fn other_build(
        &self,
        name: &str,
        ((argument, given), (identity, expected)): ((&str, Option<&str>), (&str, &str)),
        other_causes: &str,
    ) -> Option<*mut c_void> {
        (given != Some(expected)).then(|| {
            self.refuse(
                name,
                format!(
                    "{argument} {given:?} does not match this binary's {identity} {expected:?}: the modelDescription.xml \
                     and the binary come from different builds{other_causes}; use the .fmu as built"
                ),
            )
        })
    }

    /// The instance name, `None` (after the refusal's log line) unless it is a non-empty
    /// UTF-8 string.
    pub fn name<'a>(&self, name: Option<&'a str>) -> Option<&'a str> {
        let name = name.filter(|n| !n.is_empty() && !n.contains('\0'));
        if name.is_none() {
            let message = "instanceName must be a non-empty UTF-8 string".to_owned();
            self.refuse("", message);
        }
        name
    }
}

#[cfg(test)]
mod tests {
    use super::token_hash;

    #[test]
    fn token_hash_is_64_bit_fnv_1a() {
        // Test vectors of the FNV reference (isthe.com/chongo/tech/comp/fnv).
        assert_eq!(token_hash(""), 0xCBF2_9CE4_8422_2325);
        assert_eq!(token_hash("a"), 0xAF63_DC4C_8601_EC8C);
        assert_eq!(token_hash("foobar"), 0x8594_4171_F739_67E8);
    }
}
