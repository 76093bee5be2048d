//! The comfort meters of `outputs.comfort` and the channels they add (`<name>.weighted`, ...).
//!
//! [`crate::output::observe`] answers a meter channel with 0; the meters' values come from their
//! states, which the simulation steps after every accepted integration step ([`Meters::fill`]).

use super::{Channel, Source};
use crate::error::ModelError;
use crate::metrics::meter::{Meter, MeterOutput, MeterState};
use crate::metrics::weighting::Weighting;
use crate::model::{ComfortMeter, Model};
use crate::system::System;
use crate::units::Quantity;

/// The comfort meters of `outputs.comfort`.
#[derive(Debug, Clone, Default)]
pub struct Meters {
    pub meters: Vec<Meter>,
    /// Each meter's input channel.
    pub inputs: Vec<Channel>,
    /// The channels they add (`<name>.weighted`, ...).
    pub channels: Vec<Channel>,
}

impl Meters {
    /// The meters of `model.outputs.comfort`, their input channels checked against `sys`.
    pub fn build(sys: &System, model: &Model, file: &str) -> Result<Meters, ModelError> {
        let mut out = Meters::default();
        let mut names = std::collections::HashSet::new();
        for (k, spec) in model.outputs.comfort.iter().enumerate() {
            let path = format!("$.outputs.comfort[{k}]");
            if spec.name.is_empty() || !names.insert(spec.name.clone()) {
                return Err(ModelError::new(
                    file,
                    format!("{path}.name"),
                    format!("meter name \"{}\" is empty or used twice", spec.name),
                ));
            }
            if !(spec.tau.is_finite() && spec.tau > 0.0) {
                return Err(ModelError::new(
                    file,
                    format!("{path}.tau"),
                    format!("must be a finite time > 0 s, got {}", spec.tau),
                ));
            }
            out.add(sys, spec, file, &path)?;
        }
        Ok(out)
    }

    /// One meter, its input channel and the channels it adds.
    fn add(
        &mut self,
        sys: &System,
        spec: &ComfortMeter,
        file: &str,
        path: &str,
    ) -> Result<(), ModelError> {
        let src = super::select(
            sys,
            &[],
            std::slice::from_ref(&spec.channel),
            file,
            &format!("{path}.channel"),
        )
        .map_err(|mut e| {
            e.path = format!("{path}.channel");
            e
        })?
        .remove(0);
        let rotational = match src.quantity {
            Quantity::Acceleration => false,
            Quantity::AngularAcceleration => true,
            q => {
                return Err(ModelError::new(
                    file,
                    format!("{path}.channel"),
                    format!(
                        "\"{}\" is a {q:?} channel; a comfort meter needs an acceleration (a `.acc` channel)",
                        spec.channel
                    ),
                ))
            }
        };
        let weighting = weighting_of(spec, rotational, file, path)?;
        let meter = self.meters.len();
        for what in MeterOutput::ALL {
            let name = format!("{}.{}", spec.name, what.suffix());
            // A clash with another channel is refused by `output::check_unique`, naming both.
            let quantity = match (what, rotational) {
                (MeterOutput::Vdv, false) => Quantity::VibrationDose,
                (MeterOutput::Vdv, true) => Quantity::AngularVibrationDose,
                _ => src.quantity,
            };
            self.channels.push(Channel {
                name,
                quantity,
                description: what.describe(weighting, spec.tau, &spec.channel),
                source: Source::Meter { meter, what },
            });
        }
        self.meters.push(Meter::new(weighting, spec.tau));
        self.inputs.push(src);
        Ok(())
    }

    /// Values of meter channels in `channels` from the meters' `states` (observe gave 0).
    pub fn fill(&self, states: &[MeterState], channels: &[Channel], vals: &mut [(f64, f64)]) {
        for (c, v) in channels.iter().zip(vals.iter_mut()) {
            if let Source::Meter { meter, what } = c.source {
                if let Some(st) = states.get(meter) {
                    *v = self.meters[meter].value(st, what);
                }
            }
        }
    }

    /// Whether `states` fit these meters (a saved state of another model does not).
    pub fn fit(&self, states: &[MeterState]) -> bool {
        states.len() == self.meters.len()
            && states
                .iter()
                .zip(&self.meters)
                .all(|(st, m)| st.x.len() == m.order())
    }
}

/// The meter's weighting: given, or We for a rotation, or the axis' weighting of a translation.
fn weighting_of(
    spec: &ComfortMeter,
    rotational: bool,
    file: &str,
    path: &str,
) -> Result<Weighting, ModelError> {
    match spec.weighting {
        Some(w) => Ok(w),
        None if rotational => Ok(Weighting::We),
        None => crate::metrics::axis_of_channel(&spec.channel)
            .map(|a| a.weighting())
            .ok_or_else(|| {
                ModelError::new(
                    file,
                    format!("{path}.weighting"),
                    format!(
                        "cannot tell the axis of \"{}\": give the weighting (Wk, Wd, Wc, We, Wj, Wf)",
                        spec.channel
                    ),
                )
            }),
    }
}
