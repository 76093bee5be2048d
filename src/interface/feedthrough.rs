//! Which FMU outputs depend directly on which inputs (modelDescription's `<Outputs>`
//! dependencies): found by probing, since an element does not declare it.

use super::VarTable;
use crate::error::IntegratorError;
use crate::output::recorder::{Recorder, Set};
use crate::system::System;

/// Perturb each input at a generic state and record in `table` which of the recorder's FMU
/// outputs move at the same instant (structural zeros stay zero whatever the state). `t` is the
/// probing time and `eps` the outputs' finite-difference step.
pub fn find_feedthrough(
    sys: &mut System,
    recorder: &Recorder,
    table: &mut VarTable,
    t: f64,
    eps: f64,
) -> Result<(), IntegratorError> {
    let n_in = table.n_inputs();
    if n_in == 0 || recorder.channels(Set::Fmi).is_empty() {
        return Ok(());
    }
    let n = sys.nfree();
    // A deterministic, generic state: no accidental symmetry zeros.
    let q: Vec<f64> = (0..n)
        .map(|i| 1e-3 * (((i * 7919 + 13) % 101) as f64 / 101.0 - 0.37))
        .collect();
    let v: Vec<f64> = (0..n)
        .map(|i| 1e-3 * (((i * 104_729 + 7) % 97) as f64 / 97.0 - 0.61))
        .collect();
    let base = recorder.sample(sys, Set::Fmi, t, &q, &v, eps)?;
    for k in 0..n_in {
        let saved = sys.inputs_mut()[k];
        sys.inputs_mut()[k].value = 0.37 + saved.value;
        sys.inputs_mut()[k].derivative = 0.0;
        sys.inputs_mut()[k].t_set = t;
        sys.invalidate();
        let pert = recorder.sample(sys, Set::Fmi, t, &q, &v, eps)?;
        sys.inputs_mut()[k] = saved;
        sys.invalidate();
        for (o, (b, p)) in base.iter().zip(&pert).enumerate() {
            let scale = b.0.abs().max(p.0.abs()).max(1e-300);
            if (b.0 - p.0).abs() > 1e-12 * scale {
                table.add_dependency(o, k);
            }
        }
    }
    Ok(())
}
