//! Getting and setting values of every FMI type through the C ABI, and every bad argument:
//! NULL arrays, unknown value references, non-finite and out-of-range values, variables that
//! may not be set in the current state. A refused call changes nothing.

use e2e::artifacts::{fault_injector_fmu, oscillator_fmu, vehicle_fmu};
use e2e::fmu::LoadedFmu;
use e2e::host::instantiate;
use fmi2::ffi::*;

#[test]
fn every_type_round_trips_and_starts_at_its_start_value() {
    let fmu = LoadedFmu::load(&fault_injector_fmu());
    let instance = instantiate(&fmu, "types");
    let (label, mode, flag, flag_out, steps) = (
        fmu.vr("label"),
        fmu.vr("mode"),
        fmu.vr("flag"),
        fmu.vr("flag_out"),
        fmu.vr("steps"),
    );
    assert_eq!(
        instance.set_string(&[label], &["a label with ünïcode"]),
        fmi2Status::OK
    );
    assert_eq!(instance.set_integer(&[mode], &[2]), fmi2Status::OK);
    assert_eq!(instance.set_boolean(&[flag], &[0]), fmi2Status::OK);
    instance.initialize(0.0, None);
    assert_eq!(instance.reals(&["gain", "u", "y"]), [1.0, 0.0, 0.0]);
    assert_eq!(
        instance.get_string(&[label]),
        (fmi2Status::OK, vec![Some("a label with ünïcode".into())])
    );
    assert_eq!(
        instance.get_integer(&[mode, steps]),
        (fmi2Status::OK, vec![2, 0])
    );
    assert_eq!(
        instance.get_boolean(&[flag, flag_out]),
        (fmi2Status::OK, vec![0, 0])
    );
    instance.set_reals(&[("u", 3.0)]);
    assert_eq!(instance.do_step(0.0, 0.5), fmi2Status::OK);
    assert_eq!(instance.reals(&["y"]), [1.5]);
    assert_eq!(instance.get_integer(&[steps]), (fmi2Status::OK, vec![1]));
}

#[test]
fn nvr_zero_is_a_no_op_even_with_null_arrays() {
    let fmu = LoadedFmu::load(&fault_injector_fmu());
    let instance = instantiate(&fmu, "empty");
    instance.initialize(0.0, None);
    let c = instance.component;
    let vr = std::ptr::null();
    use std::ptr::{null, null_mut};
    unsafe {
        assert_eq!((fmu.api.fmi2GetReal)(c, vr, 0, null_mut()), fmi2Status::OK);
        assert_eq!((fmu.api.fmi2SetReal)(c, vr, 0, null()), fmi2Status::OK);
        assert_eq!(
            (fmu.api.fmi2GetInteger)(c, vr, 0, null_mut()),
            fmi2Status::OK
        );
        assert_eq!((fmu.api.fmi2SetInteger)(c, vr, 0, null()), fmi2Status::OK);
        assert_eq!(
            (fmu.api.fmi2GetBoolean)(c, vr, 0, null_mut()),
            fmi2Status::OK
        );
        assert_eq!((fmu.api.fmi2SetBoolean)(c, vr, 0, null()), fmi2Status::OK);
        assert_eq!(
            (fmu.api.fmi2GetString)(c, vr, 0, null_mut()),
            fmi2Status::OK
        );
        assert_eq!((fmu.api.fmi2SetString)(c, vr, 0, null()), fmi2Status::OK);
    }
}

#[test]
fn null_arrays_with_nvr_above_zero_are_errors_not_crashes() {
    let fmu = LoadedFmu::load(&fault_injector_fmu());
    let instance = instantiate(&fmu, "nulls");
    instance.initialize(0.0, None);
    let c = instance.component;
    let vr = [fmu.vr("y")];
    let mut real = [0.0];
    use std::ptr::{null, null_mut};
    unsafe {
        assert_eq!(
            (fmu.api.fmi2GetReal)(c, null(), 1, real.as_mut_ptr()),
            fmi2Status::ERROR
        );
        assert_eq!(
            (fmu.api.fmi2GetReal)(c, vr.as_ptr(), 1, null_mut()),
            fmi2Status::ERROR
        );
        assert_eq!(
            (fmu.api.fmi2SetReal)(c, vr.as_ptr(), 1, null()),
            fmi2Status::ERROR
        );
        assert_eq!(
            (fmu.api.fmi2SetString)(c, vr.as_ptr(), 1, null()),
            fmi2Status::ERROR
        );
        let null_string: [fmi2String; 1] = [null()];
        let label = [fmu.vr("label")];
        assert_eq!(instance.reset(), fmi2Status::OK);
        assert_eq!(
            (fmu.api.fmi2SetString)(c, label.as_ptr(), 1, null_string.as_ptr()),
            fmi2Status::ERROR
        );
        assert_eq!((fmu.api.fmi2GetFMUstate)(c, null_mut()), fmi2Status::ERROR);
        assert_eq!(
            (fmu.api.fmi2SetDebugLogging)(c, fmi2True, 2, null()),
            fmi2Status::ERROR
        );
    }
    assert!(instance.logged("is NULL"));
}

