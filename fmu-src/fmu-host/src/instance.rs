//! A convenience wrapper for well-behaved use (simulations, thread and rollback tests):
//! an owned instance with its own log sink. Every method is one FMI call and returns the
//! FMU's status unchanged; nothing is hidden or retried. For misuse, take [`Instance::raw`]
//! and the library's [`Functions`](crate::library::Functions).

use std::ffi::{CString, c_int};
use std::ptr;
use std::sync::Arc;

use crate::ffi::*;
use crate::fmu::Fmu;
use crate::log::{LogLine, LogSink};

/// A status that is one of FMI's, or a panic naming the call: the wrapper is for tests,
/// where an out-of-range status is a failure in itself.
fn checked(call: &str, raw: RawStatus) -> Status {
    Status::from_raw(raw).unwrap_or_else(|| panic!("{call} returned {raw}, not an fmi2Status"))
}

pub struct Instance {
    fmu: Arc<Fmu>,
    component: Component,
    name: CString,
    // Declared after `component`: the instance is freed in `drop` before the sink goes.
    sink: Box<LogSink>,
}

// SAFETY: FMI 2.0 lets an importer call an instance from any thread as long as no two calls
// run at the same time. Every FMI call here takes `&mut self`, so one thread at a time calls
// into an instance; `&self` methods touch only the sink, which is a Mutex. The FMUs keep no
// thread-local state per instance.
unsafe impl Send for Instance {}

/// The arguments of `fmi2Instantiate` as fmi2CoSimulation with the FMU's GUID, prepared
/// once: [`Instantiation::call`] allocates nothing on the host's side (the memory benchmark
/// counts the FMU's own heap).
pub struct Instantiation {
    pub name: CString,
    guid: CString,
    logging_on: bool,
    callbacks: CallbackFunctions,
    /// Where the instance logs; `callbacks` points to it.
    pub sink: Box<LogSink>,
}

impl Instantiation {
    pub fn new(fmu: &Fmu, name: &str, logging_on: bool) -> Instantiation {
        let sink = LogSink::new();
        Instantiation {
            name: CString::new(name).expect("instance names of tests have no NUL"),
            guid: CString::new(fmu.description.guid.as_str()).expect("GUID"),
            logging_on,
            callbacks: sink.callbacks(false),
            sink,
        }
    }

    /// `fmi2Instantiate` of `fmu`: the component, or NULL if the FMU refused (see the sink).
    pub fn call(&self, fmu: &Fmu) -> Component {
        let resources = c"file:///nonexistent/resources/";
        // SAFETY: every pointer is a live NUL-terminated string or the callback table, alive
        // for the call; the FMU copies what it keeps, and the sink outlives its instances.
        unsafe {
            (fmu.library.f.instantiate)(
                self.name.as_ptr(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                resources.as_ptr(),
                &self.callbacks,
                FMI2_FALSE,
                if self.logging_on {
                    FMI2_TRUE
                } else {
                    FMI2_FALSE
                },
            )
        }
    }
}

impl Instance {
    /// `fmi2Instantiate` as fmi2CoSimulation with the FMU's GUID; `Err` holds the log lines
    /// of a refusal.
    pub fn new(fmu: &Arc<Fmu>, name: &str, logging_on: bool) -> Result<Instance, Vec<LogLine>> {
        let instantiation = Instantiation::new(fmu, name, logging_on);
        let component = instantiation.call(fmu);
        if component.is_null() {
            return Err(instantiation.sink.take());
        }
        Ok(Instance {
            fmu: fmu.clone(),
            component,
            name: instantiation.name,
            sink: instantiation.sink,
        })
    }

    /// As [`Instance::new`], panicking with the log if the FMU refuses.
    pub fn expect(fmu: &Arc<Fmu>, name: &str) -> Instance {
        Self::new(fmu, name, false).unwrap_or_else(|lines| {
            panic!(
                "{}: fmi2Instantiate returned NULL (is the binary built from the same sources as the modelDescription? {}): {lines:?}",
                fmu.id,
                crate::fmu::BUILD_HINT
            )
        })
    }

    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    pub fn raw(&self) -> Component {
        self.component
    }

    pub fn name(&self) -> &str {
        self.name.to_str().unwrap_or("")
    }

