//! The beam configuration in physical units: signs and size of the loads, sub-cycling that
//! does not depend on how the communication steps split the time, and parts that go where
//! the kinematic inputs put them.

use flow_solver::geometry::{Ceiling, Domain, Floor, Geometry, RefinedBox, beam};
use flow_solver::kinematics::Kinematics;
use flow_solver::simulation::{FlowError, FlowSettings, FlowSimulation, Spans};

const SPEED: f64 = 4.0;
const EDGE: f64 = 0.05;

/// A coarse beam (10 cells per edge) in a small domain.
fn settings() -> FlowSettings {
    FlowSettings {
        geometry: Geometry {
            domain: Domain {
                upstream: 0.25,
                downstream: 0.5,
                below: 0.25,
                above: 0.25,
                floor: Floor::FreeSlip,
                ceiling: Ceiling::FreeSlip,
                outlet_sponge: 0.0,
            },
            ..beam::geometry()
        },
        resolution: 0.005,
        density: 1.225,
        viscosity: 1.5e-5,
        spans: Spans::uniform(0.54),
        mach_limit: 0.1,
        fastest_speed: SPEED,
        smagorinsky: 0.1,
        turbulence: (0.0, EDGE),
        refinement_levels: 0,
        hybrid_share: beam::geometry().default_hybrid_share,
    }
}

fn stream() -> Kinematics {
    Kinematics {
        speed: SPEED,
        ..Default::default()
    }
}

#[test]
fn a_fixed_beam_in_the_stream_feels_drag_as_a_negative_fx_of_the_right_size() {
    let mut flow = FlowSimulation::new(settings(), stream(), 0.0).unwrap();
    let step = 0.005;
    for n in 0..16 {
        flow.advance(&stream(), n as f64 * step, step).unwrap();
    }
    let loads = flow.loads().total();
    let q = 0.5 * 1.225 * SPEED * SPEED;
    let cd = -loads.fx / (q * EDGE * 0.54);
    println!(
        "beam after {:.3} s: Fx {:.4} N (Cd {cd:.3}), Fz {:.2e} N, My {:.2e} N m",
        flow.time(),
        loads.fx,
        loads.fz,
        loads.my
    );
    // Before the wake starts to shed (6 convective times after the impulsive start, on 10
    // cells per edge) the drag coefficient is about 1 (1.01 measured); with shedding a square
    // section's is 1.5-2.2. A sign error or a unit error by a factor dx or dt fails this.
    assert!((0.6..3.0).contains(&cd), "Cd {cd}");
    assert!(
        loads.fz.abs() < 0.05 * loads.fx.abs(),
        "symmetric start: {loads:?}"
    );
    assert!(loads.my.abs() < 0.05 * loads.fx.abs() * EDGE, "{loads:?}");
    assert_eq!(
        flow.loads().wing,
        Default::default(),
        "the beam has no wing"
    );
}

#[test]
fn the_flow_does_not_depend_on_how_communication_steps_split_the_time() {
    let run = |steps: &[f64]| {
        let mut flow = FlowSimulation::new(settings(), stream(), 0.0).unwrap();
        let mut time = 0.0;
        for &step in steps {
            flow.advance(&stream(), time, step).unwrap();
            time += step;
        }
        (flow.time(), flow.lattice().rho.clone())
    };
    let (t_one, one) = run(&[0.01]);
    let (t_two, two) = run(&[0.005, 0.005]);
    let (t_odd, odd) = run(&[0.0013, 0.0061, 0.0026]);
    assert_eq!((t_one, t_two), (t_two, t_odd));
    assert!(
        one == two && two == odd,
        "the same lattice steps, bit for bit"
    );
    assert!((t_one - 0.01).abs() <= 0.5 * settings_dt());
}

fn settings_dt() -> f64 {
    FlowSimulation::new(settings(), stream(), 0.0)
        .unwrap()
        .scaling()
        .dt
}

