//! The packaged Vehicle FMU through its C ABI: results independent of the communication
//! step, a clean end of the run at standstill (or, with `at_standstill = hold`, the car at
//! rest and fmi2OK after it), fmpy's validation, and the braking figures of the study's
//! scenario A with zero aero and with a speed-squared stand-in aero law.

use e2e::artifacts::vehicle_fmu;
use e2e::fmu::LoadedFmu;
use e2e::host::{Instance, instantiate};
use e2e::python::assert_fmpy_validates;
use fmi2::ffi::*;

const OUTPUTS: [&str; 8] = [
    "x",
    "vx",
    "ax",
    "pitch",
    "heave",
    "Fz_front",
    "Fz_rear",
    "slip_front",
];

fn started<'a>(fmu: &'a LoadedFmu, name: &str, aero: [f64; 3]) -> Instance<'a> {
    let instance = instantiate(fmu, name);
    instance.set_reals(&[
        ("aero_Fx", aero[0]),
        ("aero_Fz", aero[1]),
        ("aero_My", aero[2]),
    ]);
    instance.initialize(0.0, None);
    instance
}

#[test]
fn the_trajectory_does_not_depend_on_the_communication_step() {
    let fmu = LoadedFmu::load(&vehicle_fmu());
    let aero = [-500.0, -300.0, 80.0];
    let sample = |step: f64| -> Vec<Vec<f64>> {
        let instance = started(&fmu, &format!("h={step}"), aero);
        let per_sample = (0.02 / step).round() as usize;
        let mut rows = Vec::new();
        for n in 0..(2.0 / step).round() as usize {
            assert_eq!(instance.do_step(n as f64 * step, step), fmi2Status::OK);
            if (n + 1) % per_sample == 0 {
                rows.push(instance.reals(&OUTPUTS));
            }
        }
        rows
    };
    let reference = sample(0.001);
    for step in [0.005, 0.02] {
        let rows = sample(step);
        assert_eq!(rows.len(), reference.len());
        let mut worst: f64 = 0.0;
        for (row, want) in rows.iter().zip(&reference) {
            for (k, (got, want)) in row.iter().zip(want).enumerate() {
                let scale = reference
                    .iter()
                    .map(|r| r[k].abs())
                    .fold(0.0, f64::max)
                    .max(1e-300);
                worst = worst.max((got - want).abs() / scale);
            }
        }
        println!("communication step {step} s vs 0.001 s: worst relative difference {worst:.2e}");
        assert!(worst < 1e-6, "step {step}: {worst:e}");
    }
}

/// Brakes from 40.31 m/s until the FMU ends the run; aero from `aero(vx)`.
fn stop(fmu: &LoadedFmu, mode: i32, aero: impl Fn(f64) -> [f64; 3]) -> (f64, f64, f64) {
    let instance = instantiate(fmu, "stop");
    assert_eq!(
        instance.set_integer(&[fmu.vr("brake_mode")], &[mode]),
        fmi2Status::OK
    );
    let a0 = aero(40.31);
    instance.set_reals(&[("aero_Fx", a0[0]), ("aero_Fz", a0[1]), ("aero_My", a0[2])]);
    instance.initialize(0.0, None);
    let step = 0.005;
    let mut max_deceleration: f64 = 0.0;
    for n in 0..4000 {
        let vx = instance.reals(&["vx"])[0];
        let a = aero(vx);
        instance.set_reals(&[("aero_Fx", a[0]), ("aero_Fz", a[1]), ("aero_My", a[2])]);
        let status = instance.do_step(n as f64 * step, step);
        max_deceleration = max_deceleration.max(-instance.reals(&["ax"])[0]);
        if status == fmi2Status::DISCARD {
            assert_eq!(
                instance.boolean_status(fmi2StatusKind::TERMINATED),
                (fmi2Status::OK, fmi2True)
            );
            let (_, at) = instance.real_status(fmi2StatusKind::LAST_SUCCESSFUL_TIME);
            let distance = instance.reals(&["distance"])[0];
            assert_eq!(instance.get_boolean(&[fmu.vr("stopped")]).1, [fmi2True]);
            return (distance, at, max_deceleration / 9.80665);
        }
        assert_eq!(status, fmi2Status::OK);
    }
    panic!("the car did not stop in 20 s");
}

#[test]
fn scenario_a_braking_figures_next_to_the_experiment() {
    let fmu = LoadedFmu::load(&vehicle_fmu());
    // Stand-in aero until the Flow FMU exists: rho = 1.225 kg/m^3, Cd A = 0.6 m^2, downforce
    // area 0.5 m^2, no pitching moment.
    let quadratic = |vx: f64| {
        let q = 0.5 * 1.225 * vx * vx;
        [-0.6 * q, -0.5 * q, 0.0]
    };
    let none = |_: f64| [0.0; 3];
    println!("scenario A (wing stationary)        distance   time to stop   max deceleration");
    println!("experiment (study, Table 6)           111 m        5.34 s          1.00 g");
    let mut results = Vec::new();
    for (label, mode) in [("lock", 1), ("abs", 2)] {
        for (aero_label, with_aero) in [("zero aero", false), ("v^2 aero law", true)] {
            let (distance, time, deceleration) = if with_aero {
                stop(&fmu, mode, quadratic)
            } else {
                stop(&fmu, mode, none)
            };
            println!(
                "{:<34} {distance:>7.2} m    {time:>6.3} s       {deceleration:>6.3} g",
                format!("{label}, {aero_label}")
            );
            results.push((distance, time, deceleration));
        }
    }
    for (distance, time, deceleration) in &results {
        assert!(
            (90.0..140.0).contains(distance)
                && (4.0..7.0).contains(time)
                && (0.6..1.2).contains(deceleration)
        );
    }
    assert!(results[1].0 < results[0].0, "aero drag shortens the stop");
    assert!(
        results[2].0 < results[0].0,
        "ABS stops shorter than locking"
    );
}

