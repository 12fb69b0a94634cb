//! The five fuzz targets, one module each: the modelDescription parser, the TOML system
//! loader, the CSV signal reader, the SSP reader and the FMU archive unpacker.

pub mod archive;
pub mod model_description;
pub mod signals;
pub mod ssp;
pub mod system_toml;

pub use archive::Archive;
pub use model_description::ModelDescription;
pub use signals::Signals;
pub use ssp::Ssp;
pub use system_toml::SystemToml;