    pub fn sink(&self) -> &LogSink {
        &self.sink
    }

    /// The log lines since the last call.
    pub fn log(&self) -> Vec<LogLine> {
        self.sink.take()
    }

    fn f(&self) -> &crate::library::Functions {
        &self.fmu.library.f
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("no NUL"))
            .collect();
        let pointers: Vec<FmiString> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: a live component and `pointers.len()` live strings.
        checked("fmi2SetDebugLogging", unsafe {
            (self.f().set_debug_logging)(
                self.component,
                c_int::from(on),
                pointers.len(),
                pointers.as_ptr(),
            )
        })
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        // SAFETY: a live component; plain values.
        checked("fmi2SetupExperiment", unsafe {
            (self.f().setup_experiment)(
                self.component,
                FMI2_FALSE,
                0.0,
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        })
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        // SAFETY: a live component.
        checked("fmi2EnterInitializationMode", unsafe {
            (self.f().enter_initialization_mode)(self.component)
        })
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        // SAFETY: a live component.
        checked("fmi2ExitInitializationMode", unsafe {
            (self.f().exit_initialization_mode)(self.component)
        })
    }

    /// Setup at `start`, enter and exit initialization with the parameters/start values set
    /// by `before_init` in between.
    pub fn initialize(
        &mut self,
        start: f64,
        before_init: impl FnOnce(&mut Self) -> Status,
    ) -> Status {
        let s = self.setup_experiment(start, None);
        if s != Status::Ok {
            return s;
        }
        let s = self.enter_initialization_mode();
        if s != Status::Ok {
            return s;
        }
        let s = before_init(self);
        if s > Status::Warning {
            return s;
        }
        self.exit_initialization_mode()
    }

    pub fn terminate(&mut self) -> Status {
        // SAFETY: a live component.
        checked("fmi2Terminate", unsafe {
            (self.f().terminate)(self.component)
        })
    }

