//! Reading, writing and checking model descriptions, including ones written by other tools.

use fmi2::model_description::{
    BaseType, Causality, Initial, Variability, check, from_str, to_string,
};

/// Shaped like a third-party FMU's XML: ModelExchange and CoSimulation, SourceFiles, vendor
/// annotations, per-variable Annotations, a declared enumeration type, aliases of nothing,
/// and (as pythonfmu writes it) an empty InitialUnknowns.
const FOREIGN: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Foreign" guid="{abc}" generationTool="other tool"
    generationDateAndTime="2024-01-01T00:00:00Z" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Foreign"/>
  <CoSimulation modelIdentifier="Foreign" canHandleVariableCommunicationStepSize="true">
    <SourceFiles><File name="foreign.c"/></SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Gear"><Enumeration><Item name="low" value="1"/><Item name="high" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <LogCategories><Category name="logAll"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.5"/>
  <VendorAnnotations><Tool name="x"><whatever a="1"/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="p" valueReference="1" causality="parameter" variability="tunable" initial="exact">
      <Real start="2.5" unit="m" min="0"/>
      <Annotations><Tool name="y"/></Annotations>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="3" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="gear" valueReference="1" causality="parameter" variability="fixed"><Enumeration declaredType="Gear" start="2"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="0" causality="parameter" variability="fixed"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="tag" valueReference="0" causality="parameter" variability="fixed"><String start="hello"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="4" dependencies="3" dependenciesKind="dependent"/><Unknown index="5"/></Outputs>
    <InitialUnknowns/>
  </ModelStructure>
</fmiModelDescription>
"#;

#[test]
fn a_foreign_model_description_parses_with_everything_we_model() {
    let d = from_str(FOREIGN).expect("parses");
    assert_eq!(d.model_name, "Foreign");
    assert_eq!(d.guid, "{abc}");
    let cs = d.co_simulation.as_ref().expect("CoSimulation");
    assert_eq!(cs.model_identifier, "Foreign");
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(
        !cs.can_get_and_set_fmu_state,
        "absent flags default to false"
    );
    assert_eq!(
        d.model_exchange
            .as_ref()
            .map(|m| m.model_identifier.as_str()),
        Some("Foreign")
    );
    let vars = &d.model_variables.variables;
    assert_eq!(vars.len(), 8);
    let kinds: Vec<_> = vars.iter().map(|v| v.kind()).collect();
    use BaseType::*;
    assert_eq!(
        kinds,
        [
            Some(Real),
            Some(Real),
            Some(Real),
            Some(Real),
            Some(Integer),
            Some(Enumeration),
            Some(Boolean),
            Some(String)
        ]
    );
    let p = d.variable("p").expect("p");
    assert_eq!(
        (p.causality(), p.variability(), p.initial),
        (
            Causality::Parameter,
            Variability::Tunable,
            Some(Initial::Exact)
        )
    );
    assert_eq!(p.real.as_ref().and_then(|r| r.start), Some(2.5));
    let u = d.variable("u").expect("u");
    assert_eq!(
        (u.causality(), u.variability()),
        (Causality::Input, Variability::Continuous)
    );
    assert_eq!(
        d.variable("gear")
            .and_then(|v| v.enumeration.as_ref())
            .and_then(|e| e.start),
        Some(2)
    );
    assert_eq!(
        d.variable("on")
            .and_then(|v| v.boolean.as_ref())
            .and_then(|b| b.start),
        Some(true)
    );
    assert_eq!(
        d.variable("tag")
            .and_then(|v| v.string.as_ref())
            .and_then(|s| s.start.clone())
            .as_deref(),
        Some("hello")
    );
    let outputs = d.model_structure.outputs.as_ref().expect("outputs");
    assert_eq!(outputs.unknowns[0].dependencies.as_deref(), Some("3"));
    assert_eq!(
        d.default_experiment.as_ref().and_then(|e| e.step_size),
        Some(0.5)
    );
    assert_eq!(d.index_of("y"), Some(4));
}

#[test]
fn the_only_defect_of_the_foreign_description_is_its_empty_initial_unknowns() {
    let d = from_str(FOREIGN).expect("parses");
    let problems = check(&d);
    assert_eq!(problems.len(), 1, "{problems:#?}");
    assert!(
        problems[0]
            .message
            .contains("InitialUnknowns must list exactly the indices [4, 5]"),
        "{problems:#?}"
    );
}

#[test]
fn writing_and_reading_again_gives_the_same_description() {
    let d = from_str(FOREIGN).expect("parses");
    let xml = to_string(&d).expect("writes");
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription"));
    assert_eq!(from_str(&xml).expect("reads back"), d);
}

