//! Resolving `[[connection]]` tables: an output feeding an input of the same type family,
//! with a matching unit unless a gain or offset converts it, and one source per input.

use std::collections::BTreeMap;

use fmi2::model_description::{BaseType, Causality};

use super::toml_file::ConnectionFile;
use super::variables::{resolve_path, scalar_of};
use crate::system::{Connection, InstanceSpec};

/// The connections of the file, checked.
pub(super) fn resolve_connections(
    instances: &[InstanceSpec],
    connections: &[ConnectionFile],
) -> Result<Vec<Connection>, String> {
    let mut resolved = Vec::with_capacity(connections.len());
    let mut sources: BTreeMap<String, String> = BTreeMap::new();
    for connection in connections {
        let from = resolve_path(instances, &connection.from)?;
        let to = resolve_path(instances, &connection.to)?;
        let from_scalar = scalar_of(instances, &from);
        let to_scalar = scalar_of(instances, &to);
        let what = format!("connection {} -> {}", from.path, to.path);
        if from_scalar.causality() != Causality::Output {
            return Err(format!(
                "{what}: {} is not an output ({:?})",
                from.path,
                from_scalar.causality()
            ));
        }
        if to_scalar.causality() != Causality::Input {
            return Err(format!(
                "{what}: {} is not an input ({:?})",
                to.path,
                to_scalar.causality()
            ));
        }
        let family = |kind: BaseType| match kind {
            BaseType::Enumeration => BaseType::Integer,
            other => other,
        };
        if family(from.kind) != family(to.kind) {
            return Err(format!(
                "{what}: type mismatch, {} is {} but {} is {}",
                from.path,
                from.kind.xml_name(),
                to.path,
                to.kind.xml_name()
            ));
        }
        let transformed = connection.gain.is_some() || connection.offset.is_some();
        if transformed && from.kind != BaseType::Real {
            return Err(format!(
                "{what}: gain and offset apply to Real connections only"
            ));
        }
        if let (Some(a), Some(b), false) = (&from.unit, &to.unit, transformed) {
            if a != b {
                return Err(format!(
                    "{what}: unit mismatch, {a} -> {b} (add a gain to convert, for example a stiffness in {b}/{a})"
                ));
            }
        }
        for (label, number) in [("gain", connection.gain), ("offset", connection.offset)] {
            if number.is_some_and(|n| !n.is_finite()) {
                return Err(format!("{what}: {label} must be finite"));
            }
        }
        if let Some(previous) = sources.insert(to.path.clone(), from.path.clone()) {
            return Err(format!(
                "{} has two sources: {previous} and {}",
                to.path, from.path
            ));
        }
        resolved.push(Connection {
            from,
            to,
            gain: connection.gain.unwrap_or(1.0),
            offset: connection.offset.unwrap_or(0.0),
        });
    }
    Ok(resolved)
}
