//! `cargo xtask flow-map [--configuration car|beam] [options]`: a configuration's
//! quasi-steady coefficient map from steady CFD runs, written to
//! `fmu-flow/resources/maps/<configuration>-quasi-steady.json`, which the Flow FMU packs and
//! reads with `model = quasi-steady`.
//!
//! - `car` (the default; [`car`]): `[--resolution DX] [--develop S] [--average S]`.
//! - `beam` ([`beam`]): `[--resolution DX] [--develop S] [--average S] [--block S]
//!   [--turbulence I] [--angles DEG,DEG,...] [--out FILE]`.

#[path = "../common/mod.rs"]
mod common;

mod beam;
mod car;

use anyhow::{Result, bail};

fn main() -> Result<()> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let configuration = common::text(&args, "--configuration")?
        .unwrap_or("car")
        .to_owned();
    if let Some(i) = args.iter().position(|a| a == "--configuration") {
        args.drain(i..i + 2);
    }
    let known: &[&str] = match configuration.as_str() {
        "car" => &car::OPTIONS,
        "beam" => &beam::OPTIONS,
        other => bail!("flow-map: --configuration {other} is unknown (use car or beam)"),
    };
    if let Some(unknown) = args
        .iter()
        .step_by(2)
        .find(|a| !known.contains(&a.as_str()))
    {
        bail!(
            "flow-map --configuration {configuration}: unknown option {unknown} (use {})",
            known.join(", ")
        );
    }
    match configuration.as_str() {
        "beam" => beam::build(&args),
        _ => car::build(&args),
    }
}
