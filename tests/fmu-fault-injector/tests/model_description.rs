//! The committed modelDescription.xml of the test FMU and its variable table must agree.

use fmu_fault_injector::FaultInjector;

#[test]
fn variable_table_is_sound() {
    let problems = fmi2::generate::table_problems::<FaultInjector>();
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn committed_model_description_matches_the_code() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml");
    if let Err(message) = fmi2::generate::check_committed_xml::<FaultInjector>(&path) {
        panic!("{message}");
    }
}

/// The start values and ranges the table declares are the model's own.
#[test]
fn variable_table_matches_the_model() {
    fmi2::conformance::assert_conforms::<FaultInjector>();
}
