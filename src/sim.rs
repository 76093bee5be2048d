//! The simulation facade: the one interface that the CLI, the sweep runner and the FMI layer use.
//!
//! `src/fmi2/` knows nothing of elements or constraints: it sees variables (value reference =
//! index into [`Simulation::variables`]), `initialize`, `advance_to`, and a state value that it can
//! save and restore. This is the part Reference-FMUs' `model.h` plays, for every model at once.

use crate::error::{Error, IntegratorError, ModelError, Result};
use crate::integrators::{driver::StepControl, Integrator, State, Stats};
use crate::metrics::meter::{Meter, MeterOutput, MeterState};
use crate::model::{FmiInput, Initial, Model};
use crate::output::Channel;
use crate::system::System;
use crate::units::{Quantity, UnitSystem};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// FMI causality of an exposed variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// FMI variability of an exposed variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
}

/// One exposed scalar (all are fmi2Real). Value reference = index in [`Simulation::variables`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// Structured, dotted name (`body.z`, `front_tire.force`, `speed`).
    pub name: String,
    pub description: String,
    pub quantity: Quantity,
    pub causality: Causality,
    pub variability: Variability,
    /// Start value (parameters and inputs; for outputs the value at the initial point is computed).
    pub start: f64,
    /// Outputs only: indices (value references) of the inputs this output depends on directly
    /// (a change of the input changes the output at the same instant, without integration).
    pub depends_on: Vec<usize>,
}

/// The model's DefaultExperiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: f64,
    /// The output sampling interval, used as the communication step.
    pub step_size: f64,
    /// Relative tolerance of the adaptive method, when the model uses one.
    pub tolerance: Option<f64>,
}

/// GUID of a model without data files: [`package_guid`] with no resources.
pub fn model_guid(model_bytes: &[u8]) -> String {
    package_guid(model_bytes, &[])
}

/// GUID of a packed model: a hash of the runtime's version, the model file's bytes and every
/// packed data file's name (inside `resources/`) and bytes, in name order, formatted as a UUID.
/// The packager writes it to modelDescription.xml; fmi2Instantiate recomputes it from
/// `resources/` and refuses a mismatch, so a replaced data file is refused like a replaced
/// model. Without data files it is the hash of the model alone (model JSON never holds a NUL
/// byte, so the separator below cannot be forged by the model's bytes).
pub fn package_guid(model_bytes: &[u8], resources: &[(String, Vec<u8>)]) -> String {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    h.update(b"guideway-runtime-");
    h.update(env!("CARGO_PKG_VERSION").as_bytes());
    h.update([0u8]);
    h.update(model_bytes);
    let mut sorted: Vec<&(String, Vec<u8>)> = resources.iter().collect();
    sorted.sort_by(|a, b| a.0.cmp(&b.0));
    for (name, data) in sorted {
        h.update(b"\0resource\0");
        h.update((name.len() as u64).to_le_bytes());
        h.update(name.as_bytes());
        h.update((data.len() as u64).to_le_bytes());
        h.update(data);
    }
    let d = h.finalize();
    let x: String = d.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}

/// Data files a model references, relative to the model file's directory, sorted.
pub fn data_files_of(model: &Model) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for r in &model.roughness {
        if let crate::model::Roughness::TableT { file: Some(f), .. }
        | crate::model::Roughness::TableX { file: Some(f), .. } = r
        {
            out.push(PathBuf::from(f));
        }
    }
    for f in &model.forces {
        if let crate::model::TimeFunction::Table { file: Some(f), .. } = &f.history {
            out.push(PathBuf::from(f));
        }
    }
    if let Initial::File { file } = &model.initial {
        out.push(PathBuf::from(file));
    }
    out.sort();
    out.dedup();
    out
}

/// A data file's path inside `resources/` (forward slashes), or `None` if it would leave it.
pub fn resource_name(rel: &Path) -> Option<String> {
    let mut parts = Vec::new();
    for c in rel.components() {
        match c {
            std::path::Component::Normal(p) => parts.push(p.to_str()?.to_string()),
            std::path::Component::CurDir => {}
            _ => return None,
        }
    }
    (!parts.is_empty()).then(|| parts.join("/"))
}

/// Everything an FMU state holds: integration state, parameter and input values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimState {
    pub initialized: bool,
    pub integ: crate::integrators::State,
    pub params: Vec<f64>,
    pub inputs: Vec<InputValue>,
    pub stats: crate::integrators::Stats,
    /// Comfort meters' states, in the order of `outputs.comfort`.
    pub meters: Vec<MeterState>,
}

/// An input's value, held or extrapolated linearly from the time it was set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct InputValue {
    pub value: f64,
    pub derivative: f64,
    pub t_set: f64,
}

/// How a variable maps onto the model.
#[derive(Debug, Clone)]
enum VarRef {
    Param(usize),
    Input(usize),
    Output(usize),
}

/// A parameter's path into the model file and whether it may change during a run.
#[derive(Debug, Clone)]
struct ParamDef {
    path: String,
    tunable: bool,
}

/// A model loaded and assembled, with its run state.
pub struct Simulation {
    file: String,
    base_dir: PathBuf,
    source: Value,
    model: Model,
    sys: System,
    /// The model's output channels (CSV), and the FMU's output channels.
    channels: Vec<Channel>,
    fmi_outputs: Vec<Channel>,
    vars: Vec<Variable>,
    refs: Vec<VarRef>,
    params: Vec<ParamDef>,
    param_values: Vec<f64>,
    param_start: Vec<f64>,
    input_start: Vec<f64>,
    integ: Box<dyn Integrator>,
    state: State,
    stats: Stats,
    initialized: bool,
    /// FMU outputs (value, rate) at the current state.
    cache: Option<Vec<(f64, f64)>>,
    /// Comfort meters, their input channels (one each) and their states.
    meters: Vec<Meter>,
    meter_inputs: Vec<Channel>,
    meter_states: Vec<MeterState>,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("file", &self.file)
            .field("t", &self.state.t)
            .finish()
    }
}

/// Parse model text into a Model, with JSON-path errors.
pub fn parse_model(text: &str, file: &str) -> std::result::Result<(Value, Model), ModelError> {
    let value: Value = serde_json::from_str(text).map_err(|e| {
        ModelError::new(
            file,
            format!("line {}, column {}", e.line(), e.column()),
            format!("not valid JSON: {e}"),
        )
    })?;
    let model = model_from_value(&value, file)?;
    Ok((value, model))
}

