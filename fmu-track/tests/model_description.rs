//! The committed modelDescription.xml and the unit's variable table agree in every variable.
//! `cargo xtask descriptions` (FMI_BLESS=1) writes model-descriptions/track/modelDescription.xml.

use fmi::CoSimModel;
use std::path::Path;

#[test]
fn model_description_matches_variable_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../model-descriptions/track/modelDescription.xml");
    let blessing = std::env::var_os("FMI_BLESS").is_some_and(|v| v == "1");
    if !blessing && !path.exists() {
        // Not yet generated: the table itself must still be valid.
        let problems = fmi::description::check_table(&fmu_track::fmi::TrackUnit::INFO);
        assert!(problems.is_empty(), "{}", problems.join("\n"));
        eprintln!(
            "{} not generated yet: run `cargo xtask descriptions`",
            path.display()
        );
        return;
    }
    let problems = fmi::description::check_or_bless(&fmu_track::fmi::TrackUnit::INFO, &path);
    assert!(
        problems.is_empty(),
        "{}:\n{}\n(regenerate with `cargo xtask descriptions`)",
        path.display(),
        problems.join("\n")
    );
}
