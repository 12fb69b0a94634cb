//! The vehicle model against analytic references: static axle loads, steady-braking load
//! transfer and pitch, a locked-wheel stop on sliding friction, and substep convergence.

use fmu_vehicle::integrator::{Advance, Simulation};
use fmu_vehicle::model::AeroLoads;
use fmu_vehicle::params::{BrakeMode, GRAVITY, VehicleParameters};

/// Runs until the car stops (or `limit` s); returns the simulation at the end.
fn run(params: VehicleParameters, step: f64, limit: f64) -> Simulation {
    let mut sim = Simulation::start(params, AeroLoads::default(), 0.0).expect("starts");
    let mut time = 0.0;
    for n in 0..(limit / step).round() as u64 {
        time = n as f64 * step;
        if let Advance::Stopped(_) = sim.advance(time, step) {
            return sim;
        }
    }
    let _ = time;
    sim
}

#[test]
fn static_axle_loads_follow_the_cg_position() {
    for share in [0.44, 0.55] {
        let params = VehicleParameters {
            cg_to_front_axle: share * 2.37,
            initial_speed: 0.0,
            ..VehicleParameters::default()
        };
        let sim = Simulation::start(params.clone(), AeroLoads::default(), 0.0).expect("starts");
        let b = params.cg_to_rear_axle();
        let front = params.sprung_mass * GRAVITY * b / params.wheelbase
            + params.unsprung_mass_front * GRAVITY;
        let rear = params.sprung_mass * GRAVITY * params.cg_to_front_axle / params.wheelbase
            + params.unsprung_mass_rear * GRAVITY;
        let (got_front, got_rear) = (sim.eval.fz_front, sim.eval.fz_rear);
        println!(
            "CG at {share} L: front {got_front:.3} N (analytic {front:.3}), rear {got_rear:.3} N (analytic {rear:.3})"
        );
        assert!(
            (got_front - front).abs() < 1e-6 * front,
            "front {got_front} vs {front}"
        );
        assert!(
            (got_rear - rear).abs() < 1e-6 * rear,
            "rear {got_rear} vs {rear}"
        );
        assert!(
            sim.eval.heave_acc.abs() < 1e-9 && sim.eval.pitch_acc.abs() < 1e-9,
            "in equilibrium"
        );
    }
}

#[test]
fn steady_braking_transfers_load_and_pitches_as_the_analytic_model() {
    // Brake torques well below lock: after the ramp the deceleration is steady.
    let params = VehicleParameters {
        brake_torque_front: 1000.0,
        brake_torque_rear: 450.0,
        ..VehicleParameters::default()
    };
    let static_loads = fmu_vehicle::model::Model::new(params.clone()).static_axle_loads();
    let sim = run(params.clone(), 0.01, 3.0);
    let eval = sim.eval;
    assert!(
        eval.slip_front.abs() < 0.05 && eval.slip_rear.abs() < 0.05,
        "not locked: {eval:?}"
    );
    let mass = params.total_mass();
    let unsprung = params.unsprung_mass_front + params.unsprung_mass_rear;
    let cg_height =
        (params.sprung_mass * params.cg_height + unsprung * params.tyre.free_radius) / mass;
    let transfer = -eval.ax * mass * cg_height / params.wheelbase;
    let measured = eval.fz_front - static_loads.0;
    let measured_rear = static_loads.1 - eval.fz_rear;
    println!(
        "ax = {:.4} m/s^2: transfer {measured:.2} N front, {measured_rear:.2} N rear, analytic m a h / L = {transfer:.2} N",
        eval.ax
    );
    assert!(
        (measured - transfer).abs() < 0.01 * transfer,
        "front transfer {measured} vs {transfer}"
    );
    assert!(
        (measured_rear - transfer).abs() < 0.01 * transfer,
        "rear transfer {measured_rear} vs {transfer}"
    );
    // Pitch from the springs and tyres in series: front down, rear up.
    let k_tyre = params.tyre.vertical_stiffness;
    let front_down = transfer / (2.0 * params.spring_rate_front) + transfer / (2.0 * k_tyre);
    let rear_up = transfer / (2.0 * params.spring_rate_rear) + transfer / (2.0 * k_tyre);
    let pitch = (front_down + rear_up) / params.wheelbase;
    println!("pitch {:.6} rad, analytic {pitch:.6} rad", sim.state.pitch);
    assert!(
        (sim.state.pitch - pitch).abs() < 0.02 * pitch,
        "pitch {} vs {pitch}",
        sim.state.pitch
    );
}

