//! Speeds the flow cannot run at fail the call at once, with the variable, its value and the
//! Mach limit in the log, instead of lattice steps that never end: the speed that sets the
//! lattice time step at initialization, a faster speed later in the run, and values that are
//! no numbers.

mod host;

use fmi2::ffi::fmi2Status;
use fmu_flow::variables::vr;
use host::{FlowInstance, Record, within};

/// The beam on a coarse grid (176 x 82 cells of 0.01 m) without the warm-up cache.
fn coarse_beam(name: &str) -> FlowInstance {
    let instance = FlowInstance::new(name);
    assert_eq!(instance.set_real(vr::RESOLUTION, 0.01), fmi2Status::OK);
    assert_eq!(instance.set_string(vr::CACHE_DIR, "off"), fmi2Status::OK);
    instance
}

/// The one error the instance logged, which must contain every one of `parts`.
fn assert_error_names(instance: &FlowInstance, parts: &[&str]) {
    let errors: Vec<Record> = instance
        .records()
        .into_iter()
        .filter(|r| r.status == fmi2Status::ERROR)
        .collect();
    assert_eq!(errors.len(), 1, "{errors:#?}");
    for part in parts {
        assert!(
            errors[0].message.contains(part),
            "\"{part}\" not in {:?}",
            errors[0].message
        );
    }
    assert_eq!(errors[0].category, "logStatusError");
}

#[test]
fn an_initial_speed_whose_time_step_is_absurd_fails_the_first_step_at_once() {
    let instance = coarse_beam("initial-speed");
    instance.enter_initialization(0.0);
    assert_eq!(instance.set_real(vr::SPEED, 1e6), fmi2Status::OK);
    assert_eq!(
        instance.exit_initialization(),
        fmi2Status::OK,
        "{:#?}",
        instance.records()
    );
    let instance = within(5, "a 0.005 s step at 1e6 m/s", move || {
        assert_eq!(instance.do_step(0.0, 0.005), fmi2Status::ERROR);
        instance
    });
    // dt = 0.01 m x 0.1 x (1/sqrt 3) / 1e6 m/s = 5.77e-10 s: 8.66e6 lattice steps.
    assert_error_names(
        &instance,
        &[
            "speed = 1000000 m/s",
            "mach_limit = 0.1",
            "lattice time step of 5.774e-10 s",
            "8.660e6 lattice steps",
        ],
    );
}

#[test]
fn a_max_speed_whose_time_step_is_absurd_fails_the_warm_up_at_once() {
    let instance = coarse_beam("max-speed");
    assert_eq!(instance.set_real(vr::MAX_SPEED, 1e6), fmi2Status::OK);
    assert_eq!(instance.set_real(vr::WARMUP_TIME, 0.01), fmi2Status::OK);
    instance.enter_initialization(0.0);
    let instance = within(5, "a 0.01 s warm-up at a max_speed of 1e6 m/s", move || {
        assert_eq!(instance.exit_initialization(), fmi2Status::ERROR);
        instance
    });
    assert_error_names(
        &instance,
        &["warmup_time", "max_speed = 1000000 m/s", "mach_limit = 0.1"],
    );
}

#[test]
fn a_speed_faster_than_the_time_step_allows_fails_the_step_with_the_lattice_mach_number() {
    let instance = coarse_beam("faster-later");
    instance.enter_initialization(0.0);
    assert_eq!(instance.exit_initialization(), fmi2Status::OK);
    assert_eq!(instance.do_step(0.0, 0.005), fmi2Status::OK);
    assert_eq!(instance.set_real(vr::SPEED, 1e6), fmi2Status::OK);
    let instance = within(5, "a step at 1e6 m/s", move || {
        assert_eq!(instance.do_step(0.005, 0.005), fmi2Status::ERROR);
        instance
    });
    assert_error_names(&instance, &["speed = 1000000 m/s", "lattice Mach", "> 0.4"]);
}

#[test]
fn a_speed_that_is_no_number_is_refused_when_set() {
    let instance = coarse_beam("not-a-number");
    for value in [f64::NAN, f64::INFINITY, -1.0] {
        assert_eq!(instance.set_real(vr::SPEED, value), fmi2Status::ERROR);
    }
    let refused = instance.logged("variable \"speed\"");
    assert_eq!(refused.len(), 3, "{:#?}", instance.records());
    assert!(
        refused[0].message.contains("NaN is not finite"),
        "{refused:#?}"
    );
    assert!(
        refused[1].message.contains("inf is not finite"),
        "{refused:#?}"
    );
    assert!(
        refused[2].message.contains("outside [0, inf]"),
        "{refused:#?}"
    );
}