    pub fn reset(&mut self) -> Status {
        // SAFETY: a live component.
        checked("fmi2Reset", unsafe { (self.f().reset)(self.component) })
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        // SAFETY: a live component; plain values.
        checked("fmi2DoStep", unsafe {
            (self.f().do_step)(self.component, t, h, FMI2_TRUE)
        })
    }

    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: a live component, `vr.len()` entries behind both arrays.
        checked("fmi2SetReal", unsafe {
            (self.f().set_real)(self.component, vr.as_ptr(), vr.len(), values.as_ptr())
        })
    }

    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: as for `set_real`.
        checked("fmi2SetInteger", unsafe {
            (self.f().set_integer)(self.component, vr.as_ptr(), vr.len(), values.as_ptr())
        })
    }

    pub fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Status {
        assert_eq!(vr.len(), values.len());
        let raw: Vec<Boolean> = values.iter().map(|&b| c_int::from(b)).collect();
        // SAFETY: as for `set_real`.
        checked("fmi2SetBoolean", unsafe {
            (self.f().set_boolean)(self.component, vr.as_ptr(), vr.len(), raw.as_ptr())
        })
    }

    pub fn get_real(&mut self, vr: &[u32]) -> (Status, Vec<f64>) {
        let mut values = vec![f64::NAN; vr.len()];
        let s = self.get_real_into(vr, &mut values);
        (s, values)
    }

    /// `fmi2GetReal` into `values` (as many as `vr`): no allocation, for hot loops.
    pub fn get_real_into(&mut self, vr: &[u32], values: &mut [f64]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: a live component, `vr.len()` entries behind both arrays.
        checked("fmi2GetReal", unsafe {
            (self.f().get_real)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        })
    }

    /// `fmi2GetReal`, panicking unless it returns fmi2OK.
    pub fn reals(&mut self, vr: &[u32]) -> Vec<f64> {
        let (s, values) = self.get_real(vr);
        assert_eq!(s, Status::Ok, "fmi2GetReal: {:?}", self.log());
        values
    }

    pub fn get_integer(&mut self, vr: &[u32]) -> (Status, Vec<i32>) {
        let mut values = vec![0; vr.len()];
        // SAFETY: as for `get_real`.
        let s = checked("fmi2GetInteger", unsafe {
            (self.f().get_integer)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        });
        (s, values)
    }

    pub fn get_boolean(&mut self, vr: &[u32]) -> (Status, Vec<Boolean>) {
        let mut values = vec![-1; vr.len()];
        // SAFETY: as for `get_real`.
        let s = checked("fmi2GetBoolean", unsafe {
            (self.f().get_boolean)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        });
        (s, values)
    }

    /// `fmi2GetFMUstate` into a new handle (`existing` NULL) or into `existing`.
    pub fn get_state(&mut self, existing: FmuState) -> (Status, FmuState) {
        let mut state = existing;
        // SAFETY: a live component and a pointer to a local handle.
        let s = checked("fmi2GetFMUstate", unsafe {
            (self.f().get_fmu_state)(self.component, &mut state)
        });
        (s, state)
    }

    // The handle is an opaque token: the FMU looks it up among its own saved states and never
    // dereferences it, so any value (NULL, freed, another instance's) is safe to pass.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&mut self, state: FmuState) -> Status {
        // SAFETY: a live component; the handle is only compared by the FMU.
        checked("fmi2SetFMUstate", unsafe {
            (self.f().set_fmu_state)(self.component, state)
        })
    }

    pub fn free_state(&mut self, state: &mut FmuState) -> Status {
        // SAFETY: a live component and a pointer to the caller's handle.
        checked("fmi2FreeFMUstate", unsafe {
            (self.f().free_fmu_state)(self.component, state)
        })
    }

    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate`.
    // The handle is an opaque token: the FMU looks it up among its own saved states and never
    // dereferences it, so any value (NULL, freed, another instance's) is safe to pass.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&mut self, state: FmuState) -> Result<Vec<u8>, Status> {
        let mut size = 0usize;
        // SAFETY: a live component and a pointer to a local.
        let s = checked("fmi2SerializedFMUstateSize", unsafe {
            (self.f().serialized_fmu_state_size)(self.component, state, &mut size)
        });
        if s != Status::Ok {
            return Err(s);
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: `size` writable bytes.
        let s = checked("fmi2SerializeFMUstate", unsafe {
            (self.f().serialize_fmu_state)(self.component, state, bytes.as_mut_ptr().cast(), size)
        });
        if s != Status::Ok {
            return Err(s);
        }
        Ok(bytes)
    }

    /// `fmi2DeSerializeFMUstate` into a new handle (`existing` NULL) or into `existing`.
    pub fn deserialize(&mut self, bytes: &[u8], existing: FmuState) -> (Status, FmuState) {
        let mut state = existing;
        // SAFETY: a live component, `bytes.len()` readable bytes, a pointer to a local handle.
        let s = checked("fmi2DeSerializeFMUstate", unsafe {
            (self.f().de_serialize_fmu_state)(
                self.component,
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut state,
            )
        });
        (s, state)
    }

    pub fn real_status(&mut self, kind: c_int) -> (Status, f64) {
        let mut value = f64::NAN;
        // SAFETY: a live component and a pointer to a local.
        let s = checked("fmi2GetRealStatus", unsafe {
            (self.f().get_real_status)(self.component, kind, &mut value)
        });
        (s, value)
    }

    pub fn boolean_status(&mut self, kind: c_int) -> (Status, Boolean) {
        let mut value = -1;
        // SAFETY: a live component and a pointer to a local.
        let s = checked("fmi2GetBooleanStatus", unsafe {
            (self.f().get_boolean_status)(self.component, kind, &mut value)
        });
        (s, value)
    }

    /// Frees the instance now (as dropping it does), so that a test can go on using the
    /// stale state handles or the sink.
    pub fn free(self) -> Box<LogSink> {
        let mut this = std::mem::ManuallyDrop::new(self);
        // SAFETY: a live component, given up here; `this` is not dropped again.
        unsafe { (this.fmu.library.f.free_instance)(this.component) };
        // SAFETY: each field is moved out or dropped exactly once; `this` is never used again.
        unsafe {
            ptr::drop_in_place(&mut this.fmu);
            ptr::drop_in_place(&mut this.name);
            ptr::read(&this.sink)
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: a live component, freed once; the sink outlives the call (dropped after).
        unsafe { (self.fmu.library.f.free_instance)(self.component) }
    }
}