fn problems_after(
    edit: impl FnOnce(&mut fmi2::model_description::ModelDescription),
) -> Vec<String> {
    let mut d = from_str(FOREIGN).expect("parses");
    // Start from a clean description: fix the one known defect.
    d.model_structure.initial_unknowns = Some(fmi2::model_description::UnknownList {
        unknowns: [4, 5]
            .into_iter()
            .map(|index| fmi2::model_description::Unknown {
                index,
                dependencies: None,
                dependencies_kind: None,
            })
            .collect(),
    });
    assert!(check(&d).is_empty(), "{:#?}", check(&d));
    edit(&mut d);
    check(&d).iter().map(|p| p.to_string()).collect()
}

fn assert_one_problem(problems: Vec<String>, expected: &str) {
    assert!(
        problems.iter().any(|p| p.contains(expected)),
        "expected \"{expected}\" in {problems:#?}"
    );
}

#[test]
fn check_names_every_rule_a_description_breaks() {
    assert_one_problem(
        problems_after(|d| d.model_variables.variables[3].value_reference = 2),
        "variable \"y\": value reference 2 of type Real is also used by \"u\"",
    );
    assert_one_problem(
        problems_after(|d| d.model_variables.variables[3].name = "u".into()),
        "variable \"u\": name is not unique",
    );
    assert_one_problem(
        problems_after(|d| {
            d.model_variables.variables[1].variability = Some(Variability::Continuous)
        }),
        "causality Parameter with variability Continuous is not allowed",
    );
    assert_one_problem(
        problems_after(|d| d.model_variables.variables[1].real.as_mut().unwrap().start = None),
        "variable \"p\": needs a start value",
    );
    assert_one_problem(
        problems_after(|d| d.model_variables.variables[3].real.as_mut().unwrap().start = Some(1.0)),
        "variable \"y\": must not have a start value",
    );
    assert_one_problem(
        problems_after(|d| d.model_variables.variables[2].initial = Some(Initial::Calculated)),
        "initial Calculated is not allowed for causality Input",
    );
    assert_one_problem(
        problems_after(|d| {
            d.model_variables.variables[1].real.as_mut().unwrap().unit = Some("furlong".into())
        }),
        "unit \"furlong\" is not in UnitDefinitions",
    );
    assert_one_problem(
        problems_after(|d| {
            d.model_variables.variables[5]
                .enumeration
                .as_mut()
                .unwrap()
                .declared_type = "Nope".into()
        }),
        "declaredType \"Nope\" is not in TypeDefinitions",
    );
    assert_one_problem(
        problems_after(|d| {
            d.model_structure
                .outputs
                .as_mut()
                .unwrap()
                .unknowns
                .pop()
                .map(|_| ())
                .unwrap()
        }),
        "ModelStructure/Outputs must list exactly the indices [4, 5]",
    );
    assert_one_problem(
        problems_after(|d| {
            d.model_structure
                .outputs
                .as_mut()
                .unwrap()
                .unknowns
                .reverse()
        }),
        "must list indices in ascending order",
    );
    assert_one_problem(
        problems_after(|d| {
            d.model_structure.outputs.as_mut().unwrap().unknowns[0].dependencies = Some("99".into())
        }),
        "dependency \"99\" of index 4 is not a variable index",
    );
    assert_one_problem(
        problems_after(|d| d.co_simulation = None),
        "no CoSimulation element",
    );
    assert_one_problem(
        problems_after(|d| d.fmi_version = "1.0".into()),
        "fmiVersion is \"1.0\"",
    );
    assert_one_problem(
        problems_after(|d| {
            d.model_variables.variables[1].real.as_mut().unwrap().start = Some(-1.0)
        }),
        "start -1 outside [min, max]",
    );
}

#[test]
fn text_that_is_not_a_model_description_is_a_clear_error() {
    for text in [
        "",
        "not xml at all",
        "<fmiModelDescription fmiVersion=\"2.0\">",
        "<other/>",
    ] {
        let error = from_str(text).expect_err(text).to_string();
        assert!(
            error.starts_with("not a valid FMI 2.0 modelDescription"),
            "{text}: {error}"
        );
    }
}

