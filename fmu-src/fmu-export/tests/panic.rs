//! A panic inside a model stops at the FMI boundary: the call returns fmi2Error, the panic's
//! message reaches the FMI logger (not the host's stderr), and the instance is left in the
//! Error state, from which fmi2Reset recovers it. The model is the `Panicking` fixture
//! (`fmu-src/test-fixtures/panicking-fmu`), here driven in process through the layer's
//! FMI 2.0 functions.

use Panicking::Panicking;
use fmu_export::core::unload::StaticFmu;
use fmu_export::fmi2::ffi::{FMI2_CO_SIMULATION, Status};
use fmu_export::fmi2::{self as exports, Fmu};

#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
pub mod common; // shared by the test binaries, each using part of it

static FMU: StaticFmu<Fmu<Panicking>> = StaticFmu::new(Fmu::new);

/// Initializes the instance behind `c` and takes one good step from t = 0.
///
/// # Safety
/// `c` is a live instance of `Panicking`.
#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
unsafe fn initialize_and_step(c: fmu_export::fmi2::ffi::Component) {
    // SAFETY: by the contract above.
    unsafe {
        assert_eq!(
            exports::enter_initialization_mode::<Panicking>(&FMU, c),
            Status::Ok
        );
        assert_eq!(
            exports::exit_initialization_mode::<Panicking>(&FMU, c),
            Status::Ok
        );
        assert_eq!(
            exports::do_step::<Panicking>(&FMU, c, 0.0, 0.1, 1),
            Status::Ok
        );
    }
}

#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
#[test]
fn a_panic_becomes_fmi2_error_with_its_message_in_the_log() {
    let lines = common::Lines::default();
    let callbacks = common::callbacks(&lines);
    let guid = std::ffi::CString::new(FMU.identity.token.clone()).unwrap();
    // SAFETY: valid strings and callbacks that outlive the instance.
    unsafe {
        let c = exports::instantiate::<Panicking>(
            &FMU,
            c"p".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        initialize_and_step(c);
        assert_eq!(
            exports::set_real::<Panicking>(&FMU, c, [0u32].as_ptr(), 1, [2.5].as_ptr()),
            Status::Ok
        );
        assert_eq!(
            exports::do_step::<Panicking>(&FMU, c, 0.1, 0.1, 1),
            Status::Error
        );
        {
            let (status, category, message) = common::last(&lines);
            assert_eq!(status, Status::Error);
            assert_eq!(category, "logStatusError");
            assert!(
                message.contains("fmi2DoStep") && message.contains("the fixture's trigger is 2.5"),
                "{message}"
            );
            assert!(message.contains("Error state"), "{message}");
        }
        // In the Error state only reading, resetting, restoring and freeing are allowed.
        let mut echo = [0.0];
        assert_eq!(
            exports::get_real::<Panicking>(&FMU, c, [1u32].as_ptr(), 1, echo.as_mut_ptr()),
            Status::Ok
        );
        assert_eq!(echo[0], 2.5);
        assert_eq!(
            exports::do_step::<Panicking>(&FMU, c, 0.1, 0.1, 1),
            Status::Error
        );
        assert_eq!(exports::reset::<Panicking>(&FMU, c), Status::Ok);
        initialize_and_step(c);
        exports::free_instance::<Panicking>(&FMU, c);
    }
}
