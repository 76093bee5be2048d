//! A damped oscillator behind [`FmuModel`], for testing the FMI layer without the engine:
//! `x'' = u(t) - c x' - k x` (unit mass), `x(0) = x0`, `x'(0) = 0`, classical RK4 with a fixed
//! internal step whose last step is shortened to land on the target.

use super::FmuModel;
use crate::error::{Error, IntegratorError};
use crate::interface::{Causality, Experiment, Variability, Variable};
use crate::system::InputValue;
use crate::units::Quantity;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const VR_K: usize = 0;
pub const VR_C: usize = 1;
pub const VR_X0: usize = 2;
pub const VR_U: usize = 3;
pub const VR_X: usize = 4;
pub const VR_V: usize = 5;
pub const VR_A: usize = 6;

/// Internal step of the mock's RK4 (s).
pub const H_INT: f64 = 1e-3;

/// The mock's refusals (the engine's own come from its variable table).
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MockError {
    #[error("vr {vr} not settable")]
    NotSettable { vr: usize },
    #[error("unknown vr {vr}")]
    UnknownVr { vr: usize },
    #[error("bad input derivative (vr {vr}, order {order})")]
    InputDerivative { vr: usize, order: u32 },
    #[error("no derivative (vr {vr})")]
    NoDerivative { vr: usize },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MockState {
    t: f64,
    x: f64,
    v: f64,
    params: [f64; 3],
    u: InputValue,
    initialized: bool,
}

pub struct Mock {
    vars: Vec<Variable>,
    s: MockState,
}

fn var(
    name: &str,
    q: Quantity,
    causality: Causality,
    variability: Variability,
    start: f64,
    deps: Vec<usize>,
) -> Variable {
    Variable {
        name: name.into(),
        description: format!("mock {name}"),
        quantity: q,
        causality,
        variability,
        start,
        depends_on: deps,
    }
}

impl Mock {
    pub fn new() -> Mock {
        use Causality::*;
        use Variability::*;
        let vars = vec![
            var(
                "spring.k",
                Quantity::Stiffness,
                Parameter,
                Fixed,
                4.0,
                vec![],
            ),
            var(
                "damper.c",
                Quantity::Damping,
                Parameter,
                Tunable,
                0.4,
                vec![],
            ),
            var("body.x0", Quantity::Length, Parameter, Fixed, 1.0, vec![]),
            var("force", Quantity::Force, Input, Continuous, 0.0, vec![]),
            var("body.x", Quantity::Length, Output, Continuous, 0.0, vec![]),
            var(
                "body.v",
                Quantity::Velocity,
                Output,
                Continuous,
                0.0,
                vec![],
            ),
            var(
                "body.a",
                Quantity::Acceleration,
                Output,
                Continuous,
                0.0,
                vec![VR_U],
            ),
        ];
        let s = Mock::fresh(&vars);
        Mock { vars, s }
    }

    fn fresh(vars: &[Variable]) -> MockState {
        MockState {
            t: 0.0,
            x: 0.0,
            v: 0.0,
            params: [vars[VR_K].start, vars[VR_C].start, vars[VR_X0].start],
            u: InputValue {
                value: vars[VR_U].start,
                derivative: 0.0,
                t_set: 0.0,
            },
            initialized: false,
        }
    }

    fn u_at(&self, t: f64) -> f64 {
        self.s.u.value + self.s.u.derivative * (t - self.s.u.t_set)
    }

    fn accel(&self, t: f64, x: f64, v: f64) -> f64 {
        let [k, c, _] = self.s.params;
        self.u_at(t) - c * v - k * x
    }

    fn rk4(&mut self, h: f64) {
        let (t, x, v) = (self.s.t, self.s.x, self.s.v);
        let a1 = self.accel(t, x, v);
        let (x2, v2) = (x + 0.5 * h * v, v + 0.5 * h * a1);
        let a2 = self.accel(t + 0.5 * h, x2, v2);
        let (x3, v3) = (x + 0.5 * h * v2, v + 0.5 * h * a2);
        let a3 = self.accel(t + 0.5 * h, x3, v3);
        let (x4, v4) = (x + h * v3, v + h * a3);
        let a4 = self.accel(t + h, x4, v4);
        self.s.x = x + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
        self.s.v = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        self.s.t = t + h;
    }
}

impl FmuModel for Mock {
    type State = MockState;

    fn load(resources: &Path) -> crate::Result<(Self, String)> {
        let path = resources.join("model.json");
        let bytes = std::fs::read(&path).map_err(|e| Error::io(&path, e))?;
        Ok((Mock::new(), crate::interface::model_guid(&bytes)))
    }
    fn variables(&self) -> &[Variable] {
        &self.vars
    }
    fn experiment(&self) -> Experiment {
        Experiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.01,
            tolerance: None,
        }
    }
    fn set_real(&mut self, vr: usize, value: f64) -> crate::Result<()> {
        match vr {
            VR_K | VR_C | VR_X0 => self.s.params[vr] = value,
            VR_U => {
                self.s.u = InputValue {
                    value,
                    derivative: 0.0,
                    t_set: self.s.t,
                }
            }
            _ => return Err(MockError::NotSettable { vr }.into()),
        }
        Ok(())
    }
    fn get_real(&mut self, vr: usize) -> crate::Result<f64> {
        Ok(match vr {
            VR_K | VR_C | VR_X0 => self.s.params[vr],
            VR_U => self.u_at(self.s.t),
            VR_X => self.s.x,
            VR_V => self.s.v,
            VR_A => self.accel(self.s.t, self.s.x, self.s.v),
            _ => return Err(MockError::UnknownVr { vr }.into()),
        })
    }
    fn set_input_derivative(&mut self, vr: usize, order: u32, value: f64) -> crate::Result<()> {
        if vr != VR_U || order != 1 {
            return Err(MockError::InputDerivative { vr, order }.into());
        }
        self.s.u = InputValue {
            value: self.u_at(self.s.t),
            derivative: value,
            t_set: self.s.t,
        };
        Ok(())
    }
    fn output_derivative(&mut self, vr: usize, _order: u32) -> crate::Result<f64> {
        match vr {
            VR_X => Ok(self.s.v),
            VR_V => Ok(self.accel(self.s.t, self.s.x, self.s.v)),
            _ => Err(MockError::NoDerivative { vr }.into()),
        }
    }
    fn initialize(&mut self, start_time: f64) -> crate::Result<()> {
        self.s.t = start_time;
        self.s.u.t_set = start_time;
        self.s.x = self.s.params[VR_X0];
        self.s.v = 0.0;
        self.s.initialized = true;
        Ok(())
    }
    fn time(&self) -> f64 {
        self.s.t
    }
    fn advance_to(&mut self, t: f64) -> crate::Result<()> {
        while self.s.t < t {
            // Shorten the last internal step to land exactly (and avoid a sliver step).
            let h = if t - self.s.t < 1.5 * H_INT {
                t - self.s.t
            } else {
                H_INT
            };
            let saved = (self.s.t, self.s.x, self.s.v);
            self.rk4(h);
            if !(self.s.x.is_finite() && self.s.v.is_finite()) {
                (self.s.t, self.s.x, self.s.v) = saved;
                let e = IntegratorError::NonFinite {
                    t: self.s.t,
                    dof: "body.x".into(),
                    value: f64::NAN,
                    step: h,
                };
                return Err(e.into());
            }
            if self.s.x.abs() > 1e6 {
                let value = self.s.x;
                (self.s.t, self.s.x, self.s.v) = saved;
                let e = IntegratorError::Diverged {
                    t: self.s.t,
                    dof: "body.x".into(),
                    value,
                    step: h,
                };
                return Err(e.into());
            }
            if h < H_INT {
                self.s.t = t;
            }
        }
        Ok(())
    }
    fn reset(&mut self) -> crate::Result<()> {
        self.s = Mock::fresh(&self.vars);
        Ok(())
    }
    fn save_state(&self) -> MockState {
        self.s.clone()
    }
    fn load_state(&mut self, s: &MockState) -> crate::Result<()> {
        self.s = s.clone();
        Ok(())
    }
    // ME: x'' = u - c x' - k x; one event indicator, x itself; a time event at t = 1 (no
    // discontinuity: it only exercises the event iteration).
    fn me_dofs(&self) -> Vec<(String, Quantity)> {
        vec![("body.x".into(), Quantity::Length)]
    }
    fn me_n_event_indicators(&self) -> usize {
        1
    }
    fn me_enter(&mut self) {}
    fn me_set_time(&mut self, t: f64) {
        self.s.t = t;
    }
    fn me_set_states(&mut self, x: &[f64]) {
        self.s.x = x[0];
        self.s.v = x[1];
    }
    fn me_states(&self, x: &mut [f64]) -> crate::Result<()> {
        x[0] = self.s.x;
        x[1] = self.s.v;
        Ok(())
    }
    fn me_derivatives(&mut self, dx: &mut [f64]) -> crate::Result<()> {
        dx[0] = self.s.v;
        dx[1] = self.accel(self.s.t, self.s.x, self.s.v);
        Ok(())
    }
    fn me_event_indicators(&mut self, z: &mut [f64]) -> crate::Result<()> {
        z[0] = self.s.x;
        Ok(())
    }
    fn me_state_value(&mut self, k: usize) -> crate::Result<f64> {
        Ok(match k {
            0 => self.s.x,
            1 => self.s.v,
            _ => self.accel(self.s.t, self.s.x, self.s.v),
        })
    }
    fn me_next_event(&self, t: f64) -> Option<f64> {
        (t < 1.0 - 1e-12).then_some(1.0)
    }
    fn me_approach(&mut self, _event: Option<f64>) {}
}