/// Typed model from a JSON value, with JSON-path errors.
pub fn model_from_value(value: &Value, file: &str) -> std::result::Result<Model, ModelError> {
    let value = &*crate::model::trains::expand(value, file)?;
    let model: Model = crate::elements::parse(value, file, "$")?;
    crate::model::validate::validate(&model, file)?;
    Ok(model)
}

impl Simulation {
    /// Read, validate and assemble the model file at `path`; data files are found relative to it.
    pub fn from_file(path: &Path) -> Result<Simulation> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let base = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        let label = path.display().to_string();
        Simulation::from_json_str(&text, &base, &label)
    }

    /// Parse, validate and assemble a model given as text; `base_dir` locates its data files and
    /// `file_label` names it in error messages.
    pub fn from_json_str(text: &str, base_dir: &Path, file_label: &str) -> Result<Simulation> {
        let (source, model) = parse_model(text, file_label)?;
        Simulation::from_value(source, model, base_dir, file_label)
    }

    fn from_value(
        source: Value,
        mut model: Model,
        base_dir: &Path,
        file: &str,
    ) -> Result<Simulation> {
        // A restart continues at the state file's time (started at 0, a car saved past a bump
        // would meet it again): an explicit start_time must agree with it.
        if let Initial::File { file: state } = &model.initial {
            let saved = read_state_file(base_dir, state, file)?;
            let given = source
                .pointer("/options/start_time")
                .and_then(Value::as_f64);
            match given {
                Some(t0) if t0 != saved.time => {
                    return Err(ModelError::new(
                        file,
                        "$.options.start_time",
                        format!(
                            "{t0:e} differs from the time of the state file \"{state}\" ({:e}): remove start_time (a restart starts at the state's time) or set it to that time",
                            saved.time
                        ),
                    )
                    .into())
                }
                _ => model.options.start_time = saved.time,
            }
            if model.options.end_time <= saved.time {
                return Err(ModelError::new(
                    file,
                    "$.options.end_time",
                    format!(
                        "must be > the state file's time ({:e}), got {:e}",
                        saved.time, model.options.end_time
                    ),
                )
                .into());
            }
        }
        let mut sys = System::build(&model, base_dir, file)?;
        let Meters {
            meters,
            inputs: meter_inputs,
            channels: meter_channels,
        } = build_meters(&sys, &model, file)?;
        crate::output::check_unique(&sys, &meter_channels, file)?;
        let channels = crate::output::select(
            &sys,
            &meter_channels,
            &model.outputs.channels,
            file,
            "$.outputs.channels",
        )?;
        check_sizes(&mut sys, &model, &source, file, channels.len())?;
        // Plots draw recorded channels only: an unknown name is a model error here, so that
        // `check` (which builds the simulation without running it) reports it too.
        for (k, p) in model.outputs.plots.iter().enumerate() {
            for (j, c) in p.channels.iter().enumerate() {
                if !channels.iter().any(|ch| &ch.name == c) {
                    return Err(ModelError::new(
                        file,
                        format!("$.outputs.plots[{k}].channels[{j}]"),
                        format!(
                            "channel \"{c}\" is not among the output channels ($.outputs.channels)"
                        ),
                    )
                    .into());
                }
            }
        }
        let fmi = model.fmi.clone().unwrap_or_default();
        let fmi_outputs = match &fmi.outputs {
            Some(names) => {
                crate::output::select(&sys, &meter_channels, names, file, "$.fmi.outputs")?
            }
            None => channels.clone(),
        };
        // Parameters: the fmi section's, or the documented default set (the vehicle speed).
        let mut params = Vec::new();
        let mut vars = Vec::new();
        let mut refs = Vec::new();
        let mut param_values = Vec::new();
        let plist: Vec<crate::model::FmiParameter> = if model.fmi.is_some() {
            fmi.parameters.clone()
        } else {
            vec![crate::model::FmiParameter {
                name: "speed".into(),
                path: "options.speed".into(),
                tunable: false,
                description: Some("forward speed of the vehicle frame".into()),
            }]
        };
        let mut names = std::collections::HashSet::new();
        for (k, p) in plist.iter().enumerate() {
            let path = format!("$.fmi.parameters[{k}]");
            let value = crate::model::path::get_number(&source, &p.path)
                .or_else(|e| {
                    // A documented default left out of the file: read it from the typed model.
                    // Its error is the better one: the typed model has every key, so a typo
                    // gets its "did you mean".
                    let typed = serde_json::to_value(&model).map_err(|_| e.clone())?;
                    crate::model::path::get_number(&typed, &p.path)
                })
                .map_err(|e| ModelError::new(file, format!("{path}.path"), e))?;
            if !names.insert(p.name.clone()) {
                return Err(ModelError::new(
                    file,
                    format!("{path}.name"),
                    format!("duplicate variable name \"{}\"", p.name),
                )
                .into());
            }
            params.push(ParamDef {
                path: p.path.clone(),
                tunable: p.tunable,
            });
            refs.push(VarRef::Param(k));
            vars.push(Variable {
                name: p.name.clone(),
                description: p
                    .description
                    .clone()
                    .unwrap_or_else(|| format!("model value {}", p.path)),
                quantity: quantity_of_path(&p.path),
                causality: Causality::Parameter,
                variability: if p.tunable {
                    Variability::Tunable
                } else {
                    Variability::Fixed
                },
                start: value,
                depends_on: vec![],
            });
            param_values.push(value);
        }
        for (k, inp) in fmi.inputs.iter().enumerate() {
            let path = format!("$.fmi.inputs[{k}]");
            if !names.insert(inp.name().to_string()) {
                return Err(ModelError::new(
                    file,
                    format!("{path}.name"),
                    format!("duplicate variable name \"{}\"", inp.name()),
                )
                .into());
            }
            let (quantity, description) = match inp {
                FmiInput::Force {
                    node,
                    direction,
                    description,
                    ..
                } => (
                    if crate::system::dofmap::is_rotation(direction) {
                        crate::units::Quantity::Moment
                    } else {
                        crate::units::Quantity::Force
                    },
                    description
                        .clone()
                        .unwrap_or_else(|| format!("external force on {node} along {direction}")),
                ),
                FmiInput::Actuator {
                    direction,
                    description,
                    ..
                } => (
                    if crate::system::dofmap::is_rotation(direction) {
                        crate::units::Quantity::Moment
                    } else {
                        crate::units::Quantity::Force
                    },
                    description
                        .clone()
                        .unwrap_or_else(|| "actuator force, positive pushes the ends apart".into()),
                ),
                FmiInput::Displacement {
                    dof, description, ..
                } => (
                    if crate::system::dofmap::is_rotation(dof.rsplit('.').next().unwrap_or("")) {
                        crate::units::Quantity::Angle
                    } else {
                        crate::units::Quantity::Length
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
                    crate::units::Quantity::Length,
                    description
                        .clone()
                        .unwrap_or_else(|| format!("value of roughness function {roughness}")),
                ),
            };
            refs.push(VarRef::Input(k));
            vars.push(Variable {
                name: inp.name().to_string(),
                description,
                quantity,
                causality: Causality::Input,
                variability: Variability::Continuous,
                start: 0.0,
                depends_on: vec![],
            });
        }
        let n_in = fmi.inputs.len();
        let first_input = params.len();
        for (k, c) in fmi_outputs.iter().enumerate() {
            if !names.insert(c.name.clone()) {
                return Err(ModelError::new(
                    file,
                    "$.fmi.outputs",
                    format!("variable name \"{}\" used twice", c.name),
                )
                .into());
            }
            refs.push(VarRef::Output(k));
            vars.push(Variable {
                name: c.name.clone(),
                description: c.description.clone(),
                quantity: c.quantity,
                causality: Causality::Output,
                variability: Variability::Continuous,
                start: 0.0,
                depends_on: vec![],
            });
        }
        let integ = model.options.integrator.build();
        let mut sim = Simulation {
            file: file.to_string(),
            base_dir: base_dir.to_path_buf(),
            source,
            model,
            sys,
            channels,
            fmi_outputs,
            vars,
            refs,
            params,
            param_start: param_values.clone(),
            param_values,
            input_start: vec![0.0; n_in],
            integ,
            state: State::default(),
            stats: Stats::default(),
            initialized: false,
            cache: None,
            meters,
            meter_inputs,
            meter_states: Vec::new(),
        };
        sim.state.t = sim.model.options.start_time;
        sim.sys.keep_last_accel(!sim.meters.is_empty());
        // The probe runs at load, at a made-up state: a non-finite output there is the model's
        // fault and must be located like any other load error (file and JSON path).
        sim.find_feedthrough(first_input, n_in).map_err(|e| {
            ModelError::new(
                file,
                "$.fmi.outputs",
                format!("not finite at a test state near rest (finding which outputs depend directly on inputs): {e}"),
            )
        })?;
        sim.check_stability();
        Ok(sim)
    }

    /// Outputs that depend directly on inputs: perturb each input at a generic state and see
    /// which outputs move at the same instant (structural zeros stay zero whatever the state).
    fn find_feedthrough(&mut self, first_input: usize, n_in: usize) -> Result<()> {
        if n_in == 0 || self.fmi_outputs.is_empty() {
            return Ok(());
        }
        let n = self.sys.nfree();
        // A deterministic, generic state: no accidental symmetry zeros.
        let q: Vec<f64> = (0..n)
            .map(|i| 1e-3 * (((i * 7919 + 13) % 101) as f64 / 101.0 - 0.37))
            .collect();
        let v: Vec<f64> = (0..n)
            .map(|i| 1e-3 * (((i * 104_729 + 7) % 97) as f64 / 97.0 - 0.61))
            .collect();
        let t = self.model.options.start_time + 1e-3;
        let eps = self.fd_eps();
        let base = crate::output::observe(&mut self.sys, &self.fmi_outputs, t, &q, &v, eps)?;
        for k in 0..n_in {
            let saved = self.sys.inputs[k];
            self.sys.inputs[k] = InputValue {
                value: 0.37 + saved.value,
                derivative: 0.0,
                t_set: t,
            };
            self.sys.invalidate();
            let pert = crate::output::observe(&mut self.sys, &self.fmi_outputs, t, &q, &v, eps)?;
            self.sys.inputs[k] = saved;
            self.sys.invalidate();
            for (o, (b, p)) in base.iter().zip(&pert).enumerate() {
                let scale = b.0.abs().max(p.0.abs()).max(1e-300);
                if (b.0 - p.0).abs() > 1e-12 * scale {
                    let vr = first_input + n_in + o;
                    self.vars[vr].depends_on.push(first_input + k);
                }
            }
        }
        Ok(())
    }

    /// Warn when an explicit method's step is beyond its stability limit for the highest
    /// frequency of the system linearized at rest (power iteration on da/dq, matrix-free).
    fn check_stability(&mut self) {
        let Some(limit) = self.integ.stability_limit() else {
            return;
        };
        if limit <= 0.0 {
            return;
        }
        let Some(w) = self.highest_frequency() else {
            return;
        };
        let h = self.step_used();
        if w * h > limit {
            let what = if h < self.model.options.step {
                format!(
                    "$.options.step = {}, capped at the output interval $.outputs.interval = {}",
                    crate::limits::fmt_num(self.model.options.step),
                    crate::limits::fmt_num(h)
                )
            } else {
                format!("$.options.step = {}", crate::limits::fmt_num(h))
            };
            self.sys.warnings.push(format!(
                "{what}: beyond the stability limit of {} for the highest mode ({:.1} Hz): omega h = {:.2} > {:.3}; use a step below {:.3e} s or an unconditionally stable method (newmark with 2 beta >= gamma >= 1/2, hht, generalized_alpha, trapezoid)",
                self.integ.name(),
                w / (2.0 * std::f64::consts::PI),
                w * h,
                limit,
                limit / w
            ));
        }
    }

    /// Estimate of the highest circular frequency, sqrt(|lambda_max(da/dq)|), at rest.
    pub fn highest_frequency(&mut self) -> Option<f64> {
        use crate::integrators::Dynamics;
        let n = self.sys.nfree();
        if n == 0 {
            return None;
        }
        let t = self.model.options.start_time;
        let q0 = vec![0.0; n];
        let zero = vec![0.0; n];
        let mut a0 = vec![0.0; n];
        self.sys.accel(t, &q0, &zero, &mut a0).ok()?;
        let mut x: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * ((i * 37 % 11) as f64)).collect();
        let mut lambda = 0.0;
        let mut a1 = vec![0.0; n];
        for _ in 0..80 {
            let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm == 0.0 || !norm.is_finite() {
                return None;
            }
            let eps = 1e-6;
            let q: Vec<f64> = x.iter().map(|v| eps * v / norm).collect();
            self.sys.accel(t, &q, &zero, &mut a1).ok()?;
            x = a1.iter().zip(&a0).map(|(a, b)| (a - b) / eps).collect();
            lambda = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        }
        self.sys.invalidate();
        (lambda.is_finite() && lambda > 0.0).then(|| lambda.sqrt())
    }

    fn fd_eps(&self) -> f64 {
        (1e-3 * self.model.options.step).max(1e-7)
    }

    /// The model's title.
    pub fn title(&self) -> &str {
        &self.model.title
    }
    /// The model's unit system.
    pub fn units(&self) -> UnitSystem {
        self.model.units
    }
    /// The typed model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The assembled system.
    pub fn system(&self) -> &System {
        &self.sys
    }
    /// Mutable access to the system, for unit tests only (dropping the moving-contact terms, the
    /// restart events): not in the built library.
    #[cfg(test)]
    pub(crate) fn system_mut(&mut self) -> &mut System {
        self.cache = None;
        &mut self.sys
    }
    /// The model file's label.
    pub fn file(&self) -> &str {
        &self.file
    }
    /// Warnings about the model (they do not stop a run).
    pub fn warnings(&self) -> &[String] {
        &self.sys.warnings
    }
    /// Integration counters so far.
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// The integrator in use.
    pub fn integrator(&self) -> &dyn Integrator {
        self.integ.as_ref()
    }
    /// Known event times.
    pub fn events(&self) -> &[f64] {
        &self.sys.events
    }
    /// The model's output channels (results.csv columns).
    pub fn channels(&self) -> &[Channel] {
        &self.channels
    }
    /// Exposed variables; value reference = index. Parameters first (fmi section order), then
    /// inputs, then outputs.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }
    /// DefaultExperiment values from the model's options.
    pub fn experiment(&self) -> Experiment {
        let o = &self.model.options;
        let tolerance = match &o.integrator {
            crate::integrators::Method::DormandPrince { rtol, .. } => Some(*rtol),
            _ => None,
        };
        Experiment {
            start_time: o.start_time,
            stop_time: o.end_time,
            step_size: self.output_interval(),
            tolerance,
        }
    }
    /// Output sampling interval (defaults to the time step).
    pub fn output_interval(&self) -> f64 {
        self.model
            .outputs
            .interval
            .unwrap_or(self.model.options.step)
    }
    /// The largest step a run takes: `options.step`, or the output interval when that is
    /// shorter (every step ends on a sampling point).
    pub fn step_used(&self) -> f64 {
        self.model.options.step.min(self.output_interval())
    }
    /// Data files the model references, relative to the model file's directory.
    pub fn data_files(&self) -> Vec<PathBuf> {
        data_files_of(&self.model)
    }

    /// The data files as packed in an FMU: (name inside `resources/`, bytes), read from the
    /// model's directory. The packager packs and hashes these; the runtime hashes them again.
    pub fn packed_resources(&self) -> Result<Vec<(String, Vec<u8>)>> {
        let mut out: Vec<(String, Vec<u8>)> = Vec::new();
        for rel in self.data_files() {
            let name = resource_name(&rel).ok_or_else(|| {
                Error::Usage(format!(
                    "{}: data file {} must be a relative path inside the model's directory to be packed",
                    self.file,
                    rel.display()
                ))
            })?;
            if out.iter().any(|(n, _)| *n == name) {
                continue; // `./road.csv` and `road.csv`
            }
            let src = self.base_dir.join(&rel);
            let data = std::fs::read(&src).map_err(|e| Error::io(&src, e))?;
            out.push((name, data));
        }
        Ok(out)
    }

    fn var(&self, vr: usize) -> Result<(&Variable, VarRef)> {
        match (self.vars.get(vr), self.refs.get(vr)) {
            (Some(v), Some(r)) => Ok((v, r.clone())),
            _ => Err(Error::Usage(format!(
                "unknown value reference {vr} (the model has {} variables)",
                self.vars.len()
            ))),
        }
    }

    /// Set a parameter (before `initialize`; after it only tunable ones) or an input.
    /// Errors: an output, a fixed parameter after initialization, a non-finite value, an unknown vr.
    pub fn set_real(&mut self, vr: usize, value: f64) -> Result<()> {
        let (var, r) = self.var(vr)?;
        if !value.is_finite() {
            return Err(Error::Usage(format!(
                "{} = {value}: values must be finite",
                var.name
            )));
        }
        match r {
            VarRef::Output(_) => Err(Error::Usage(format!(
                "{} is an output and cannot be set",
                var.name
            ))),
            VarRef::Input(k) => {
                let t = self.state.t;
                let iv = &mut self.sys.inputs[k];
                *iv = InputValue {
                    value,
                    derivative: 0.0,
                    t_set: t,
                };
                if !self.initialized {
                    self.input_start[k] = value;
                }
                self.sys.invalidate();
                self.cache = None;
                self.integ.restart(&mut self.state);
                Ok(())
            }
            VarRef::Param(k) => {
                if self.initialized && !self.params[k].tunable {
                    return Err(Error::Usage(format!(
                        "{} is a fixed parameter: it cannot change after initialization",
                        var.name
                    )));
                }
                if self.param_values[k] == value {
                    return Ok(());
                }
                let mut values = self.param_values.clone();
                values[k] = value;
                self.apply_params(&values)
            }
        }
    }

    /// Rebuild the system with new parameter values, keeping the run state.
    fn apply_params(&mut self, values: &[f64]) -> Result<()> {
        let mut src = self.source.clone();
        for (p, &v) in self.params.iter().zip(values) {
            crate::model::path::set_number(&mut src, &p.path, v)
                .map_err(|e| ModelError::new(&self.file, "$.fmi.parameters", e))?;
        }
        let mut model = model_from_value(&src, &self.file)?;
        if matches!(model.initial, Initial::File { .. }) {
            // The restart time read from the state file at load.
            model.options.start_time = self.model.options.start_time;
        }
        let mut sys = System::build(&model, &self.base_dir, &self.file)?;
        // A tunable options.step or end time set through fmi2SetReal meets the same bounds as
        // the model file (else a step of 1e-300 makes the next fmi2DoStep never return).
        check_sizes(&mut sys, &model, &src, &self.file, self.channels.len())?;
        if sys.nfree() != self.sys.nfree() {
            return Err(Error::Usage(
                "a parameter changed the number of DOFs: only values may change, not the structure"
                    .into(),
            ));
        }
        sys.inputs = self.sys.inputs.clone();
        sys.keep_last_accel(!self.meters.is_empty());
        self.sys = sys;
        self.integ = model.options.integrator.build();
        self.model = model;
        self.param_values = values.to_vec();
        self.integ.restart(&mut self.state);
        self.cache = None;
        Ok(())
    }

    /// Value of any variable at the current time (outputs are computed from the current state).
    pub fn get_real(&mut self, vr: usize) -> Result<f64> {
        let (_, r) = self.var(vr)?;
        match r {
            VarRef::Param(k) => Ok(self.param_values[k]),
            VarRef::Input(k) => Ok(self.sys.inputs[k].value),
            VarRef::Output(k) => Ok(self.outputs()?[k].0),
        }
    }

    fn outputs(&mut self) -> Result<&[(f64, f64)]> {
        if self.cache.is_none() {
            self.ensure_state();
            let eps = self.fd_eps();
            let mut vals = crate::output::observe(
                &mut self.sys,
                &self.fmi_outputs,
                self.state.t,
                &self.state.q,
                &self.state.v,
                eps,
            )?;
            self.fill_meters(&self.fmi_outputs, &mut vals);
            self.cache = Some(vals);
        }
        Ok(self.cache.as_deref().unwrap_or(&[]))
    }

    /// Values of meter channels in `channels` from the meters' states (observe gave 0).
    fn fill_meters(&self, channels: &[Channel], vals: &mut [(f64, f64)]) {
        for (c, v) in channels.iter().zip(vals.iter_mut()) {
            if let crate::output::Source::Meter { meter, what } = c.source {
                if let Some(st) = self.meter_states.get(meter) {
                    *v = self.meters[meter].value(st, what);
                }
            }
        }
    }

    /// The meters' inputs (their acceleration channels) at the current state.
    fn meter_input_values(&mut self) -> Result<Vec<f64>> {
        if self.meter_inputs.is_empty() {
            return Ok(Vec::new());
        }
        self.ensure_state();
        let eps = self.fd_eps();
        Ok(crate::output::observe_values(
            &mut self.sys,
            &self.meter_inputs,
            self.state.t,
            &self.state.q,
            &self.state.v,
            eps,
        )?)
    }

    fn ensure_state(&mut self) {
        let n = self.sys.nfree();
        if self.state.q.len() != n {
            self.state.q = vec![0.0; n];
            self.state.v = vec![0.0; n];
        }
    }

    /// Derivative `order` (1 only is supported) of an input: the input is then extrapolated
    /// linearly over the next step (`canInterpolateInputs`).
    pub fn set_input_derivative(&mut self, vr: usize, order: u32, value: f64) -> Result<()> {
        let (var, r) = self.var(vr)?;
        let VarRef::Input(k) = r else {
            return Err(Error::Usage(format!("{} is not an input", var.name)));
        };
        if order != 1 {
            return Err(Error::Usage(format!(
                "input derivatives of order {order} are not supported (only 1)"
            )));
        }
        if !value.is_finite() {
            return Err(Error::Usage(format!(
                "derivative of {} = {value}: values must be finite",
                var.name
            )));
        }
        let t = self.state.t;
        let iv = &mut self.sys.inputs[k];
        // Re-anchor at the current time so that value(t) is unchanged.
        iv.value += iv.derivative * (t - iv.t_set);
        iv.t_set = t;
        iv.derivative = value;
        self.sys.invalidate();
        self.cache = None;
        Ok(())
    }

    /// Time derivative `order` (1 only) of an output at the current time.
    pub fn output_derivative(&mut self, vr: usize, order: u32) -> Result<f64> {
        let (var, r) = self.var(vr)?;
        let VarRef::Output(k) = r else {
            return Err(Error::Usage(format!("{} is not an output", var.name)));
        };
        if order != 1 {
            return Err(Error::Usage(format!(
                "output derivatives of order {order} are not supported (only 1)"
            )));
        }
        let name = var.name.clone();
        let d = self.outputs()?[k].1;
        if d.is_finite() {
            Ok(d)
        } else {
            Err(Error::Usage(format!(
                "the derivative of {name} is not available"
            )))
        }
    }

    /// Compute the initial conditions at `start_time` (after parameters are set).
    pub fn initialize(&mut self, start_time: f64) -> Result<()> {
        let n = self.sys.nfree();
        self.state = State {
            t: start_time,
            q: vec![0.0; n],
            v: vec![0.0; n],
            history: Default::default(),
        };
        self.stats = Stats::default();
        for iv in &mut self.sys.inputs {
            iv.t_set = start_time;
        }
        self.sys.invalidate_all();
        match self.model.initial.clone() {
            Initial::Zero => {}
            Initial::Values {
                displacements,
                velocities,
            } => {
                for (which, map) in [
                    ("displacements", &displacements),
                    ("velocities", &velocities),
                ] {
                    for (name, &val) in map {
                        let path = format!("$.initial.{which}.{name}");
                        let i = self.sys.dofs.resolve(name, &self.file, &path)?;
                        let j = self.sys.free_index(i).ok_or_else(|| {
                            ModelError::new(&self.file, &path, format!("\"{name}\" is constrained: give initial values of independent DOFs only"))
                        })?;
                        if which == "displacements" {
                            self.state.q[j] = val;
                        } else {
                            self.state.v[j] = val;
                        }
                    }
                }
            }
            Initial::Static => self.static_equilibrium()?,
            Initial::File { file } => {
                let saved = read_state_file(&self.base_dir, &file, &self.file)?;
                for (name, &(q, v)) in &saved.dofs {
                    let j = self.sys.dofs.lookup(name).and_then(|i| self.sys.free_index(i)).ok_or_else(|| {
                        ModelError::new(&self.file, "$.initial.file", format!("state file names \"{name}\", not an independent DOF of this model"))
                    })?;
                    self.state.q[j] = q;
                    self.state.v[j] = v;
                }
            }
        }
        let u0 = self.meter_input_values()?;
        self.meter_states = self
            .meters
            .iter()
            .zip(&u0)
            .map(|(m, &u)| m.start(start_time, u))
            .collect();
        self.initialized = true;
        self.cache = None;
        Ok(())
    }

    /// The static equilibrium at the start: dense Newton up to
    /// [`crate::limits::MAX_DENSE_DOFS`] independent DOFs, banded above.
    fn static_equilibrium(&mut self) -> Result<()> {
        let banded = self.sys.nfree() > crate::limits::MAX_DENSE_DOFS;
        self.state.q = self.static_solution(banded)?;
        Ok(())
    }

    /// The static displacements by the dense or the banded Newton iteration (both are public
    /// so that tests can hold the banded path against the dense one on a small model).
    pub fn static_solution(&mut self, banded: bool) -> Result<Vec<f64>> {
        let r = if banded {
            self.static_banded()
        } else {
            self.static_dense()
        };
        self.sys.invalidate();
        r
    }

    /// Newton on the reduced accelerations at rest: a(q, 0) = 0, central-difference Jacobian
    /// (central, so that a one-sided contact exactly at touch still shows half its stiffness).
    fn static_dense(&mut self) -> Result<Vec<f64>> {
        use crate::integrators::Dynamics;
        let n = self.sys.nfree();
        let t = self.state.t;
        let zero = vec![0.0; n];
        let mut q = vec![0.0; n];
        let mut a = vec![0.0; n];
        let mut ap = vec![0.0; n];
        let mut am = vec![0.0; n];
        // Checked at load too (`check_sizes`); here so that no path reaches the allocation.
        crate::limits::check_dense(n, STATIC_JACOBIAN, STATIC_INSTEAD)
            .map_err(IntegratorError::TooLarge)?;
        for it in 0..60 {
            self.sys.accel(t, &q, &zero, &mut a)?;
            let mut jac = nalgebra::DMatrix::<f64>::zeros(n, n);
            for j in 0..n {
                let h = 1e-7 * q[j].abs().max(1e-3);
                let keep = q[j];
                q[j] = keep + h;
                self.sys.accel(t, &q, &zero, &mut ap)?;
                q[j] = keep - h;
                self.sys.accel(t, &q, &zero, &mut am)?;
                q[j] = keep;
                for i in 0..n {
                    jac[(i, j)] = (ap[i] - am[i]) / (2.0 * h);
                }
            }
            let rhs = nalgebra::DVector::from_iterator(n, a.iter().map(|x| -x));
            let dq = jac
                .lu()
                .solve(&rhs)
                .ok_or_else(|| IntegratorError::Singular {
                    what:
                        "static equilibrium (a DOF without stiffness, e.g. a free rigid-body mode?)"
                            .into(),
                    t,
                })?;
            let mut big = 0.0f64;
            for (qi, d) in q.iter_mut().zip(dq.iter()) {
                *qi += d;
                big = big.max(d.abs() / qi.abs().max(1e-6));
            }
            if q.iter().any(|x| !x.is_finite()) {
                let i = q.iter().position(|x| !x.is_finite()).unwrap_or(0);
                return Err(IntegratorError::NonFinite {
                    t,
                    dof: self.sys.dof_name(i),
                    value: q[i],
                    step: 0.0,
                }
                .into());
            }
            if big < 1e-10 && it > 0 {
                return Ok(q);
            }
        }
        Err(IntegratorError::NewtonFailed {
            t,
            iterations: 60,
            residual: a.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
        }
        .into())
    }

    /// The Newton iteration of [`Simulation::static_dense`] with a banded Jacobian in the
    /// reverse Cuthill-McKee order of the structural pattern ([`crate::system::banded`]):
    /// `2 (2b + 1)` evaluations and `n (3b + 1)` numbers per Jacobian instead of `2n` and `n^2`.
    fn static_banded(&mut self) -> Result<Vec<f64>> {
        use crate::integrators::Dynamics;
        use crate::system::banded::BandLu;
        let n = self.sys.nfree();
        let t = self.state.t;
        let (perm, b) = static_band(&mut self.sys, t)?;
        let zero = vec![0.0; n];
        let mut q = vec![0.0; n];
        let mut a = vec![0.0; n];
        let mut ap = vec![0.0; n];
        let mut am = vec![0.0; n];
        let mut x = vec![0.0; n];
        let mut group: Vec<(usize, f64, f64)> = Vec::new();
        let stride = 2 * b + 1;
        for it in 0..60 {
            self.sys.accel(t, &q, &zero, &mut a)?;
            let mut jac = BandLu::zeros(n, b);
            // Columns `stride` apart touch disjoint rows: perturb them together.
            for c in 0..stride.min(n) {
                group.clear();
                for p in (c..n).step_by(stride) {
                    let j = perm[p];
                    group.push((p, q[j], 1e-7 * q[j].abs().max(1e-3)));
                }
                for &(p, keep, h) in &group {
                    q[perm[p]] = keep + h;
                }
                self.sys.accel(t, &q, &zero, &mut ap)?;
                for &(p, keep, h) in &group {
                    q[perm[p]] = keep - h;
                }
                self.sys.accel(t, &q, &zero, &mut am)?;
                for &(p, keep, h) in &group {
                    q[perm[p]] = keep;
                    let lo = p.saturating_sub(b);
                    let hi = (p + b).min(n - 1);
                    for (r, &i) in perm.iter().enumerate().take(hi + 1).skip(lo) {
                        jac.set(r, p, (ap[i] - am[i]) / (2.0 * h));
                    }
                }
            }
            if !jac.factor() {
                return Err(IntegratorError::Singular {
                    what:
                        "static equilibrium (a DOF without stiffness, e.g. a free rigid-body mode?)"
                            .into(),
                    t,
                }
                .into());
            }
            for (r, &i) in perm.iter().enumerate() {
                x[r] = -a[i];
            }
            jac.solve(&mut x);
            let mut big = 0.0f64;
            for (r, &i) in perm.iter().enumerate() {
                q[i] += x[r];
                big = big.max(x[r].abs() / q[i].abs().max(1e-6));
            }
            if let Some(i) = q.iter().position(|x| !x.is_finite()) {
                return Err(IntegratorError::NonFinite {
                    t,
                    dof: self.sys.dof_name(i),
                    value: q[i],
                    step: 0.0,
                }
                .into());
            }
            if big < 1e-10 && it > 0 {
                return Ok(q);
            }
        }
        Err(IntegratorError::NewtonFailed {
            t,
            iterations: 60,
            residual: a.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
        }
        .into())
    }

    pub fn is_initialized(&self) -> bool {
        self.initialized
    }
    /// Current time.
    pub fn time(&self) -> f64 {
        self.state.t
    }
    /// Current reduced state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Integrate exactly to `t` (events and the last shortened step included). On error the
    /// state is the last successful step and `time()` says when that was.
    pub fn advance_to(&mut self, t: f64) -> Result<()> {
        if !self.initialized {
            return Err(Error::Usage("advance_to before initialize".into()));
        }
        if !t.is_finite() {
            return Err(Error::Usage(format!("target time {t} is not finite")));
        }
        crate::limits::check_advance(self.state.t, t, self.model.options.step)
            .map_err(IntegratorError::TooLarge)?;
        self.cache = None;
        let ctl = StepControl {
            h: self.model.options.step,
            divergence_limit: self.model.options.divergence_limit,
        };
        if !self.meters.is_empty() {
            // The meters' input right after the communication point: the master may have
            // changed the inputs or parameters there, and the hold over the first step starts
            // from it.
            let u_now = self.meter_input_values()?;
            for (st, u) in self.meter_states.iter_mut().zip(u_now) {
                st.u = u;
            }
        }
        let events = std::mem::take(&mut self.sys.events);
        let eps = self.fd_eps();
        let (meters, inputs, states) =
            (&mut self.meters, &self.meter_inputs, &mut self.meter_states);
        let r = crate::integrators::driver::advance_observed(
            &mut self.sys,
            self.integ.as_mut(),
            &mut self.state,
            t,
            &events,
            ctl,
            &mut self.stats,
            &mut |sys, st| {
                if inputs.is_empty() {
                    return Ok(());
                }
                let u = crate::output::observe_values(sys, inputs, st.t, &st.q, &st.v, eps)?;
                for ((m, ms), u) in meters.iter_mut().zip(states.iter_mut()).zip(u) {
                    m.step(ms, st.t, u);
                }
                Ok(())
            },
        );
        self.sys.events = events;
        r.map_err(Error::from)
    }

    /// Back to the state right after loading: parameters and inputs at their start values.
    pub fn reset(&mut self) -> Result<()> {
        let start = self.param_start.clone();
        if start != self.param_values {
            self.initialized = false;
            self.apply_params(&start)?;
        }
        for (iv, &u) in self.sys.inputs.iter_mut().zip(&self.input_start) {
            *iv = InputValue {
                value: u,
                derivative: 0.0,
                t_set: 0.0,
            };
        }
        self.state = State {
            t: self.model.options.start_time,
            ..Default::default()
        };
        self.stats = Stats::default();
        self.meter_states.clear();
        self.initialized = false;
        self.cache = None;
        self.sys.invalidate_all();
        Ok(())
    }

    /// Everything needed to continue bit-identically.
    pub fn save_state(&self) -> SimState {
        SimState {
            initialized: self.initialized,
            integ: self.state.clone(),
            params: self.param_values.clone(),
            inputs: self.sys.inputs.clone(),
            stats: self.stats,
            meters: self.meter_states.clone(),
        }
    }

    /// Restore a state from `save_state` (of an instance of the same model).
    pub fn load_state(&mut self, s: &SimState) -> Result<()> {
        if s.params.len() != self.params.len() || s.inputs.len() != self.sys.inputs.len() {
            return Err(Error::Usage(
                "the state belongs to a different model".into(),
            ));
        }
        let n = self.sys.nfree();
        if s.initialized && (s.integ.q.len() != n || s.integ.v.len() != n) {
            return Err(Error::Usage(format!(
                "the state has {} DOFs, the model {n}",
                s.integ.q.len()
            )));
        }
        if s.initialized
            && (s.meters.len() != self.meters.len()
                || s.meters
                    .iter()
                    .zip(&self.meters)
                    .any(|(st, m)| st.x.len() != m.order()))
        {
            return Err(Error::Usage(
                "the state's comfort meters do not match this model's".into(),
            ));
        }
        if s.params != self.param_values {
            self.apply_params(&s.params)?;
        }
        self.sys.inputs = s.inputs.clone();
        self.state = s.integ.clone();
        self.stats = s.stats;
        self.meter_states = s.meters.clone();
        self.initialized = s.initialized;
        self.sys.invalidate_all();
        self.cache = None;
        Ok(())
    }

    /// The independent DOFs' state as a named state file (the paper's punch option).
    pub fn saved_state(&self) -> SavedState {
        let mut dofs = std::collections::BTreeMap::new();
        for (j, &i) in self.sys.free.iter().enumerate() {
            dofs.insert(
                self.sys.dofs.name(i).to_string(),
                (
                    self.state.q.get(j).copied().unwrap_or(0.0),
                    self.state.v.get(j).copied().unwrap_or(0.0),
                ),
            );
        }
        SavedState {
            time: self.state.t,
            dofs,
        }
    }

    /// Values of the model's output channels at the current state.
    pub fn sample(&mut self) -> Result<Vec<f64>> {
        self.ensure_state();
        let eps = self.fd_eps();
        let mut v = crate::output::observe(
            &mut self.sys,
            &self.channels,
            self.state.t,
            &self.state.q,
            &self.state.v,
            eps,
        )?;
        self.fill_meters(&self.channels, &mut v);
        Ok(v.into_iter().map(|x| x.0).collect())
    }

    /// Run from the start to the end time, sampling the output channels every output interval
    /// (the same `advance_to` calls an FMU master with that communication step makes).
    pub fn run(&mut self, mut progress: impl FnMut(f64)) -> Result<crate::output::csv::Recording> {
        let o = self.model.options.clone();
        self.initialize(o.start_time)?;
        let dt = self.output_interval();
        let mut rec = crate::output::csv::Recording {
            names: self.channels.iter().map(|c| c.name.clone()).collect(),
            ..Default::default()
        };
        rec.time.push(self.state.t);
        rec.values.push(self.sample()?);
        // The communication points of an FMI master (fmpy's arithmetic): t_k = start + k dt, each
        // step h = t_k - t_(k-1) from the previous point, so that a run through an FMU lands on
        // bit-identical states.
        let n = ((o.end_time - o.start_time) / dt - 1e-9).ceil().max(0.0) as u64;
        let mut t = o.start_time;
        for k in 1..=n {
            let mut next = o.start_time + k as f64 * dt;
            if next > o.end_time || k == n {
                next = o.end_time;
            }
            let h = next - t;
            self.advance_to(t + h)?;
            t = next;
            rec.time.push(t);
            rec.values.push(self.sample()?);
            progress(t);
        }
        Ok(rec)
    }
}