#[test]
fn the_beam_heaves_and_pitches_where_its_inputs_put_it() {
    let mut flow = FlowSimulation::new(settings(), stream(), 0.0).unwrap();
    let k = Kinematics {
        heave: 0.004,
        heave_rate: 0.2,
        pitch: 0.1,
        pitch_rate: -1.0,
        ..stream()
    };
    let step = 0.005;
    flow.advance(&k, 0.0, step).unwrap();
    let dt = flow.scaling().dt;
    let dx = flow.scaling().dx;
    // The last lattice step started one step before the end.
    let elapsed = flow.time() - dt;
    let body = &flow.lattice().bodies[0];
    let start = FlowSimulation::new(settings(), stream(), 0.0).unwrap();
    let design = start.lattice().bodies[0].position;
    let expected_heave = k.heave + k.heave_rate * elapsed;
    assert!(((body.position.1 - design.1) * dx - expected_heave).abs() < 1e-12);
    assert!((body.position.0 - design.0).abs() < 1e-12);
    assert!((body.angle - (k.pitch + k.pitch_rate * elapsed)).abs() < 1e-12);
    assert!((body.velocity.1 * dx / dt - k.heave_rate).abs() < 1e-12);
    assert!((body.angular_velocity / dt - k.pitch_rate).abs() < 1e-12);
}

#[test]
fn a_beam_driven_out_of_the_domain_is_an_error_that_names_it() {
    let mut flow = FlowSimulation::new(settings(), stream(), 0.0).unwrap();
    let k = Kinematics {
        heave: 0.3,
        ..stream()
    };
    let error = flow.advance(&k, 0.0, 0.005).unwrap_err();
    assert!(matches!(error, FlowError::LeftDomain { .. }), "{error}");
    assert!(error.to_string().contains("\"beam\""), "{error}");
}

#[test]
fn a_free_stream_too_fast_for_the_time_step_is_an_error() {
    let mut flow = FlowSimulation::new(settings(), stream(), 0.0).unwrap();
    let k = Kinematics {
        speed: 20.0,
        ..stream()
    };
    let error = flow.advance(&k, 0.0, 0.005).unwrap_err();
    assert!(error.to_string().contains("max_speed"), "{error}");
}

#[test]
fn invalid_settings_name_the_variable() {
    let bad = FlowSettings {
        resolution: -0.01,
        ..settings()
    };
    let error = FlowSimulation::new(bad, stream(), 0.0).unwrap_err();
    assert!(
        error.to_string().starts_with("resolution = -0.01 m"),
        "{error}"
    );
    let huge = FlowSettings {
        resolution: 1e-5,
        ..settings()
    };
    let error = FlowSimulation::new(huge, stream(), 0.0).unwrap_err();
    assert!(error.to_string().contains("cells"), "{error}");
}

/// The beam in still air, accelerated from rest by the kinematics `at(t)` over 0.02 s; the
/// mean loads over the last 0.01 s.
fn accelerated(at: impl Fn(f64) -> Kinematics) -> flow_solver::simulation::Loads {
    let still = Kinematics::default();
    let mut flow = FlowSimulation::new(settings(), still, 0.0).unwrap();
    let step = 0.001;
    let (mut sum, mut count) = (flow_solver::simulation::Loads::default(), 0);
    for n in 0..20 {
        let time = n as f64 * step;
        flow.advance(&at(time), time, step).unwrap();
        if n >= 10 {
            let loads = flow.loads().total();
            sum.fx += loads.fx;
            sum.fz += loads.fz;
            sum.my += loads.my;
            count += 1;
        }
    }
    sum.fx /= count as f64;
    sum.fz /= count as f64;
    sum.my /= count as f64;
    sum
}