#[test]
fn bad_values_are_refused_and_change_nothing() {
    let fmu = LoadedFmu::load(&oscillator_fmu());
    let instance = instantiate(&fmu, "bad values");
    let (m, k, force) = (fmu.vr("m"), fmu.vr("k"), fmu.vr("force"));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(instance.set_real(&[m], &[bad]), fmi2Status::ERROR);
    }
    assert!(instance.logged("is not finite"));
    // Below the declared minimum.
    assert_eq!(instance.set_real(&[k], &[-1.0]), fmi2Status::ERROR);
    assert!(instance.logged("outside [0, inf]"));
    // All or nothing: a good value next to a bad one is not written either.
    assert_eq!(
        instance.set_real(&[m, k], &[5.0, f64::NAN]),
        fmi2Status::ERROR
    );
    // Unknown value reference, and a Real value reference used as Integer.
    assert_eq!(instance.set_real(&[m, 777], &[5.0, 1.0]), fmi2Status::ERROR);
    assert!(instance.logged("value reference 777 is not a Real variable"));
    assert_eq!(instance.set_integer(&[m], &[5]), fmi2Status::ERROR);
    instance.initialize(0.0, None);
    assert_eq!(
        instance.reals(&["m", "k"]),
        [1.0, 1.0],
        "refused calls changed values"
    );
    // After initialization: a fixed parameter and an output cannot be set, an input can.
    assert_eq!(instance.set_real(&[m], &[2.0]), fmi2Status::ERROR);
    assert!(instance.logged("\"m\" (Parameter, Fixed) cannot be set in state StepComplete"));
    assert_eq!(instance.set_real(&[fmu.vr("x")], &[2.0]), fmi2Status::ERROR);
    assert_eq!(instance.set_real(&[force], &[2.0]), fmi2Status::OK);
    // None of this broke the instance: it steps on.
    assert_eq!(instance.do_step(0.0, 0.1), fmi2Status::OK);
    assert_eq!(instance.get_real(&[999]).0, fmi2Status::ERROR);
    assert_eq!(instance.do_step(0.1, 0.1), fmi2Status::OK);
}

#[test]
fn out_of_range_integers_and_enumeration_items_are_refused() {
    let fmu = LoadedFmu::load(&fault_injector_fmu());
    let instance = instantiate(&fmu, "enumeration");
    let mode = fmu.vr("mode");
    assert_eq!(instance.set_integer(&[mode], &[3]), fmi2Status::ERROR);
    assert!(instance.logged("3 is not an item of enumeration Mode"));
    assert_eq!(
        instance.set_integer(&[fmu.vr("steps")], &[3]),
        fmi2Status::ERROR
    );
    assert_eq!(
        instance.set_real(&[fmu.vr("gain")], &[1e6]),
        fmi2Status::ERROR
    );
    instance.initialize(0.0, None);
    assert_eq!(instance.get_integer(&[mode]), (fmi2Status::OK, vec![1]));
}

#[test]
fn a_parameter_outside_its_declared_range_is_refused_when_set_with_its_name() {
    let fmu = LoadedFmu::load(&oscillator_fmu());
    let instance = instantiate(&fmu, "massless");
    // The mass must be positive: the variable declares the smallest f64 above 0 as its min.
    assert_eq!(instance.set_real(&[fmu.vr("m")], &[0.0]), fmi2Status::ERROR);
    assert!(
        instance.logged("variable \"m\": value 0 is outside [5e-324, inf]"),
        "{:#?}",
        instance.log.records()
    );
}

#[test]
fn an_invalid_parameter_fails_initialization_with_its_name() {
    // Each value is in its declared range, but together they put the centre of gravity
    // behind the rear axle, which only initialization can tell.
    let fmu = LoadedFmu::load(&vehicle_fmu());
    let instance = instantiate(&fmu, "tail-heavy");
    instance.set_reals(&[("cg_to_front_axle", 3.0)]);
    assert_eq!(instance.setup(0.0, None), fmi2Status::OK);
    assert_eq!(instance.enter_initialization(), fmi2Status::OK);
    assert_eq!(instance.exit_initialization(), fmi2Status::ERROR);
    assert!(
        instance.logged("cg_to_front_axle"),
        "{:#?}",
        instance.log.records()
    );
    // The instance is now in the error state: only reset, free, getters and states remain.
    assert_eq!(instance.do_step(0.0, 0.1), fmi2Status::ERROR);
    assert_eq!(instance.reset(), fmi2Status::OK);
    instance.initialize(0.0, None);
    assert_eq!(instance.do_step(0.0, 0.1), fmi2Status::OK);
}