/// The band ordering of the static Jacobian (`perm[new] = old`, half bandwidth), refused past
/// [`crate::limits::check_band`]'s limits.
fn static_band(
    sys: &mut System,
    t: f64,
) -> std::result::Result<(Vec<usize>, usize), IntegratorError> {
    let n = sys.nfree();
    let max_entries = crate::limits::max_pattern_entries(n);
    let pattern = sys.jacobian_pattern(t, max_entries);
    sys.invalidate_all();
    let adj = pattern?.ok_or_else(|| {
        IntegratorError::TooLarge(crate::limits::LimitError::Pattern {
            what: STATIC_JACOBIAN.into(),
            n,
            max_entries,
            instead: STATIC_INSTEAD.into(),
        })
    })?;
    let perm = crate::system::banded::rcm(&adj);
    let b = crate::system::banded::bandwidth(&adj, &perm);
    crate::limits::check_band(n, b, STATIC_JACOBIAN, STATIC_INSTEAD)
        .map_err(IntegratorError::TooLarge)?;
    Ok((perm, b))
}

const STATIC_JACOBIAN: &str = "the Jacobian of the static equilibrium solve";
const STATIC_INSTEAD: &str = "use \"initial\": \"zero\" (or \"values\", or a state file from a settling run written by simulate --save-state)";

