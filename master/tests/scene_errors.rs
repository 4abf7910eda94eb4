//! Bad input gives clear errors naming file, line, key, unit and variable.

mod common;

use master::run::RunOptions;

fn error_of(text: &str, name: &str) -> String {
    match common::run_text(text, name, RunOptions::default()) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("scene {name} must be refused"),
    }
}

fn base() -> String {
    common::oscillator_scene(1e-4, 0.001, "iterative = false", "")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn unknown_scene_key_names_file_line_and_key() {
    let text = base().replace("step = 0.0001", "step = 0.0001\nstpo = 1.0");
    let msg = error_of(&text, "bad-key");
    let line = line_of(&text, "stpo");
    assert!(
        msg.contains(&format!("scene.toml:{line}: unknown field `stpo`")),
        "{msg}"
    );
    assert!(
        msg.contains("expected one of `start`, `stop`, `step`"),
        "{msg}"
    );
}

#[test]
fn wrong_value_type_names_the_key() {
    let text = base().replace("step = 0.0001", "step = \"fast\"");
    let msg = error_of(&text, "bad-type");
    assert!(
        msg.contains(&format!("scene.toml:{}:", line_of(&text, "\"fast\""))),
        "{msg}"
    );
    assert!(
        msg.contains("invalid type: string \"fast\", expected f64"),
        "{msg}"
    );
}

#[test]
fn unknown_variable_suggests_the_closest_name() {
    let text = base().replace("to = \"support.F_seat\"", "to = \"support.F_set\"");
    let msg = error_of(&text, "bad-var");
    assert!(
        msg.contains(&format!("scene.toml:{}:", line_of(&text, "support.F_set"))),
        "{msg}"
    );
    assert!(
        msg.contains("unit 'support'")
            && msg.contains("has no variable 'F_set'; did you mean 'support.F_seat'?"),
        "{msg}"
    );
}

#[test]
fn unknown_unit_suggests_the_closest_name() {
    let text = base().replace("from = \"pad.F_tie\"", "from = \"pda.F_tie\"");
    let msg = error_of(&text, "bad-unit");
    assert!(
        msg.contains("no unit named 'pda'; did you mean 'pad'?"),
        "{msg}"
    );
}

#[test]
fn unknown_parameter_suggests_the_closest_name() {
    let text = base().replace("max_step = ", "maxstep = ");
    let msg = error_of(&text, "bad-param");
    assert!(
        msg.contains("unit 'support'")
            && msg.contains("no variable 'maxstep' to set; did you mean 'max_step'?"),
        "{msg}"
    );
}

#[test]
fn connection_from_an_input_is_refused_with_both_ends_named() {
    let text = base().replace(
        "from = \"rail.x\"\nto = \"pad.u_rail\"",
        "from = \"pad.u_rail\"\nto = \"rail.F\"",
    );
    let msg = error_of(&text, "from-input");
    assert!(msg.contains("connection from 'pad.u_rail': it is an input (causality Input), a connection must start at an output"), "{msg}");
    let text = base().replace("to = \"pad.u_rail\"", "to = \"pad.F_tie\"");
    let msg = error_of(&text, "to-output");
    assert!(
        msg.contains("connection 'rail.x' -> 'pad.F_tie': the destination is an output"),
        "{msg}"
    );
}

#[test]
fn input_connected_twice_is_refused() {
    let text = base().replace("to = \"pad.v_rail\"", "to = \"pad.u_rail\"");
    let msg = error_of(&text, "twice");
    assert!(
        msg.contains("input 'pad.u_rail' is connected twice: from 'rail.x' and from 'rail.v'"),
        "{msg}"
    );
}

#[test]
fn parameter_type_mismatch_is_refused() {
    let text = base().replace("m = 50.0", "m = true");
    let msg = error_of(&text, "param-type");
    assert!(
        msg.contains("unit 'rail', parameter 'm': the variable is Real, the scene gives a boolean"),
        "{msg}"
    );
}

#[test]
fn missing_fmu_file_names_unit_path_and_line() {
    let text = base().replace("pad.fmu", "pda.fmu");
    let msg = error_of(&text, "missing-fmu");
    assert!(
        msg.contains(&format!("scene.toml:{}:", line_of(&text, "pda.fmu"))),
        "{msg}"
    );
    assert!(
        msg.contains("unit 'pad': FMU file") && msg.contains("pda.fmu does not exist"),
        "{msg}"
    );
}

#[test]
fn iterative_scheme_without_tolerance_is_refused() {
    let text = common::oscillator_scene(1e-4, 0.001, "iterative = true", "");
    let msg = error_of(&text, "no-tol");
    assert!(
        msg.contains("tear variable 'rail.F' has no [[coupling.tolerance]]"),
        "{msg}"
    );
}

#[test]
fn tolerance_on_a_non_tear_variable_suggests_one() {
    let text = common::oscillator_scene(
        1e-4,
        0.001,
        "iterative = true\n[[coupling.tolerance]]\nvariable = \"support.F_sea\"\nabsolute = 100.0",
        "",
    );
    let msg = error_of(&text, "tol-name");
    assert!(
        msg.contains("coupling.tolerance 'support.F_sea' is not a tear variable")
            && msg.contains("did you mean 'support.F_seat'?"),
        "{msg}"
    );
}

#[test]
fn bad_acceleration_method_is_refused() {
    let text = common::oscillator_scene(1e-4, 0.001, "acceleration = { method = \"broyden\" }", "");
    let msg = error_of(&text, "bad-method");
    assert!(
        msg.contains("unknown variant `broyden`, expected one of `constant`, `aitken`, `iqn-ils`"),
        "{msg}"
    );
}

#[test]
fn an_fmu_with_a_broken_description_is_refused() {
    let broken = common::mass_variant("broken", |xml| xml.replace("valueReference=\"20\"", ""));
    let text = base().replace(
        &common::mass().display().to_string(),
        &broken.display().to_string(),
    );
    let msg = error_of(&text, "broken-md");
    assert!(
        msg.contains("modelDescription.xml") && msg.contains("valueReference"),
        "{msg}"
    );
    let wrong_guid = common::mass_variant("guid", |xml| xml.replace("ma55", "beef"));
    let text = base().replace(
        &common::mass().display().to_string(),
        &wrong_guid.display().to_string(),
    );
    let msg = error_of(&text, "bad-guid");
    assert!(
        msg.contains("unit 'rail': fmi2Instantiate returned fmi2Error")
            && msg.contains("wrong GUID {c0ffee00-0000-4000-8000-00000000beef}"),
        "{msg}"
    );
}

#[test]
fn connection_type_mismatch_names_both_ends() {
    let int_x = common::mass_variant("intx", |xml| {
        xml.replace(
            r#"causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="v""#,
            r#"causality="output" variability="discrete" initial="exact"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="v""#,
        )
    });
    let text = base().replace(
        &common::mass().display().to_string(),
        &int_x.display().to_string(),
    );
    let msg = error_of(&text, "type-mismatch");
    assert!(
        msg.contains("connection 'rail.x' (Integer) -> 'pad.u_rail' (Real): types differ"),
        "{msg}"
    );
}
