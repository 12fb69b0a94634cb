//! The committed `modelDescriptions/Flow.xml` and the variable table must agree.

use fmu_flow::Flow;

#[test]
fn variable_table_is_sound() {
    let problems = fmi2::generate::table_problems::<Flow>();
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn committed_model_description_matches_the_code() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescriptions/Flow.xml");
    if let Err(message) = fmi2::generate::check_committed_xml::<Flow>(&path) {
        panic!("{message}");
    }
}

/// The start values and ranges the table declares are the model's own.
#[test]
fn variable_table_matches_the_model() {
    fmi2::conformance::assert_conforms::<Flow>();
}
