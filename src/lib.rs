//! guideway: the dynamics of vehicles on guideways (a re-creation of APLDYN, 1970s) with FMI 2.0
//! Co-Simulation export.
//!
//! Data flows one way, bottom to top; a module uses only lower layers (`scripts/lib/arch.py check
//! --layers`, run by `scripts/test`, fails otherwise):
//!
//! 0. [`error`], [`units`], [`limits`]: vocabulary.
//! 1. [`integrators`], [`metrics`]: generic numerics; they know nothing of the model file.
//! 2. [`model`]: the model file's types and their checks, names, JSON paths, trains, tables.
//! 3. [`guideway`] (lines, roughness profiles from the model's specs, the motion along the line,
//!    rail irregularities), [`dofs`] (the DOF map), [`track`] (curved track geometry), [`rail`]
//!    (wheel-rail contact geometry, Hertz, Kalker, creep saturation).
//! 4. [`elements`]: the element library (the `Element` trait, `REGISTRY`).
//! 5. [`system`]: the assembled system (`System::build`, constraints, mass solve).
//! 6. [`output`]: channels, CSV and plots.
//! 7. `interface`: the FMI variable vocabulary shared by `fmu` and `fmi2` (leaving `sim`).
//! 8. [`sim`]: the facade that the CLI, the sweep and the FMI layer use.
//! 9. [`sweep`], [`fmu`] (the FMU exporter), [`modes`] (modal analysis, critical speeds),
//!    [`report`] (the HTML report). 10. [`fmi2`] (the FMI 2.0 entry points).
//! 11. `main.rs` and `src/bin`.
#![deny(unsafe_code)]

pub mod dofs;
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
pub mod modes;
pub mod output;
pub mod rail;
pub mod report;
pub mod sim;
pub mod sweep;
pub mod system;
pub mod track;
pub mod units;

pub use error::{Error, ModelError, Result};
pub use sim::Simulation;