/// Shaped like the Modelica Reference-FMUs' BouncingBall for FMI 2.0: two continuous states
/// (outputs `h` and `v`, initial exact) whose derivatives `der(h)` and `der(v)` are locals
/// with initial calculated, listed under `Derivatives` and hence under `InitialUnknowns`.
const BOUNCING_BALL: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BouncingBall" guid="{bb}" numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="BouncingBall"/>
  <CoSimulation modelIdentifier="BouncingBall" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Position"><Real quantity="Position" unit="m"/></SimpleType>
    <SimpleType name="Velocity"><Real quantity="Velocity" unit="m/s"/></SimpleType>
    <SimpleType name="Acceleration"><Real quantity="Acceleration" unit="m/s2"/></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="1e-2"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="h" valueReference="1" causality="output" variability="continuous" initial="exact"><Real declaredType="Position" start="1" reinit="true"/></ScalarVariable>
    <ScalarVariable name="der(h)" valueReference="2" causality="local" variability="continuous" initial="calculated"><Real declaredType="Velocity" derivative="2"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="3" causality="output" variability="continuous" initial="exact"><Real declaredType="Velocity" start="0" reinit="true"/></ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="4" causality="local" variability="continuous" initial="calculated"><Real declaredType="Acceleration" derivative="4"/></ScalarVariable>
    <ScalarVariable name="g" valueReference="5" causality="parameter" variability="fixed" initial="exact"><Real declaredType="Acceleration" start="-9.81"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="6" causality="parameter" variability="tunable" initial="exact"><Real start="0.7" min="0.5" max="1"/></ScalarVariable>
    <ScalarVariable name="v_min" valueReference="7" variability="constant"><Real declaredType="Velocity" start="0.1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2"/><Unknown index="4"/></Outputs>
    <Derivatives><Unknown index="3"/><Unknown index="5"/></Derivatives>
    <InitialUnknowns><Unknown index="3"/><Unknown index="5"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

fn bouncing_ball_problems_after(
    edit: impl FnOnce(&mut fmi2::model_description::ModelDescription),
) -> Vec<String> {
    let mut d = from_str(BOUNCING_BALL).expect("parses");
    edit(&mut d);
    check(&d).iter().map(|p| p.to_string()).collect()
}

fn unknowns(indices: &[u32]) -> fmi2::model_description::UnknownList {
    fmi2::model_description::UnknownList {
        unknowns: indices
            .iter()
            .map(|&index| fmi2::model_description::Unknown {
                index,
                dependencies: None,
                dependencies_kind: None,
            })
            .collect(),
    }
}

#[test]
fn state_derivatives_with_initial_calculated_belong_in_initial_unknowns() {
    let problems = bouncing_ball_problems_after(|_| {});
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn a_state_with_initial_approx_belongs_in_initial_unknowns_too() {
    let make_h_approx = |d: &mut fmi2::model_description::ModelDescription| {
        d.model_variables.variables[1].initial = Some(Initial::Approx);
    };
    assert_one_problem(
        bouncing_ball_problems_after(make_h_approx),
        "InitialUnknowns must list exactly the indices [2, 3, 5], found [3, 5]",
    );
    let problems = bouncing_ball_problems_after(|d| {
        make_h_approx(d);
        d.model_structure.initial_unknowns = Some(unknowns(&[2, 3, 5]));
    });
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn initial_unknowns_that_miss_or_add_a_state_derivative_are_reported() {
    assert_one_problem(
        bouncing_ball_problems_after(|d| {
            d.model_structure.initial_unknowns = Some(unknowns(&[3]));
        }),
        "InitialUnknowns must list exactly the indices [3, 5], found [3]",
    );
    assert_one_problem(
        bouncing_ball_problems_after(|d| {
            d.model_structure.initial_unknowns = Some(unknowns(&[3, 4, 5]));
        }),
        "InitialUnknowns must list exactly the indices [3, 5], found [3, 4, 5]",
    );
    assert_one_problem(
        bouncing_ball_problems_after(|d| d.model_structure.initial_unknowns = None),
        "InitialUnknowns must list exactly the indices [3, 5], found []",
    );
    assert_one_problem(
        bouncing_ball_problems_after(|d| {
            d.model_structure.initial_unknowns = Some(unknowns(&[5, 3]));
        }),
        "InitialUnknowns must list indices in ascending order [3, 5], found [5, 3]",
    );
}

#[test]
fn without_derivatives_no_state_is_an_initial_unknown() {
    assert_one_problem(
        bouncing_ball_problems_after(|d| d.model_structure.derivatives = None),
        "InitialUnknowns must list exactly the indices [], found [3, 5]",
    );
}

#[test]
fn a_derivative_that_names_no_state_is_reported() {
    assert_one_problem(
        bouncing_ball_problems_after(|d| {
            d.model_variables.variables[2]
                .real
                .as_mut()
                .expect("Real")
                .derivative = None;
        }),
        "variable \"der(h)\": listed under ModelStructure/Derivatives but has no derivative attribute",
    );
    assert_one_problem(
        bouncing_ball_problems_after(|d| {
            d.model_variables.variables[4]
                .real
                .as_mut()
                .expect("Real")
                .derivative = Some(99);
        }),
        "variable \"der(v)\": derivative 99 is not a variable index",
    );
}
