//! What a loaded FMU binary gives back when the importer unloads it.
//!
//! A `cdylib` carries its own copy of std, with its own statics: each front end's FMU,
//! built on first use (variable table and modelDescription, about 31 KB for the plant), and
//! the panic hook that [`boundary`](super::boundary) installs. Rust never drops statics, so without this module every
//! `dlopen`/`dlclose` of a fresh copy of the file leaves them on the importer's heap.
//! [`release`] frees both; [`on_unload!`](crate::on_unload) makes the loader run it when it
//! unmaps the binary (`.fini_array`, run by `dlclose` and at process exit). Where there is no
//! such section in this layer (targets other than Linux) nothing runs at unload and the
//! statics stay allocated, as a Rust static normally does.
//!
//! No thread-local of this layer has a destructor, so a thread that called into the FMU
//! registers nothing that would run at its exit, after the binary is gone.

use std::marker::PhantomData;
use std::ops::Deref;
use std::panic::{self, AssertUnwindSafe};
use std::ptr;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering};

/// A front end's FMU (`T`) in a binary, built by `build` on first use and freed by
/// [`release`].
pub struct StaticFmu<T> {
    built: AtomicPtr<T>,
    build: fn() -> T,
    /// Builds, shares and drops a `T` on any thread, as a `OnceLock<T>` does:
    /// `Send`/`Sync` only when that is.
    _owns: PhantomData<OnceLock<T>>,
}

impl<T> StaticFmu<T> {
    pub const fn new(build: fn() -> T) -> Self {
        StaticFmu {
            built: AtomicPtr::new(ptr::null_mut()),
            build,
            _owns: PhantomData,
        }
    }

    /// Frees the built FMU; the next use builds it again.
    ///
    /// # Safety
    /// No reference obtained through `Deref` may be used afterwards.
    unsafe fn release(&self) {
        let built = self.built.swap(ptr::null_mut(), Ordering::AcqRel);
        if !built.is_null() {
            // SAFETY: made by `Box::into_raw` in `deref`, taken out of the cell just now.
            drop(unsafe { Box::from_raw(built) });
        }
    }
}

impl<T> Deref for StaticFmu<T> {
    type Target = T;

    fn deref(&self) -> &T {
        let built = self.built.load(Ordering::Acquire);
        if !built.is_null() {
            // SAFETY: set from `Box::into_raw` below and freed only by `release`, whose
            // contract excludes any use afterwards.
            return unsafe { &*built };
        }
        let fresh = Box::into_raw(Box::new((self.build)()));
        match self.built.compare_exchange(
            ptr::null_mut(),
            fresh,
            Ordering::AcqRel,
            Ordering::Acquire,
        ) {
            // SAFETY: as above; `fresh` is now the cell's.
            Ok(_) => unsafe { &*fresh },
            Err(other) => {
                // Another thread built it first: keep that one.
                // SAFETY: `fresh` was never shared.
                drop(unsafe { Box::from_raw(fresh) });
                // SAFETY: as above.
                unsafe { &*other }
            }
        }
    }
}

/// Instances that either front end made and has not freed, in this binary.
static LIVE_INSTANCES: AtomicUsize = AtomicUsize::new(0);

pub fn instance_created() {
    LIVE_INSTANCES.fetch_add(1, Ordering::AcqRel);
}

pub fn instance_freed() {
    LIVE_INSTANCES.fetch_sub(1, Ordering::AcqRel);
}

/// Frees a front end's FMU and the binary's panic hook, unless an instance is still alive: an importer
/// that unloads (or exits) without freeing its instances keeps what they point to, and a
/// thread still stepping one at process exit finds it intact.
///
/// # Safety
/// Only for the loader's unload or exit: no FMI call may start afterwards.
pub unsafe fn release<T>(fmu: &StaticFmu<T>) {
    if LIVE_INSTANCES.load(Ordering::Acquire) != 0 {
        return;
    }
    // Unwinding out of a loader callback is undefined: stop any panic here.
    let _ = panic::catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: by this function's contract nothing uses the FMU again.
        unsafe { fmu.release() };
        // Back to std's default hook (a unit struct, not allocated), freeing this layer's.
        drop(panic::take_hook());
    }));
}

/// Makes the loader call `$release` when it unloads the binary (`dlclose`) or the process
/// exits: a function pointer in `.fini_array` on Linux, nothing elsewhere.
#[doc(hidden)]
#[macro_export]
macro_rules! on_unload {
    ($release:expr) => {
        #[cfg(target_os = "linux")]
        #[used]
        #[unsafe(link_section = ".fini_array")]
        static ON_UNLOAD: extern "C" fn() = {
            extern "C" fn on_unload() {
                $release
            }
            on_unload
        };
    };
}
