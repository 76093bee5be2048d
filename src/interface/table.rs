//! The value-reference table: every exposed variable and where it lives in the model.
//! Value reference = index; parameters first (fmi section order), then inputs, then outputs.

use super::{units::quantity_of, Causality, InterfaceError, Variability, Variable};
use crate::elements::ParsedElement;
use crate::error::ModelError;
use crate::model::{FmiInput, FmiParameter, Model};
use crate::output::Channel;
use crate::units::Quantity;
use serde_json::Value;
use std::collections::HashSet;

/// How a variable maps onto the model: the index among the parameters, inputs or outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarRef {
    Param(usize),
    Input(usize),
    Output(usize),
}

/// The exposed variables and their mapping onto the model.
#[derive(Debug, Clone)]
pub struct VarTable {
    vars: Vec<Variable>,
    refs: Vec<VarRef>,
    /// Each parameter's path into the model file.
    paths: Vec<String>,
    n_inputs: usize,
}

impl VarTable {
    /// The table of a model whose FMU outputs are `outputs`, with the parameters' start values
    /// read from `source` (the model file's JSON; left-out documented defaults from the typed
    /// model).
    pub fn build(
        source: &Value,
        model: &Model,
        elements: &[ParsedElement],
        outputs: &[Channel],
        file: &str,
    ) -> Result<(VarTable, Vec<f64>), ModelError> {
        let mut t = VarTable {
            vars: Vec::new(),
            refs: Vec::new(),
            paths: Vec::new(),
            n_inputs: 0,
        };
        let mut names = HashSet::new();
        let values = t.add_parameters(source, model, elements, &mut names, file)?;
        let inputs = model.fmi.as_ref().map(|f| &f.inputs[..]).unwrap_or(&[]);
        t.add_inputs(inputs, &mut names, file)?;
        t.add_outputs(outputs, &mut names, file)?;
        Ok((t, values))
    }

    /// The fmi section's parameters, or the documented default set (the vehicle speed).
    fn add_parameters(
        &mut self,
        source: &Value,
        model: &Model,
        elements: &[ParsedElement],
        names: &mut HashSet<String>,
        file: &str,
    ) -> Result<Vec<f64>, ModelError> {
        let default = [FmiParameter {
            name: "speed".into(),
            path: "options.speed".into(),
            tunable: false,
            description: Some("forward speed of the vehicle frame".into()),
        }];
        let list = model
            .fmi
            .as_ref()
            .map(|f| &f.parameters[..])
            .unwrap_or(&default);
        let mut values = Vec::new();
        for (k, p) in list.iter().enumerate() {
            let path = format!("$.fmi.parameters[{k}]");
            let value = crate::model::path::get_number_or_default(source, model, &p.path)
                .map_err(|e| ModelError::new(file, format!("{path}.path"), e))?;
            claim(names, &p.name, file, format!("{path}.name"))?;
            self.paths.push(p.path.clone());
            self.refs.push(VarRef::Param(k));
            self.vars.push(Variable {
                name: p.name.clone(),
                description: p
                    .description
                    .clone()
                    .unwrap_or_else(|| format!("model value {}", p.path)),
                quantity: quantity_of(&p.path, model, elements),
                causality: Causality::Parameter,
                variability: if p.tunable {
                    Variability::Tunable
                } else {
                    Variability::Fixed
                },
                start: value,
                depends_on: vec![],
            });
            values.push(value);
        }
        Ok(values)
    }

    fn add_inputs(
        &mut self,
        inputs: &[FmiInput],
        names: &mut HashSet<String>,
        file: &str,
    ) -> Result<(), ModelError> {
        for (k, inp) in inputs.iter().enumerate() {
            claim(names, inp.name(), file, format!("$.fmi.inputs[{k}].name"))?;
            let (quantity, description) = input_quantity_and_description(inp);
            self.refs.push(VarRef::Input(k));
            self.vars.push(Variable {
                name: inp.name().to_string(),
                description,
                quantity,
                causality: Causality::Input,
                variability: Variability::Continuous,
                start: 0.0,
                depends_on: vec![],
            });
        }
        self.n_inputs = inputs.len();
        Ok(())
    }