#[test]
fn accelerating_the_beam_in_still_air_meets_its_added_inertia_with_iso_signs() {
    // Upward at 10 m/s^2: the air resists with a downward force, of the order of the
    // added mass of a square (about 1.2 rho D^2 per metre, Sarpkaya 2010) times the
    // acceleration: 0.020 N over the 0.54 m span (0.029 N measured: the sharp corners shed
    // vorticity from the start).
    let up = accelerated(|t| Kinematics {
        heave: 5.0 * t * t,
        heave_rate: 10.0 * t,
        ..Default::default()
    });
    let added = 1.2 * 1.225 * EDGE * EDGE * 0.54 * 10.0;
    println!(
        "heave acceleration 10 m/s^2: Fz {:.4} N (added mass about {added:.4} N)",
        up.fz
    );
    assert!(up.fz < 0.0, "{up:?}");
    assert!((0.5 * added..2.5 * added).contains(&-up.fz), "{up:?}");
    // The grid is not quite symmetric about the beam (1.2 % measured).
    assert!(up.my.abs() < 0.05 * up.fz.abs() * EDGE, "{up:?}");
    // Pitching nose-down ever faster (200 rad/s^2): the air's moment is nose-up, My < 0.
    let nose_down = accelerated(|t| Kinematics {
        pitch: 100.0 * t * t,
        pitch_rate: 200.0 * t,
        ..Default::default()
    });
    println!(
        "pitch acceleration 200 rad/s^2: My {:.3e} N m",
        nose_down.my
    );
    assert!(nose_down.my < 0.0, "{nose_down:?}");
}

#[test]
fn a_warm_up_develops_the_flow_and_reports_its_loads_before_the_first_step() {
    let mut flow = FlowSimulation::new(settings(), stream(), 0.0).unwrap();
    flow.warm_up(&stream(), 0.02).unwrap();
    assert_eq!(flow.time(), 0.0, "the warm-up does not advance the clock");
    let loads = flow.loads().total();
    assert!(loads.fx < 0.0, "drag after the warm-up: {loads:?}");
}

/// The largest |Fz| (N) over 0.1-0.3 s of the coarse beam with inflow turbulence `intensity`.
fn largest_lift(intensity: f64) -> f64 {
    let settings = FlowSettings {
        turbulence: (intensity, EDGE),
        ..settings()
    };
    let mut flow = FlowSimulation::new(settings, stream(), 0.0).unwrap();
    let step = 0.005;
    let mut largest: f64 = 0.0;
    for n in 0..60 {
        flow.advance(&stream(), n as f64 * step, step).unwrap();
        if n >= 20 {
            largest = largest.max(flow.loads().total().fz.abs());
        }
    }
    largest
}

#[test]
fn inflow_turbulence_shakes_the_beam_which_a_steady_stream_does_not() {
    let (steady, turbulent) = (largest_lift(0.0), largest_lift(0.04));
    println!(
        "largest |Fz| over 0.1-0.3 s: steady inflow {steady:.2e} N, 4 % turbulence {turbulent:.2e} N"
    );
    // The study's tunnel: 4 % at a 50 mm scale. Its lift on the beam is of the order of
    // q D span times a lift slope of a few times the 4 % flow angle: 0.01-0.1 N.
    assert!(steady < 1e-3, "{steady}");
    assert!((5e-3..0.3).contains(&turbulent), "{turbulent}");
}

/// The coarse beam with two levels of refinement around it, fitted to the small domain.
/// The default beam, uniform and refined, holds the beam anywhere within [`beam::TRAVEL`] of
/// its centre, in its finest block, and refuses a pose beyond the domain by name.
#[test]
fn the_default_beam_has_room_to_gallop_two_edges_either_way() {
    let geometry = beam::geometry();
    for levels in [0, 1, 2] {
        let mut settings =
            FlowSettings::in_air(geometry.clone(), geometry.resolution, beam::LENGTH, SPEED);
        settings.refinement_levels = levels;
        let flow = FlowSimulation::new(settings, stream(), 0.0).unwrap();
        for heave in [-beam::TRAVEL, beam::TRAVEL] {
            let k = Kinematics {
                heave,
                heave_rate: 2.0,
                ..stream()
            };
            flow.check_reach(&k)
                .unwrap_or_else(|e| panic!("{levels} levels, heave {heave} m: {e}"));
        }
        let beyond = Kinematics {
            heave: geometry.domain.above,
            ..stream()
        };
        let error = flow.check_reach(&beyond).unwrap_err();
        assert!(matches!(error, FlowError::LeftDomain { .. }), "{error}");
        assert!(error.to_string().contains("\"beam\""), "{error}");
    }
}