#[test]
fn wheels_locked_from_the_start_stop_as_the_sliding_friction_law_integrates() {
    let params = VehicleParameters {
        brake_ramp_time: 0.0,
        brake_torque_front: 10_000.0,
        brake_torque_rear: 10_000.0,
        tyre: fmu_vehicle::tyre::Tyre {
            rolling_resistance: 0.0,
            ..fmu_vehicle::tyre::Tyre::study_default()
        },
        ..VehicleParameters::default()
    };
    // A locked wheel slides at the car's speed v, so the deceleration is
    // mu g / (1 + decay v / V0): integrated from v0 to rest,
    // distance = (v0^2 / 2 + decay v0^3 / (3 V0)) / (mu g) and
    // time = (v0 + decay v0^2 / (2 V0)) / (mu g).
    let mu = params.tyre.road_magic_formula().sliding_coefficient();
    let decay = params.tyre.friction_speed_decay / fmu_vehicle::tyre::FRICTION_REFERENCE_SPEED;
    assert!(
        decay > 0.0,
        "the study's tyre loses grip with sliding speed"
    );
    let v0 = params.initial_speed;
    let expected = (v0 * v0 / 2.0 + decay * v0.powi(3) / 3.0) / (mu * GRAVITY);
    let expected_time = (v0 + decay * v0 * v0 / 2.0) / (mu * GRAVITY);
    let sim = run(params, 0.005, 20.0);
    assert!(sim.stopped);
    let distance = sim.state.x - sim.start_x;
    println!(
        "sliding mu {mu:.5}: stopped after {distance:.3} m in {:.3} s, analytic {expected:.3} m in {expected_time:.3} s",
        sim.time
    );
    assert!(
        (distance - expected).abs() < 0.005 * expected,
        "{distance} vs {expected}"
    );
    assert!(
        (sim.time - expected_time).abs() < 0.01 * expected_time,
        "{} vs {expected_time}",
        sim.time
    );
}

#[test]
fn halving_the_substep_changes_the_stop_by_less_than_a_centimetre() {
    let distance = |substep: f64| {
        let sim = run(
            VehicleParameters {
                substep,
                ..VehicleParameters::default()
            },
            0.005,
            20.0,
        );
        assert!(sim.stopped);
        (sim.state.x - sim.start_x, sim.time)
    };
    let (coarse, t_coarse) = distance(2.0e-4);
    let (fine, t_fine) = distance(1.0e-4);
    println!(
        "stop: {coarse:.4} m / {t_coarse:.4} s at 0.2 ms, {fine:.4} m / {t_fine:.4} s at 0.1 ms"
    );
    assert!((coarse - fine).abs() < 0.01, "{coarse} vs {fine}");
}

#[test]
fn abs_holds_the_peak_slip_and_stops_shorter_than_locking() {
    let lock = run(VehicleParameters::default(), 0.005, 20.0);
    let params = VehicleParameters {
        brake_mode: BrakeMode::Abs,
        ..VehicleParameters::default()
    };
    let target = fmu_vehicle::model::Model::new(params.clone()).abs_target_slip();
    let mut sim = Simulation::start(params, AeroLoads::default(), 0.0).expect("starts");
    let mut slips = Vec::new();
    for n in 0..4000 {
        let time = n as f64 * 0.005;
        if let Advance::Stopped(_) = sim.advance(time, 0.005) {
            break;
        }
        if (1.0..3.0).contains(&(time + 0.005)) {
            slips.push((sim.eval.slip_front, sim.eval.slip_rear));
        }
    }
    assert!(sim.stopped);
    assert!(slips.len() > 300, "{} samples", slips.len());
    let worst = slips
        .iter()
        .map(|(f, r)| (f - target).abs().max((r - target).abs()))
        .fold(0.0, f64::max);
    let (lock_distance, abs_distance) = (lock.state.x - lock.start_x, sim.state.x - sim.start_x);
    println!(
        "ABS target slip {target:.4}, worst deviation {worst:.2e} over {} samples; stop {abs_distance:.2} m (lock: {lock_distance:.2} m)",
        slips.len()
    );
    assert!(worst < 0.02, "slip strays {worst} from {target}");
    assert!(
        abs_distance < lock_distance - 1.0,
        "ABS {abs_distance} m vs lock {lock_distance} m"
    );
}