    fn add_outputs(
        &mut self,
        outputs: &[Channel],
        names: &mut HashSet<String>,
        file: &str,
    ) -> Result<(), ModelError> {
        for (k, c) in outputs.iter().enumerate() {
            if !names.insert(c.name.clone()) {
                return Err(ModelError::new(
                    file,
                    "$.fmi.outputs",
                    format!("variable name \"{}\" used twice", c.name),
                ));
            }
            self.refs.push(VarRef::Output(k));
            self.vars.push(Variable {
                name: c.name.clone(),
                description: c.description.clone(),
                quantity: c.quantity,
                causality: Causality::Output,
                variability: Variability::Continuous,
                start: 0.0,
                depends_on: vec![],
            });
        }
        Ok(())
    }

    /// Exposed variables; value reference = index.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    /// The variable at value reference `vr` and where it maps.
    pub fn get(&self, vr: usize) -> Result<(&Variable, VarRef), InterfaceError> {
        match (self.vars.get(vr), self.refs.get(vr)) {
            (Some(v), Some(&r)) => Ok((v, r)),
            _ => Err(InterfaceError::UnknownVr {
                vr,
                count: self.vars.len(),
            }),
        }
    }

    /// The parameters' paths into the model file, in parameter order.
    pub fn param_paths(&self) -> &[String] {
        &self.paths
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Value reference of input `k`.
    pub fn input_vr(&self, k: usize) -> usize {
        self.paths.len() + k
    }

    /// Value reference of FMU output `k`.
    pub fn output_vr(&self, k: usize) -> usize {
        self.paths.len() + self.n_inputs + k
    }

    /// Record that output `k` depends directly on input `j`.
    pub fn add_dependency(&mut self, output: usize, input: usize) {
        let (o, i) = (self.output_vr(output), self.input_vr(input));
        self.vars[o].depends_on.push(i);
    }
}

/// Take `name` for a variable, refusing a second use.
fn claim(
    names: &mut HashSet<String>,
    name: &str,
    file: &str,
    path: String,
) -> Result<(), ModelError> {
    if names.insert(name.to_string()) {
        Ok(())
    } else {
        Err(ModelError::new(
            file,
            path,
            format!("duplicate variable name \"{name}\""),
        ))
    }
}

/// An input's quantity (from the direction or DOF it acts on) and its description.
fn input_quantity_and_description(inp: &FmiInput) -> (Quantity, String) {
    use crate::dofs::is_rotation;
    let force_or_moment = |direction: &str| {
        if is_rotation(direction) {
            Quantity::Moment
        } else {
            Quantity::Force
        }
    };
    match inp {
        FmiInput::Force {
            node,
            direction,
            description,
            ..
        } => (
            force_or_moment(direction),
            description
                .clone()
                .unwrap_or_else(|| format!("external force on {node} along {direction}")),
        ),
        FmiInput::Actuator {
            direction,
            description,
            ..
        } => (
            force_or_moment(direction),
            description.clone().unwrap_or_else(|| {
                if is_rotation(direction) {
                    format!("actuator torque about {direction}, positive turns b against a")
                } else {
                    "actuator force, positive pushes the ends apart".into()
                }
            }),
        ),
        FmiInput::Displacement {
            dof, description, ..
        } => (
            if is_rotation(dof.rsplit('.').next().unwrap_or("")) {
                Quantity::Angle
            } else {
                Quantity::Length
            },
            description
                .clone()
                .unwrap_or_else(|| format!("prescribed displacement of {dof}")),
        ),
        FmiInput::Roughness {
            roughness,
            description,
            ..
        } => (
            Quantity::Length,
            description
                .clone()
                .unwrap_or_else(|| format!("value of roughness function {roughness}")),
        ),
    }
}
