//! The car configuration: the decelerating frame keeps an empty domain uniform, the road drags
//! only the air next to it, and the car makes drag with its wing at zero and in the air-brake
//! position, on coarse grids.

use flow_solver::geometry::car::{CarDesign, source_resources};
use flow_solver::geometry::{Configuration, Geometry};
use flow_solver::kinematics::Kinematics;
use flow_solver::lattice::Cell;
use flow_solver::simulation::settings::SEA_LEVEL_DENSITY;
use flow_solver::simulation::{FlowSettings, FlowSimulation};

/// The study's initial speed (m/s).
const SPEED: f64 = 40.31;
/// A 1 g deceleration (m/s^2).
const BRAKING: f64 = -9.81;

fn car() -> CarDesign {
    CarDesign::load(&source_resources()).expect("the shipped car loads")
}

/// Coarse settings (`resolution` m) for `geometry`, one metre of span.
fn settings(geometry: Geometry, resolution: f64) -> FlowSettings {
    FlowSettings::in_air(geometry, resolution, 1.0, SPEED)
}

fn cruising() -> Kinematics {
    Kinematics {
        speed: SPEED,
        ..Default::default()
    }
}

/// Braking at `BRAKING` from `SPEED`, `time` s into the stop.
fn braking(time: f64) -> Kinematics {
    Kinematics {
        speed: SPEED + BRAKING * time,
        accel: BRAKING,
        ..Default::default()
    }
}

#[test]
fn an_empty_domain_in_the_decelerating_frame_stays_uniform() {
    let geometry = Geometry {
        parts: vec![],
        ..car().geometry(car().design_cg)
    };
    let mut flow = FlowSimulation::new(settings(geometry, 0.05), cruising(), 0.0).unwrap();
    let dt = flow.scaling().dt;
    // Communication steps of one lattice step, the finest the master could take.
    let steps = (0.2 / dt) as usize;
    for n in 0..steps {
        let t = n as f64 * dt;
        flow.advance(&braking(t), t, dt).unwrap();
    }
    let expected = flow.scaling().speed(SPEED + BRAKING * flow.time());
    let lattice = flow.lattice();
    let (mut worst_u, mut worst_rho) = (0.0f64, 0.0f64);
    for y in 0..lattice.ny() {
        for x in 0..lattice.nx() {
            if lattice.cell(x, y) != Cell::Fluid {
                continue;
            }
            let m = lattice.moments(x, y);
            worst_u = worst_u.max((m.ux - expected).abs().max(m.uy.abs()));
            worst_rho = worst_rho.max((m.rho - 1.0).abs());
        }
    }
    println!(
        "empty domain after 0.2 s at 1 g: worst velocity error {:.2e} of the speed, worst density deviation {worst_rho:.2e}",
        worst_u / expected
    );
    assert!(worst_u < 1e-3 * expected, "{worst_u} of {expected}");
    // A pressure gradient decelerating the air (a car-fixed frame without the fictitious
    // force) would show as a density difference rho a L / (rho c^2) = 8e-4 along the domain.
    assert!(worst_rho < 1e-4, "{worst_rho}");
}

/// The area (m^2) and centroid (m) of a closed polygon.
fn area_and_centroid(outline: &[(f64, f64)]) -> (f64, (f64, f64)) {
    let (mut area, mut x, mut z) = (0.0, 0.0, 0.0);
    for (i, &p) in outline.iter().enumerate() {
        let q = outline[(i + 1) % outline.len()];
        let cross = p.0 * q.1 - q.0 * p.1;
        area += 0.5 * cross;
        x += (p.0 + q.0) * cross / 6.0;
        z += (p.1 + q.1) * cross / 6.0;
    }
    (area.abs(), (x / area, z / area))
}

#[test]
fn the_frames_acceleration_alone_adds_the_froude_krylov_force_and_nothing_else() {
    // The car in air at rest with the frame decelerating at 1 g, the free stream and road held
    // at rest (communication steps of one lattice step keep the speed from being extrapolated):
    // the fictitious force has nothing to accelerate, so the air builds the pressure gradient
    // rho a that holds it, and the car feels its buoyancy, rho A a per metre along x through
    // the profile's centroid. Relative to the same flow without the acceleration, which
    // stays at rest, that is all that changes.
    let car = car();
    let geometry = car.geometry(car.design_cg);
    let (mut area, mut moment_arm) = (0.0, 0.0);
    for part in &geometry.parts {
        let (a, centroid) = area_and_centroid(&part.outline);
        area += a;
        moment_arm += a * (part.pivot.1 + centroid.1);
    }
    moment_arm /= area;
    assert!((area - car.profile_area()).abs() < 1e-9);
    let froude_krylov = 1.225 * area * BRAKING;
    let at_rest = Kinematics {
        speed: 0.0,
        accel: BRAKING,
        ..Default::default()
    };
    let mut flow = FlowSimulation::new(settings(geometry, 0.085), at_rest, 0.0).unwrap();
    let dt = flow.scaling().dt;
    let steps = (0.3 / dt) as usize;
    let averaged = steps / 3;
    let mut mean = flow_solver::simulation::Loads::default();
    for n in 0..steps {
        flow.advance(&at_rest, n as f64 * dt, dt).unwrap();
        if n >= steps - averaged {
            let loads = flow.loads();
            mean.add(loads.body);
            mean.add(loads.wing);
        }
    }
    let mean = mean.scaled(1.0 / averaged as f64);
    // ISO 8855: a backward force above the CG pitches the nose up (negative My).
    let expected_my = moment_arm * froude_krylov;
    println!(
        "Froude-Krylov at 1 g: Fx {:.3} N/m against rho A a = {froude_krylov:.3} ({:+.2} %), Fz {:.3} N/m, My {:.3} N m/m against {expected_my:.3}",
        mean.fx,
        100.0 * (mean.fx / froude_krylov - 1.0),
        mean.fz,
        mean.my
    );
    assert!(
        (mean.fx / froude_krylov - 1.0).abs() < 0.05,
        "{mean:?} {froude_krylov}"
    );
    assert!(mean.fz.abs() < 0.05 * froude_krylov.abs(), "{mean:?}");
    // The line of action within 5 cm of the centroid's height.
    assert!(
        (mean.my - expected_my).abs() < 0.05 * froude_krylov.abs(),
        "{mean:?} {expected_my}"
    );
}

