//! The quasi-steady model holds its map's edge values for inputs beyond the map; the log
//! says so once per variable, with the value and the map's range, and never for inputs inside.

mod host;

use fmi2::ffi::fmi2Status;
use fmu_flow::variables::vr;
use host::{FlowInstance, Record};

/// A quasi-steady instance of `configuration` in initialization mode, from the crate's maps.
fn quasi_steady(configuration: &str) -> FlowInstance {
    let instance = FlowInstance::new(configuration);
    assert_eq!(
        instance.set_string(vr::CONFIGURATION, configuration),
        fmi2Status::OK
    );
    assert_eq!(
        instance.set_string(vr::MODEL, "quasi-steady"),
        fmi2Status::OK
    );
    instance.enter_initialization(0.0);
    instance
}

/// The warnings logged so far.
fn warnings(instance: &FlowInstance) -> Vec<Record> {
    let mut records = instance.records();
    records.retain(|r| r.status == fmi2Status::WARNING);
    for record in &records {
        assert_eq!(record.category, "logStatusWarning", "{record:?}");
    }
    records
}

/// Steps from `*time` by 0.005 s, which must succeed.
fn step(instance: &FlowInstance, time: &mut f64) {
    assert_eq!(
        instance.do_step(*time, 0.005),
        fmi2Status::OK,
        "{:#?}",
        instance.records()
    );
    *time += 0.005;
}

#[test]
fn car_inputs_beyond_the_map_warn_once_per_variable() {
    let instance = quasi_steady("car");
    assert_eq!(instance.set_real(vr::SPEED, 30.0), fmi2Status::OK);
    assert_eq!(instance.set_real(vr::PITCH, 0.05), fmi2Status::OK);
    assert_eq!(
        instance.exit_initialization(),
        fmi2Status::OK,
        "{:#?}",
        instance.records()
    );
    let first = warnings(&instance);
    assert_eq!(first.len(), 1, "{first:#?}");
    for part in ["pitch = 0.05 rad", "[0, 0.03] rad", "held at"] {
        assert!(
            first[0].message.contains(part),
            "\"{part}\" not in {first:#?}"
        );
    }
    let mut time = 0.0;
    step(&instance, &mut time);
    assert_eq!(instance.set_real(vr::PITCH, 0.06), fmi2Status::OK);
    step(&instance, &mut time);
    assert_eq!(warnings(&instance).len(), 1, "{:#?}", warnings(&instance));
    assert_eq!(instance.set_real(vr::HEAVE, -0.03), fmi2Status::OK);
    assert_eq!(instance.set_real(vr::WING_ANGLE, 1.2), fmi2Status::OK);
    step(&instance, &mut time);
    step(&instance, &mut time);
    let all = warnings(&instance);
    assert_eq!(all.len(), 3, "{all:#?}");
    let about = |variable: &str| {
        all.iter()
            .filter(|r| r.message.starts_with(&format!("{variable} = ")))
            .count()
    };
    assert_eq!(
        (about("pitch"), about("heave"), about("wing_angle")),
        (1, 1, 1),
        "{all:#?}"
    );
    assert!(
        all.iter()
            .any(|r| r.message.contains("heave = -0.03 m") && r.message.contains("[-0.015, 0] m")),
        "{all:#?}"
    );
    assert!(
        all.iter()
            .any(|r| r.message.contains("wing_angle = 1.2 rad")
                && r.message.contains("0.0 to 50.0 degrees")),
        "{all:#?}"
    );
}

#[test]
fn a_beam_moving_faster_than_the_map_reaches_warns_once() {
    let instance = quasi_steady("beam");
    assert_eq!(
        instance.exit_initialization(),
        fmi2Status::OK,
        "{:#?}",
        instance.records()
    );
    let mut time = 0.0;
    step(&instance, &mut time);
    // atan(4 / 4) = 45 degrees, beyond the map's 20.
    assert_eq!(instance.set_real(vr::HEAVE_RATE, 4.0), fmi2Status::OK);
    step(&instance, &mut time);
    assert_eq!(instance.set_real(vr::HEAVE_RATE, -5.0), fmi2Status::OK);
    step(&instance, &mut time);
    let all = warnings(&instance);
    assert_eq!(all.len(), 1, "{all:#?}");
    for part in [
        "heave_rate = 4 m/s",
        "speed = 4 m/s",
        "45.0 degrees",
        "20.0 degrees",
    ] {
        assert!(all[0].message.contains(part), "\"{part}\" not in {all:#?}");
    }
}

#[test]
fn inputs_inside_the_maps_give_no_warning() {
    let car = quasi_steady("car");
    for (vr, value) in [
        (vr::SPEED, 30.0),
        (vr::PITCH, 0.01),
        (vr::HEAVE, -0.01),
        (vr::WING_ANGLE, 0.5),
    ] {
        assert_eq!(car.set_real(vr, value), fmi2Status::OK);
    }
    assert_eq!(car.exit_initialization(), fmi2Status::OK);
    let beam = quasi_steady("beam");
    assert_eq!(beam.set_real(vr::HEAVE_RATE, 1.0), fmi2Status::OK);
    assert_eq!(beam.exit_initialization(), fmi2Status::OK);
    let mut time = 0.0;
    for _ in 0..3 {
        let mut beam_time = time;
        step(&car, &mut time);
        step(&beam, &mut beam_time);
    }
    assert!(warnings(&car).is_empty(), "{:#?}", warnings(&car));
    assert!(warnings(&beam).is_empty(), "{:#?}", warnings(&beam));
    let (status, lift) = beam.get_real(vr::FZ);
    assert_eq!(status, fmi2Status::OK);
    assert!(lift != 0.0, "the beam's map gives a lift at 14 degrees");
}
