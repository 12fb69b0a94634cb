//! The flow configurations: which parts are in the flow, their outlines, and the domain
//! around them.
//!
//! Geometry is given in the body frame of ISO 8855 projected on the centre plane: x forward,
//! z up, metres, relative to the reference point (the CG at its design position for the car,
//! the section centre for the beam). The simulation ([`crate::simulation`]) maps it onto the
//! lattice, where the air flows from the lattice's left edge to its right, so lattice
//! `X = -x` and `Y = z`.

pub mod beam;
pub mod car;

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::finite_wing::FiniteWing;

/// What a part is, for the per-part outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PartKind {
    /// Moves with the body (heave, pitch): `*_body` outputs.
    Body,
    /// Moves with the body and turns about its pivot by the wing angle: `*_wing` outputs.
    Wing,
}

/// A rigid part: a closed outline and the point it turns about.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// Name, for messages.
    pub name: String,
    /// Body or wing.
    pub kind: PartKind,
    /// The pivot (m, x forward, z up, from the reference point at design position): the
    /// wing turns about it; for body parts it is the reference point itself.
    pub pivot: (f64, f64),
    /// The outline (m, x forward, z up, relative to the pivot), as a closed polygon.
    pub outline: Vec<(f64, f64)>,
}

/// What bounds the flow below the parts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Floor {
    /// A free-slip far field (the beam in a wind tunnel's free stream).
    FreeSlip,
    /// The road, moving backward at the car's speed in the car's frame: a free-slip floor
    /// whose wall model drags the air toward the road's speed
    /// ([`crate::wall_function`]).
    Road,
}

/// What bounds the flow above the parts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Ceiling {
    /// A free-slip wall (a wind tunnel's; the beam's rig). It mirrors sound back down.
    #[default]
    FreeSlip,
    /// Open air: a non-reflecting far field that lets sound out
    /// ([`crate::lattice::Cell::OpenTop`]).
    Open,
}

/// The rectangle of air around the reference point (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Domain {
    /// Length ahead of the reference point (toward the inflow).
    pub upstream: f64,
    /// Length behind the reference point (toward the outflow).
    pub downstream: f64,
    /// Height below the reference point (to the floor).
    pub below: f64,
    /// Height above the reference point (to the ceiling).
    pub above: f64,
    /// The lower boundary.
    pub floor: Floor,
    /// The upper boundary.
    #[serde(default)]
    pub ceiling: Ceiling,
    /// Length of the absorbing layer before the outlet (m; 0: an eighth of the domain).
    #[serde(default)]
    pub outlet_sponge: f64,
}

impl Domain {
    /// Total length (m).
    pub fn length(&self) -> f64 {
        self.upstream + self.downstream
    }

    /// Total height (m).
    pub fn height(&self) -> f64 {
        self.below + self.above
    }
}

/// A rectangle of the domain where the grid is refined (m, x forward and z up from the
/// reference point at its design position, like the parts). A simulation that starts at
/// another heave or pitch moves all boxes with the finest box's centre, once.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefinedBox {
    /// How many times the grid is halved inside (1: twice as fine as the base grid). A box of
    /// level `n > 1` must lie inside one of level `n - 1`.
    pub level: u32,
    /// Rear and front ends (m).
    pub x: (f64, f64),
    /// Bottom and top (m); a bottom at or below the floor refines down to the floor.
    pub z: (f64, f64),
}

/// A configuration's parts and domain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// The parts.
    pub parts: Vec<Part>,
    /// The domain around the reference point.
    pub domain: Domain,
    /// The length the configuration's coefficients and Reynolds number refer to (m).
    pub reference_length: f64,
    /// The default span (m) the 2D loads per metre are multiplied by: the beam's length, the
    /// car's body's effective width.
    pub span: f64,
    /// The wing at its own span, for its default width and finite-span correction (`None`:
    /// no wing).
    #[serde(default)]
    pub wing: Option<FiniteWing>,
    /// The default grid spacing (m) of the base grid.
    pub resolution: f64,
    /// Where the grid is refined, finest last; the `refinement_levels` parameter chooses how
    /// many levels of them are used.
    #[serde(default)]
    pub refinement: Vec<RefinedBox>,
    /// The levels of `refinement` used by default.
    #[serde(default)]
    pub default_refinement_levels: u32,
    /// The collision's hybrid share by default
    /// ([`crate::simulation::FlowSettings::hybrid_share`]).
    #[serde(default)]
    pub default_hybrid_share: f64,
}

/// The geometries the `configuration` parameter selects.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Configuration {
    /// The study's square beam (50 mm section) in a wind tunnel's free stream.
    Beam,
    /// The study's car (body with splitter, rear wing on a pivot) over the road.
    Car,
}

impl Configuration {
    /// Every configuration's name, for messages.
    pub const NAMES: &'static [&'static str] = &["beam", "car"];

    /// The configuration's parts and default domain. The car reads its outlines from the
    /// `resources` directory (the FMU's unpacked `resources/`) and is placed about its centre
    /// of gravity `cg` (car-body frame: m, x forward from the front axle, z up from the road).
    pub fn geometry(
        self,
        resources: &Path,
        cg: (f64, f64),
    ) -> Result<Geometry, car::GeometryError> {
        match self {
            Configuration::Beam => Ok(beam::geometry()),
            Configuration::Car => Ok(car::CarDesign::load(resources)?.geometry(cg)),
        }
    }

    /// The span (m) the configuration's 2D loads per metre are multiplied by by default, as
    /// [`Geometry::span`] gives it, without building the geometry (the car's is read from
    /// `resources`).
    pub fn default_span(self, resources: &Path) -> Result<f64, car::GeometryError> {
        match self {
            Configuration::Beam => Ok(beam::LENGTH),
            Configuration::Car => car::effective_width(resources),
        }
    }
}

impl fmt::Display for Configuration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Configuration::Beam => "beam",
            Configuration::Car => "car",
        })
    }
}

/// A configuration name that is not known.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("configuration \"{0}\" is not known (known: {known})", known = Configuration::NAMES.join(", "))]
pub struct UnknownConfiguration(pub String);

impl FromStr for Configuration {
    type Err = UnknownConfiguration;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        match name.trim() {
            "beam" => Ok(Configuration::Beam),
            "car" => Ok(Configuration::Car),
            other => Err(UnknownConfiguration(other.to_owned())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn configurations_parse_by_name_and_unknown_names_are_named_in_the_error() {
        assert_eq!("beam".parse::<Configuration>(), Ok(Configuration::Beam));
        assert_eq!(" car ".parse::<Configuration>(), Ok(Configuration::Car));
        let error = "plane".parse::<Configuration>().unwrap_err();
        assert_eq!(
            error.to_string(),
            "configuration \"plane\" is not known (known: beam, car)"
        );
    }

    #[test]
    fn the_default_span_is_the_geometrys_without_building_it() {
        let resources = car::source_resources();
        for configuration in [Configuration::Beam, Configuration::Car] {
            let geometry = configuration.geometry(&resources, (-1.0, 0.5)).unwrap();
            assert_eq!(
                configuration.default_span(&resources).unwrap(),
                geometry.span,
                "{configuration}"
            );
        }
        let missing = Configuration::Car.default_span(Path::new("/nonexistent"));
        assert!(missing.unwrap_err().to_string().contains("car.json"));
    }
}