/// The loads per metre on the coarse car (an 85 mm base grid with the car's default refined
/// boxes; on coarser ones the wing at 50 degrees no longer fits its box) at `SPEED` with the wing at `wing_deg`, after 0.3 s of flow (three car lengths of
/// air).
fn cruising_loads(wing_deg: f64) -> flow_solver::simulation::PartLoads {
    let k = Kinematics {
        wing_angle: wing_deg.to_radians(),
        ..cruising()
    };
    let mut flow =
        FlowSimulation::new(settings(car().geometry(car().design_cg), 0.085), k, 0.0).unwrap();
    flow.warm_up(&k, 0.3).unwrap();
    flow.loads()
}

/// The range of the 2D drag area D'/q (m) after 0.3 s: `cargo xtask flow-grid` measures 1.18 m
/// (wing at 0) and 1.62 m (at 50 degrees) in the developed flow on this grid
/// (`docs/study.md#grid`); the flow 0.3 s after an impulsive start is not developed, so the
/// range is twice as wide on either side.
const DRAG_AREA: (f64, f64) = (0.55, 3.2);

#[test]
fn the_car_makes_drag_with_the_wing_at_zero_and_in_the_air_brake_position() {
    let q = 0.5 * SEA_LEVEL_DENSITY * SPEED * SPEED;
    let mut drag_areas = [0.0; 2];
    for (i, wing_deg) in [0.0, 50.0].into_iter().enumerate() {
        let loads = cruising_loads(wing_deg);
        let drag_area = -loads.total().fx / q;
        println!(
            "car at 40.31 m/s, 85 mm base grid refined 3 times, wing at {wing_deg} degrees, per metre: {loads:?}; D'/q {drag_area:.3} m"
        );
        assert!(loads.body.fx < 0.0, "the body makes drag: {loads:?}");
        assert!(loads.wing.is_finite(), "{loads:?}");
        assert!(
            (DRAG_AREA.0..=DRAG_AREA.1).contains(&drag_area),
            "wing at {wing_deg} degrees: D'/q {drag_area:.3} m, outside {DRAG_AREA:?}"
        );
        drag_areas[i] = drag_area;
    }
    // The air-brake position adds drag to the car: past stall the wing drags like an inclined
    // plate, a drag coefficient on the chord near 1 (Hoerner 1965, ch. 3), and its wake widens
    // the body's; a tenth of the plate's is the floor. (After 0.3 s the wing itself still sits
    // in the recirculation behind the roof and may report a forward force; the developed
    // figures are flow-grid's.)
    let chord = car().wing_chord();
    let added = drag_areas[1] - drag_areas[0];
    assert!(
        added > 0.1 * chord,
        "the wing at 50 degrees adds {added:.3} m of drag area, less than 0.1 c = {:.3} m",
        0.1 * chord
    );
    assert_eq!("car".parse::<Configuration>(), Ok(Configuration::Car));
}

#[test]
fn the_road_drags_the_air_next_to_it_and_only_that() {
    use flow_solver::collision::Relaxation;
    use flow_solver::lattice::Lattice;
    use flow_solver::wall_function::Road;
    let relaxation = Relaxation::for_viscosity(1e-4, 0.0);
    let mut lattice = Lattice::new(16, 8, relaxation);
    for x in 0..16 {
        lattice.set_slip_wall(x, 0);
        lattice.set_slip_wall(x, 7);
    }
    let road = Road {
        velocity: 0.05,
        viscosity: 1e-4,
    };
    lattice.road = Some(road);
    lattice.step();
    // Still air: the first row gets the road's shear (momentum per unit area in one step of
    // a row one cell high; Guo's half-force makes the reported velocity half of it).
    let expected = 0.5 * road.shear(1.0, 0.0);
    for x in 0..16 {
        let first = lattice.moments(x, 1);
        assert!(
            (first.ux - expected).abs() < 1e-6 * expected,
            "{first:?} {expected}"
        );
        assert_eq!(lattice.moments(x, 3).ux, 0.0);
    }
}

#[test]
fn every_pose_of_the_quasi_steady_map_fits_the_default_grid() {
    use flow_solver::geometry::car::DEFAULT_RESOLUTION;
    use flow_solver::quasi_steady::{CAR_MAP_HEAVE, CAR_MAP_PITCH, CAR_MAP_WING_DEG};
    let car = car();
    for wing_deg in CAR_MAP_WING_DEG {
        for pitch in CAR_MAP_PITCH {
            for heave in CAR_MAP_HEAVE {
                let k = Kinematics {
                    wing_angle: wing_deg.to_radians(),
                    pitch,
                    heave,
                    ..cruising()
                };
                let settings = settings(car.geometry(car.design_cg), DEFAULT_RESOLUTION);
                let levels = settings.refinement_levels;
                let flow = FlowSimulation::new(settings, k, 0.0);
                assert!(
                    flow.is_ok(),
                    "wing {wing_deg} deg, pitch {pitch}, heave {heave}: {:?}",
                    flow.err()
                );
                assert_eq!(levels, 3, "the default grid is refined three times");
            }
        }
    }
}