#[test]
fn fmpy_validates_the_vehicle() {
    assert_fmpy_validates(&vehicle_fmu());
}

#[test]
fn saved_and_serialized_states_reproduce_a_stop_bit_for_bit() {
    let fmu = LoadedFmu::load(&vehicle_fmu());
    let instance = started(&fmu, "rewind", [-400.0, -200.0, 0.0]);
    let step = 0.005;
    let run = |from: usize, to: usize| -> Vec<u64> {
        (from..to)
            .flat_map(|n| {
                assert_eq!(instance.do_step(n as f64 * step, step), fmi2Status::OK);
                instance
                    .reals(&OUTPUTS)
                    .into_iter()
                    .map(f64::to_bits)
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    run(0, 100);
    let (status, mut saved) = instance.get_state();
    assert_eq!(status, fmi2Status::OK);
    let (status, bytes) = instance.serialize_state(saved);
    assert_eq!(status, fmi2Status::OK);
    let first = run(100, 300);
    assert_eq!(instance.set_state(saved), fmi2Status::OK);
    assert_eq!(run(100, 300), first, "get/set state");
    let other = instantiate(&fmu, "copy");
    let (status, mut restored) = other.deserialize_state(&bytes);
    assert_eq!(status, fmi2Status::OK);
    assert_eq!(other.set_state(restored), fmi2Status::OK);
    let copy: Vec<u64> = (100..300)
        .flat_map(|n| {
            assert_eq!(other.do_step(n as f64 * step, step), fmi2Status::OK);
            other
                .reals(&OUTPUTS)
                .into_iter()
                .map(f64::to_bits)
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(copy, first, "serialized state in another instance");
    assert_eq!(instance.free_state(&mut saved), fmi2Status::OK);
    assert_eq!(other.free_state(&mut restored), fmi2Status::OK);
}

/// Brakes from 10 m/s with `at_standstill` set to `item`, stepping 0.005 s up to 4 s or
/// until a step does not return OK; returns the statuses and, after each step, the outputs
/// that say whether the car moves.
fn brake_to_standstill(fmu: &LoadedFmu, item: &str) -> (Vec<fmi2Status>, Vec<[f64; 8]>) {
    let instance = instantiate(fmu, item);
    instance.set_reals(&[("v0", 10.0)]);
    assert_eq!(
        instance.set_integer(
            &[fmu.vr("at_standstill")],
            &[fmu.enumeration_item("AtStandstill", item)]
        ),
        fmi2Status::OK
    );
    instance.initialize(0.0, None);
    let step = 0.005;
    let (mut statuses, mut rows) = (Vec::new(), Vec::new());
    for n in 0..800 {
        let status = instance.do_step(n as f64 * step, step);
        statuses.push(status);
        let values = instance.reals(&[
            "x",
            "vx",
            "ax",
            "heave",
            "heave_rate",
            "pitch",
            "pitch_rate",
            "omega_front",
        ]);
        rows.push(values.try_into().expect("eight outputs"));
        if status != fmi2Status::OK {
            if item == "terminate" {
                assert_eq!(
                    instance.boolean_status(fmi2StatusKind::TERMINATED),
                    (fmi2Status::OK, fmi2True)
                );
            }
            break;
        }
    }
    (statuses, rows)
}

#[test]
fn at_standstill_terminate_ends_the_run_and_hold_stays_at_rest_with_ok() {
    let fmu = LoadedFmu::load(&vehicle_fmu());
    let declared = fmu
        .description
        .variable("at_standstill")
        .and_then(|v| v.enumeration.as_ref());
    assert_eq!(
        declared.and_then(|e| e.start),
        Some(fmu.enumeration_item("AtStandstill", "terminate")),
        "terminate is the default"
    );

    let (statuses, terminating) = brake_to_standstill(&fmu, "terminate");
    let stop = statuses.len() - 1;
    assert_eq!(statuses[stop], fmi2Status::DISCARD, "the last step");
    assert!(statuses[..stop].iter().all(|s| *s == fmi2Status::OK));

    let (statuses, rows) = brake_to_standstill(&fmu, "hold");
    assert_eq!(
        statuses.len(),
        800,
        "hold runs to the end; the last step returned {:?}",
        statuses.last()
    );
    assert!(statuses.iter().all(|s| *s == fmi2Status::OK));
    println!(
        "stopped after {} steps of 0.005 s at x = {:.3} m; held {} steps more",
        stop + 1,
        terminating[stop][0],
        800 - stop - 1
    );
    assert!(stop + 1 < 400, "the stop leaves at least 2 s of holding");
    // Up to the stop, hold and terminate are the same car, bit for bit, and they stop at the
    // same place (the hold zeroes the body's remaining rates at the stop).
    assert_eq!(rows[..stop], terminating[..stop]);
    assert_eq!(rows[stop][..2], terminating[stop][..2]);
    // From the stop on: the same place, no speed, no acceleration, nothing moving.
    let held = rows[stop];
    assert_eq!(held[1], 0.0, "vx");
    for (n, row) in rows.iter().enumerate().skip(stop) {
        assert_eq!(row, &held, "step {n} after the stop");
    }
    assert_eq!([held[2], held[4], held[6], held[7]], [0.0; 4]);
}
