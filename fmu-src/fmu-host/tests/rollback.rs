//! Rollback: saved states restore bit for bit, in the same instance and across
//! fmi2SerializeFMUstate/fmi2DeSerializeFMUstate into a new one, also after the plant's
//! escape (fmi2Discard); continuing from a restored state is bit-identical to a fresh run
//! driven to that time the same way.

use std::ptr;

use fmu_host::ffi::{FMI2_LAST_SUCCESSFUL_TIME, FMI2_TERMINATED, FMI2_TRUE, FmuState};
use fmu_host::sim::{self, Scenario, SeededInputs, Trajectory, outputs, record};
use fmu_host::testing::*;
use fmu_host::{Instance, Status};

/// The plant's inputs of the test: thrust and body torque.
fn drive(i: &mut Instance, thrust: f64, torque: [f64; 3]) {
    let vrs = i
        .fmu()
        .description
        .vrs(&["lambda", "tau[1]", "tau[2]", "tau[3]"]);
    assert_eq!(
        i.set_real(&vrs, &[thrust, torque[0], torque[1], torque[2]]),
        Status::Ok
    );
}

/// Steps `n` times from `t` with the inputs held, recording the outputs after each step.
fn run(i: &mut Instance, t: &mut f64, n: usize, trajectory: &mut Trajectory) -> Status {
    for _ in 0..n {
        let s = i.do_step(*t, H);
        trajectory.statuses.push(s);
        if s != Status::Ok {
            return s;
        }
        *t += H;
        record(i, trajectory);
    }
    Status::Ok
}

const HOVER: f64 = 9.81;
const SAVE_AT: usize = 200;

/// The plant driven to the save point the same way every time: hover thrust, no torque.
fn to_save_point(name: &str) -> (Instance, f64) {
    let mut i = ready(&plant(), name);
    let mut t = 0.0;
    drive(&mut i, HOVER, [0.0; 3]);
    assert_eq!(
        run(&mut i, &mut t, SAVE_AT, &mut Trajectory::default()),
        Status::Ok
    );
    (i, t)
}

/// After the save point: other inputs than those that made it escape.
fn continue_gently(i: &mut Instance, t: f64) -> Trajectory {
    let mut trajectory = Trajectory::default();
    let mut t = t;
    record(i, &mut trajectory);
    drive(i, 10.0, [0.0, 0.01, -0.002]);
    assert_eq!(
        run(i, &mut t, scaled(300, 30), &mut trajectory),
        Status::Ok,
        "{:?}",
        i.log()
    );
    trajectory
}