/// Refuse at load what the run could not hold or finish (see [`crate::limits`]): dense matrices
/// past the limit, and more steps, samples or output bytes than the limits allow. `source` is
/// the model's JSON before the trains are expanded (to tell where the end time came from).
fn check_sizes(
    sys: &mut System,
    model: &Model,
    source: &Value,
    file: &str,
    channels: usize,
) -> std::result::Result<(), ModelError> {
    use crate::limits::{check_dense, check_run, fmt_num, SpanSource};
    let n = sys.nfree();
    if matches!(model.initial, Initial::Static) && n > crate::limits::MAX_DENSE_DOFS {
        // Past the dense limit the static solve is banded: refuse now if the band is too wide.
        static_band(sys, model.options.start_time)
            .map_err(|e| ModelError::new(file, "$.initial", e.to_string()))?;
    }
    let integ = model.options.integrator.build();
    if !integ.is_explicit() {
        check_dense(
            n,
            &format!("the {} iteration matrix", integ.name()),
            "use an explicit method (rk4, or dormand_prince for an adaptive step)",
        )
        .map_err(|e| ModelError::new(file, "$.options.integrator", e))?;
    }
    sys.check_mass_size(model.options.start_time)
        .map_err(|e| ModelError::new(file, "$.elements", e.to_string()))?;
    let o = &model.options;
    let mut span_src = SpanSource::default();
    let own_end = source.pointer("/options/end_time").and_then(Value::as_f64);
    if own_end != Some(o.end_time) {
        let clearing: Vec<usize> = source
            .get("trains")
            .and_then(Value::as_array)
            .map(|ts| {
                (0..ts.len())
                    .filter(|&k| ts[k].get("until_clear").is_some())
                    .collect()
            })
            .unwrap_or_default();
        if let [k, ..] = clearing[..] {
            span_src = SpanSource {
                path: if clearing.len() == 1 {
                    format!("$.trains[{k}].until_clear")
                } else {
                    "$.trains".into()
                },
                note: format!(
                    " (the end time until the train clears the guideway at options.speed = {})",
                    fmt_num(o.speed)
                ),
            };
        }
    }
    check_run(
        file,
        o.start_time,
        o.end_time,
        o.step,
        model.outputs.interval,
        channels,
        &span_src,
    )?;
    Ok(())
}

