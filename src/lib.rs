//! guideway: the dynamics of vehicles on guideways (a re-creation of APLDYN, 1970s) with FMI 2.0
//! Co-Simulation export.
//!
//! Data flows one way: model file -> [`model::Model`] -> `system::System` -> integration
//! ([`integrators`]) -> output channels -> CSV and plots, or fmi2GetReal.
#![deny(unsafe_code)]

pub mod elements;
pub mod error;
pub mod fmi2;
pub mod fmu;
pub mod guideway;
pub mod integrators;
pub mod interface;
pub mod limits;
pub mod metrics;
pub mod model;
pub mod output;
pub mod sim;
pub mod sweep;
pub mod system;
pub mod units;

pub use error::{Error, ModelError, Result};
pub use sim::Simulation;
