//! Input and output, the top layer: the one configuration file format ([`config`]), what the
//! CLI and the app export ([`export`], with the map's colour ramp in [`palette`]), and the
//! reader for tracked marker files ([`markers`]).

pub mod config;
pub mod export;
pub mod markers;
pub mod palette;

pub use config::{Config, ConfigError};