/// Reads the state file `name` (relative to `base_dir`) that `$.initial.file` of `model_file`
/// names.
fn read_state_file(
    base_dir: &Path,
    name: &str,
    model_file: &str,
) -> std::result::Result<SavedState, ModelError> {
    let path = base_dir.join(name);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        ModelError::new(
            model_file,
            "$.initial.file",
            format!("cannot read state file \"{}\": {e}", path.display()),
        )
    })?;
    serde_json::from_str(&text).map_err(|e| {
        ModelError::new(
            model_file,
            "$.initial.file",
            format!("\"{}\" is not a state file: {e}", path.display()),
        )
    })
}

/// A state file: the independent DOFs by name, (displacement, velocity).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SavedState {
    pub time: f64,
    pub dofs: std::collections::BTreeMap<String, (f64, f64)>,
}

/// The comfort meters of `outputs.comfort`.
struct Meters {
    meters: Vec<Meter>,
    /// Each meter's input channel.
    inputs: Vec<Channel>,
    /// The channels they add (`<name>.weighted`, ...).
    channels: Vec<Channel>,
}

fn build_meters(
    sys: &System,
    model: &Model,
    file: &str,
) -> std::result::Result<Meters, ModelError> {
    use crate::metrics::weighting::Weighting;
    let (mut meters, mut inputs, mut channels) = (Vec::new(), Vec::new(), Vec::new());
    if model.outputs.comfort.is_empty() {
        return Ok(Meters {
            meters,
            inputs,
            channels,
        });
    }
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
        let src = crate::output::select(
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
        let weighting = match spec.weighting {
            Some(w) => w,
            None if rotational => Weighting::We,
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
                })?,
        };
        let meter = meters.len();
        for what in MeterOutput::ALL {
            let name = format!("{}.{}", spec.name, what.suffix());
            // A clash with another channel is refused by `output::check_unique`, naming both.
            let quantity = match (what, rotational) {
                (MeterOutput::Vdv, false) => Quantity::VibrationDose,
                (MeterOutput::Vdv, true) => Quantity::AngularVibrationDose,
                _ => src.quantity,
            };
            channels.push(Channel {
                name,
                quantity,
                description: what.describe(weighting, spec.tau, &spec.channel),
                source: crate::output::Source::Meter { meter, what },
            });
        }
        meters.push(Meter::new(weighting, spec.tau));
        inputs.push(src);
    }
    Ok(Meters {
        meters,
        inputs,
        channels,
    })
}

/// The quantity of a model value, from the last key of its path.
fn quantity_of_path(path: &str) -> crate::units::Quantity {
    use crate::units::Quantity::*;
    let key = path
        .rsplit('.')
        .next()
        .unwrap_or("")
        .split('[')
        .next()
        .unwrap_or("");
    match key {
        "speed" => Velocity,
        "mass" => Mass,
        "inertia" | "polar_inertia" => Inertia,
        "k" => Stiffness,
        "c" => Damping,
        "length" | "x0" | "start" | "gap" | "amplitude" | "height" => Length,
        "EI" => BendingStiffness,
        "mass_per_length" => MassPerLength,
        "spin" | "omega" => AngularVelocity,
        "cornering_stiffness" | "value" | "preload" => Force,
        "step" | "end_time" | "start_time" | "time" => Time,
        _ => Dimensionless,
    }
}

#[cfg(test)]
mod hook_tests;
