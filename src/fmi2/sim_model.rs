//! [`FmuModel`] for the real engine, [`Simulation`]: a thin forwarding adapter.

use super::FmuModel;
use crate::error::Error;
use crate::interface::{package_guid, Experiment, Variable, MODEL_FILE};
use crate::sim::{SimState, Simulation};
use std::path::Path;

impl FmuModel for Simulation {
    type State = SimState;

    fn load(resources: &Path) -> crate::Result<(Self, String)> {
        let path = resources.join(MODEL_FILE);
        // One read: the GUID and the model come from the same bytes.
        let bytes = std::fs::read(&path).map_err(|e| Error::io(&path, e))?;
        let text = String::from_utf8(bytes).map_err(|e| Error::io(&path, e))?;
        let sim = Simulation::from_json_str(&text, resources, &path.display().to_string())?;
        // The GUID covers the data files too: a replaced resources/road.csv is refused.
        let guid = package_guid(text.as_bytes(), &sim.packed_resources()?);
        Ok((sim, guid))
    }
    fn variables(&self) -> &[Variable] {
        Simulation::variables(self)
    }
    fn experiment(&self) -> Experiment {
        Simulation::experiment(self)
    }
    fn set_real(&mut self, vr: usize, value: f64) -> crate::Result<()> {
        Simulation::set_real(self, vr, value)
    }
    fn get_real(&mut self, vr: usize) -> crate::Result<f64> {
        Simulation::get_real(self, vr)
    }
    fn set_input_derivative(&mut self, vr: usize, order: u32, value: f64) -> crate::Result<()> {
        Simulation::set_input_derivative(self, vr, order, value)
    }
    fn output_derivative(&mut self, vr: usize, order: u32) -> crate::Result<f64> {
        Simulation::output_derivative(self, vr, order)
    }
    fn initialize(&mut self, start_time: f64) -> crate::Result<()> {
        Simulation::initialize(self, start_time)
    }
    fn time(&self) -> f64 {
        Simulation::time(self)
    }
    fn advance_to(&mut self, t: f64) -> crate::Result<()> {
        Simulation::advance_to(self, t)
    }
    fn reset(&mut self) -> crate::Result<()> {
        Simulation::reset(self)
    }
    fn save_state(&self) -> SimState {
        Simulation::save_state(self)
    }
    fn load_state(&mut self, s: &SimState) -> crate::Result<()> {
        Simulation::load_state(self, s)
    }
}
