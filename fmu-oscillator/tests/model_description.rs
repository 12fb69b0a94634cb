//! The committed `modelDescriptions/Oscillator.xml` (the packaged modelDescription.xml) and
//! the variable table in the code must agree.

use std::path::Path;

use fmu_oscillator::Oscillator;

fn committed_xml() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescriptions/Oscillator.xml")
}

#[test]
fn variable_table_is_sound() {
    let problems = fmi2::generate::table_problems::<Oscillator>();
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn committed_model_description_matches_the_code() {
    if let Err(message) = fmi2::generate::check_committed_xml::<Oscillator>(&committed_xml()) {
        panic!("{message}");
    }
}

#[test]
fn committed_model_description_parses_with_the_expected_interface() {
    let xml = std::fs::read_to_string(committed_xml()).expect("committed XML is readable");
    let description = fmi2::model_description::from_str(&xml).expect("committed XML parses");
    let names: Vec<_> = description
        .model_variables
        .variables
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(names, ["m", "k", "c", "x0", "v0", "force", "x", "v", "a"]);
    let cs = description.co_simulation.expect("CoSimulation element");
    assert_eq!(cs.model_identifier, "Oscillator");
    assert!(cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state);
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(!cs.provides_directional_derivative);
}

/// The start values and ranges the table declares are the model's own.
#[test]
fn variable_table_matches_the_model() {
    fmi2::conformance::assert_conforms::<Oscillator>();
}