#[test]
fn rollback_after_an_escape_is_bit_identical_to_a_fresh_run() {
    let (mut i, t_save) = to_save_point("rollback");
    let (s, saved) = i.get_state(ptr::null_mut());
    assert_eq!(s, Status::Ok);
    let bytes = i.serialize(saved).expect("serializes");

    // The escape: a large torque, w1 grows by 250 rad/s^2 and passes 50 rad/s after 0.2 s.
    drive(&mut i, HOVER, [5.0, 0.0, 0.0]);
    let mut t = t_save;
    let escape = run(&mut i, &mut t, 1000, &mut Trajectory::default());
    assert_eq!(escape, Status::Discard, "the plant reports the escape");
    let lines = i.log();
    assert!(
        lines
            .iter()
            .any(|l| l.status == 2 && l.text().contains("fmi2DoStep: the step from t =")),
        "{lines:?}"
    );
    let (s, last_good) = i.real_status(FMI2_LAST_SUCCESSFUL_TIME);
    assert_eq!(s, Status::Ok);
    assert!(
        last_good > t_save + 0.15 && last_good < t_save + 0.25,
        "escape at {last_good}"
    );
    assert_eq!(i.boolean_status(FMI2_TERMINATED), (Status::Ok, FMI2_TRUE));
    let diverged = i.fmu().vr("diverged");
    assert_eq!(i.get_boolean(&[diverged]), (Status::Ok, vec![1]));
    let (s, state) = i.get_real(&outputs(i.fmu()).0);
    assert_eq!(s, Status::Ok, "the last good state is finite and readable");
    assert!(state.iter().all(|v| v.is_finite()));
    assert_eq!(
        i.do_step(last_good, H),
        Status::Error,
        "no step after a discard"
    );
    i.log();

    // The fresh run: a new instance with the same start values, driven the same way.
    let (mut fresh, t_fresh) = to_save_point("fresh");
    assert_eq!(t_fresh.to_bits(), t_save.to_bits());
    let want = continue_gently(&mut fresh, t_fresh);

    // Restored in the same instance, twice (the handle stays valid).
    for round in 0..2 {
        assert_eq!(i.set_state(saved), Status::Ok, "{:?}", i.log());
        assert_eq!(
            i.real_status(FMI2_LAST_SUCCESSFUL_TIME),
            (Status::Ok, t_save)
        );
        assert_eq!(
            i.get_boolean(&[diverged]),
            (Status::Ok, vec![0]),
            "not diverged any more"
        );
        let got = continue_gently(&mut i, t_save);
        assert!(
            got.bit_identical(&want),
            "round {round}: restored run differs from the fresh run"
        );
    }

    // Deserialized into the same instance after another escape (the inputs are part of
    // the state: restored first, then the large torque again).
    assert_eq!(i.set_state(saved), Status::Ok);
    drive(&mut i, HOVER, [5.0, 0.0, 0.0]);
    let mut t = t_save;
    assert_eq!(
        run(&mut i, &mut t, 1000, &mut Trajectory::default()),
        Status::Discard
    );
    i.log();
    // Deserialized and restored, `instance` continues as the fresh run.
    let restores_the_fresh_run = |instance: &mut Instance, what: &str| {
        let (s, handle) = instance.deserialize(&bytes, ptr::null_mut());
        assert_eq!(s, Status::Ok, "{what}: {:?}", instance.log());
        assert_eq!(instance.set_state(handle), Status::Ok, "{what}");
        assert!(
            continue_gently(instance, t_save).bit_identical(&want),
            "{what}"
        );
    };
    restores_the_fresh_run(&mut i, "after deserialize");

    // Deserialized into a new instance, straight after fmi2Instantiate.
    restores_the_fresh_run(&mut Instance::expect(&plant(), "new"), "in a new instance");
    // And in a new instance of a plant set up differently (its own state is overwritten).
    let mut other = ready(&plant(), "other");
    assert_eq!(other.do_step(0.0, 0.5), Status::Ok);
    restores_the_fresh_run(&mut other, "over another run");
}

/// The saved state overwritten in place (fmi2GetFMUstate into an existing handle) rolls
/// back to the later time.
#[test]
fn a_state_handle_can_be_reused_for_a_later_state() {
    let (mut i, t) = to_save_point("reuse");
    let (_, handle) = i.get_state(ptr::null_mut());
    assert_eq!(i.do_step(t, 0.1), Status::Ok);
    let (s, same) = i.get_state(handle);
    assert_eq!((s, same), (Status::Ok, handle));
    assert_eq!(i.do_step(t + 0.1, 0.1), Status::Ok);
    assert_eq!(i.set_state(handle), Status::Ok);
    assert_eq!(
        i.real_status(FMI2_LAST_SUCCESSFUL_TIME),
        (Status::Ok, t + 0.1)
    );
}