fn refined_settings() -> FlowSettings {
    let mut settings = settings();
    settings.geometry.refinement = vec![
        RefinedBox {
            level: 1,
            x: (-6.0 * EDGE, 2.0 * EDGE),
            z: (-2.5 * EDGE, 2.5 * EDGE),
        },
        RefinedBox {
            level: 2,
            x: (-2.0 * EDGE, 1.2 * EDGE),
            z: (-1.4 * EDGE, 1.4 * EDGE),
        },
    ];
    settings.refinement_levels = 2;
    settings
}

#[test]
fn a_refined_beam_lives_in_the_finest_block_and_restores_bit_for_bit() {
    let mut flow = FlowSimulation::new(refined_settings(), stream(), 0.0).unwrap();
    assert_eq!(flow.grid().blocks().len(), 3);
    let (block, _) = flow.part_body(0);
    assert_eq!(
        flow.grid().block(block).depth,
        2,
        "the beam is on the finest level"
    );
    let heaving = |t: f64| Kinematics {
        heave: 0.002 * (40.0 * t).sin(),
        heave_rate: 0.08 * (40.0 * t).cos(),
        ..stream()
    };
    let step = 0.002;
    for n in 0..40 {
        let t = n as f64 * step;
        flow.advance(&heaving(t), t, step).unwrap();
    }
    let saved = postcard::to_allocvec(&flow).expect("serializes");
    let mut restored: FlowSimulation = postcard::from_bytes(&saved).expect("deserializes");
    for n in 40..60 {
        let t = n as f64 * step;
        flow.advance(&heaving(t), t, step).unwrap();
        restored.advance(&heaving(t), t, step).unwrap();
        assert_eq!(flow.loads(), restored.loads(), "step {n}");
    }
    let drag = -flow.loads().total().fx;
    assert!(drag > 0.0, "the stream drags the beam: {drag} N");
}

#[test]
fn a_refined_beam_feels_the_drag_of_the_uniform_grid_as_fine() {
    // 0.04 s of the impulsively started stream: the refined grid (5, 2.5 and 1.25 mm) against
    // the uniform 1.25 mm grid.
    let run = |settings: FlowSettings| {
        let mut flow = FlowSimulation::new(settings, stream(), 0.0).unwrap();
        let step = 0.002;
        let mut drag = 0.0;
        for n in 0..20 {
            flow.advance(&stream(), n as f64 * step, step).unwrap();
            if n >= 10 {
                drag += -flow.loads().total().fx / 10.0;
            }
        }
        drag
    };
    let refined = run(refined_settings());
    let uniform = run(FlowSettings {
        resolution: 0.00125,
        ..settings()
    });
    let difference = (refined - uniform) / uniform;
    println!("mean drag: refined {refined:.4} N, uniform {uniform:.4} N ({difference:+.2e})");
    assert!(difference.abs() < 0.01, "{difference:+.2e}");
}

#[test]
fn a_refined_box_outside_the_domain_is_named() {
    let mut settings = refined_settings();
    settings.geometry.refinement[0].x = (-20.0 * EDGE, 2.0 * EDGE);
    let error = FlowSimulation::new(settings, stream(), 0.0).unwrap_err();
    assert!(
        error.to_string().contains("refined box 0 (level 1"),
        "{error}"
    );
}
