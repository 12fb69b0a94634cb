//! The committed `modelDescriptions/Vehicle.xml` and the variable table must agree.

use fmu_vehicle::Vehicle;

#[test]
fn variable_table_is_sound() {
    let problems = fmi2::generate::table_problems::<Vehicle>();
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn committed_model_description_matches_the_code() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescriptions/Vehicle.xml");
    if let Err(message) = fmi2::generate::check_committed_xml::<Vehicle>(&path) {
        panic!("{message}");
    }
}

/// The start values and ranges the table declares are the model's own.
#[test]
fn variable_table_matches_the_model() {
    fmi2::conformance::assert_conforms::<Vehicle>();
}