/// For every FMU: save mid-run, run on, restore, run on with the same inputs: the same
/// outputs bit for bit; the same from bytes in a new instance; and continuing with other
/// inputs after the restore equals a fresh run with those inputs.
#[test]
fn every_fmu_restores_bit_for_bit_in_place_and_through_bytes() {
    for fmu in fmus() {
        let inputs = SeededInputs::new(fmu, 11);
        let other_inputs = SeededInputs::new(fmu, 12);
        let n = scaled(200, 20);
        let go = |i: &mut Instance, from: usize, inputs: &SeededInputs| -> Trajectory {
            let mut trajectory = Trajectory::default();
            for k in from..from + n {
                let t = k as f64 * H;
                inputs.apply(i, t);
                let s = i.do_step(t, H);
                assert_eq!(s, Status::Ok, "{}: {:?}", fmu.id, i.log());
                trajectory.statuses.push(s);
                record(i, &mut trajectory);
            }
            trajectory
        };
        let mut i = ready(fmu, "restore");
        go(&mut i, 0, &inputs);
        let (_, saved) = i.get_state(ptr::null_mut());
        let bytes = i.serialize(saved).unwrap();
        let want = go(&mut i, n, &inputs);
        assert_eq!(i.set_state(saved), Status::Ok);
        assert!(
            go(&mut i, n, &inputs).bit_identical(&want),
            "{}: in place",
            fmu.id
        );
        let mut j = Instance::expect(fmu, "restore-bytes");
        let (s, h) = j.deserialize(&bytes, ptr::null_mut());
        assert_eq!(s, Status::Ok);
        assert_eq!(j.set_state(h), Status::Ok);
        assert!(
            go(&mut j, n, &inputs).bit_identical(&want),
            "{}: through bytes",
            fmu.id
        );
        // Other inputs after the restore versus a fresh run switched at the same point.
        assert_eq!(i.set_state(saved), Status::Ok);
        let switched = go(&mut i, n, &other_inputs);
        let mut fresh = ready(fmu, "fresh");
        go(&mut fresh, 0, &inputs);
        assert!(
            go(&mut fresh, n, &other_inputs).bit_identical(&switched),
            "{}: switched inputs",
            fmu.id
        );
        let mut free: FmuState = saved;
        assert_eq!(i.free_state(&mut free), Status::Ok);
    }
}

/// The paper's escape (Fig. 3, d3 = +0.2) in the closed loop: all three FMUs rolled back to
/// a state before the escape, then the plant continues alone at hover: identical to a
/// fresh closed loop run to the same point and continued the same way.
#[test]
fn the_closed_loop_escape_rolls_back_for_all_its_fmus() {
    let set = sim::fmu_set(fmus());
    let save_at = 300;
    let mut l = sim::Loop::new(Scenario::Escape, &set, "escape");
    let mut scratch = Trajectory::default();
    for _ in 0..save_at {
        l.exchange();
        assert_eq!(l.step(&mut scratch), Status::Ok);
    }
    let t_save = l.t;
    let saved: Vec<FmuState> = l
        .instances
        .iter_mut()
        .map(|i| {
            let (s, h) = i.get_state(ptr::null_mut());
            assert_eq!(s, Status::Ok);
            h
        })
        .collect();
    let escape = loop {
        l.exchange();
        match l.step(&mut scratch) {
            Status::Ok if l.t < 5.0 => continue,
            other => break other,
        }
    };
    assert_eq!(escape, Status::Discard, "the escape is reported");
    assert!(l.t < 1.0, "well under 1 s: {}", l.t);
    for (i, h) in l.instances.iter_mut().zip(&saved) {
        assert_eq!(i.set_state(*h), Status::Ok, "{}: {:?}", i.fmu().id, i.log());
    }
    let hover = |l: &mut sim::Loop| {
        let t = l.t;
        let plant = l.instance("QuadrotorTool");
        drive(plant, HOVER, [0.0; 3]);
        let mut trajectory = Trajectory::default();
        let mut t = t;
        assert_eq!(
            run(plant, &mut t, scaled(200, 20), &mut trajectory),
            Status::Ok
        );
        trajectory
    };
    l.t = t_save;
    let got = hover(&mut l);
    let mut fresh = sim::Loop::new(Scenario::Escape, &set, "fresh");
    for _ in 0..save_at {
        fresh.exchange();
        assert_eq!(fresh.step(&mut Trajectory::default()), Status::Ok);
    }
    assert_eq!(fresh.t.to_bits(), t_save.to_bits());
    assert!(hover(&mut fresh).bit_identical(&got));
}
