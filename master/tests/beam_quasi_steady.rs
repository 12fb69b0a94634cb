//! The Flow FMU's quasi-steady beam on the Oscillator FMU (`scenarios/beam-rig-quasi-steady.toml`)
//! given Parkinson & Smith's Cy through `map_file` gallops as the validation code's
//! integration of the same quasi-steady equation does: same frequency, same settled
//! amplitude. That ties the FMU's sign conventions (heave up, alpha = atan(heave_rate /
//! speed), Cy along the motion) and its map reading to the theory.

mod common;

use common::{columns, cosim, stderr};
use e2e::artifacts::{flow_fmu, oscillator_fmu, workspace_root};
use flow_solver::geometry::beam::{EDGE, LENGTH};
use flow_solver::simulation::settings::SEA_LEVEL_DENSITY;
use flow_solver::validation::galloping::{
    self, History, MountedSection, PARKINSON_SMITH_SQUARE, polynomial_map,
};

/// The default rig's springs (`scenarios/beam-rig.toml`).
const RIG: MountedSection = MountedSection {
    mass: 0.344,
    stiffness: 85.0,
    damping: 0.006,
    depth: EDGE,
    span: LENGTH,
    density: SEA_LEVEL_DENSITY,
};

/// The displacement history of `cosim run` of the quasi-steady rig at `speed` for
/// `stop_time` s with the map file `map`.
fn run(dir: &std::path::Path, map: &std::path::Path, speed: f64, stop_time: f64) -> History {
    let out = dir.join(format!("out-{speed}"));
    let system = workspace_root().join("scenarios/beam-rig-quasi-steady.toml");
    let output = cosim(&[
        "run",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--stop-time",
        &stop_time.to_string(),
        "--set",
        &format!("flow.map_file={}", map.display()),
        "--set",
        &format!("flow.speed={speed}"),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let mut columns = columns(&out.join("results.csv"), &["time", "beam.x"]);
    History {
        displacement: columns.pop().unwrap(),
        time: columns.pop().unwrap(),
    }
}

#[test]
fn the_fmu_gallops_with_parkinson_and_smiths_curve_as_the_theory_does() {
    let _ = (flow_fmu(), oscillator_fmu());
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("parkinson-smith.json");
    polynomial_map(&PARKINSON_SMITH_SQUARE, EDGE, 18.0, 0.25)
        .save(&map)
        .unwrap();
    let cy = |t| PARKINSON_SMITH_SQUARE.lateral_force_coefficient(t);
    // 8 m/s settles within 60 s, 4 m/s within 80 s (docs/study.md: 52 cycles to 95 %).
    for (speed, stop_time) in [(4.0, 100.0), (8.0, 60.0)] {
        let theory = galloping::settle(&galloping::simulate(&RIG, cy, speed, 1e-3, stop_time))
            .unwrap_or_else(|| panic!("{speed} m/s: the theory did not settle"));
        let fmu = galloping::settle(&run(dir.path(), &map, speed, stop_time))
            .unwrap_or_else(|| panic!("{speed} m/s: the FMUs did not settle"));
        let amplitude = fmu.amplitude_pp / theory.amplitude_pp - 1.0;
        let frequency = fmu.frequency / theory.frequency - 1.0;
        println!(
            "{speed} m/s: FMUs {:.4} m pp at {:.4} Hz, theory {:.4} m at {:.4} Hz",
            fmu.amplitude_pp, fmu.frequency, theory.amplitude_pp, theory.frequency
        );
        assert!(
            amplitude.abs() < 0.02 && frequency.abs() < 0.01,
            "{speed} m/s: amplitude off by {amplitude:.4}, frequency by {frequency:.4} ({fmu:?} against {theory:?})"
        );
    }
}
