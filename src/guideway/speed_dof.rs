//! `options.speed_dof`: the frame's speed from `m dv/dt = F(t, v) - R(v)`, integrated at load.
//!
//! The equation holds the train's longitudinal motion only: it does not see the perturbation
//! DOFs (their longitudinal forces are small against the train's inertia, the usual assumption
//! of vehicle-dynamics codes), so it is solved once, ahead of the run, onto nodes that the
//! [`super::Motion`] then treats exactly like a `speed_table`'s points. Every contact, roughness
//! function, train and track position follows it.

use crate::error::ModelError;
use crate::limits::fmt_num;
use crate::model::table::Table;
use crate::model::track::{ForceAgainst, SpeedDof};
use crate::model::Options;

/// Most nodes of an integrated speed (three f64 each in the motion: 96 MB).
pub const MAX_NODES: f64 = 4e6;
/// RK4 substeps per node interval: the speed at the nodes is then exact to rounding for any
/// smooth force the nodes resolve (the error is (Δ/16)⁴ times the fifth derivative).
const SUBSTEPS: usize = 16;

const PATH: &str = "$.options.speed_dof";

/// The checked equation.
struct Law<'a> {
    m: f64,
    force: f64,
    table: Option<(ForceAgainst, &'a Table)>,
    davis: [f64; 3],
}

impl Law<'_> {
    /// Tractive/braking force at (t, v); a table is constant beyond its ends.
    fn force(&self, t: f64, v: f64) -> f64 {
        self.force
            + self.table.map_or(0.0, |(against, tab)| {
                let bp = tab.breakpoints();
                let x = if against == ForceAgainst::Time { t } else { v };
                tab.eval(x.clamp(bp[0], bp[bp.len() - 1])).0
            })
    }
    /// dv/dt. The resistance opposes the motion; at rest it holds the frame (as static
    /// friction) until the force exceeds its constant term.
    fn accel(&self, t: f64, v: f64) -> f64 {
        let f = self.force(t, v);
        let [a, b, c] = self.davis;
        if v > 0.0 {
            (f - (a + b * v + c * v * v)) / self.m
        } else {
            (f - a).max(0.0) / self.m
        }
    }
    /// One RK4 step of `h` from (t, v), the speed kept >= 0.
    fn rk4(&self, t: f64, v: f64, h: f64) -> f64 {
        let k1 = self.accel(t, v);
        let k2 = self.accel(t + 0.5 * h, (v + 0.5 * h * k1).max(0.0));
        let k3 = self.accel(t + 0.5 * h, (v + 0.5 * h * k2).max(0.0));
        let k4 = self.accel(t + h, (v + h * k3).max(0.0));
        (v + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)).max(0.0)
    }
}

/// The nodes (t, v) from `options.start_time` to `options.end_time`: every `step`, plus the
/// breakpoints of a force table against time (kinks of the force land on nodes).
pub fn integrate(
    dof: &SpeedDof,
    o: &Options,
    file: &str,
) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
    use crate::model::check::{finite, non_negative, positive};
    let v0 = non_negative(file, &format!("{PATH}.v0"), dof.v0)?;
    let m = positive(file, &format!("{PATH}.mass"), dof.mass)?;
    let force = finite(file, &format!("{PATH}.force"), dof.force)?;
    for (k, &d) in dof.davis.iter().enumerate() {
        non_negative(file, &format!("{PATH}.davis[{k}]"), d)?;
    }
    let step = positive(file, &format!("{PATH}.step"), dof.step)?;
    let table = match &dof.force_table {
        Some(ft) => Some((
            ft.against,
            Table::new(&ft.points, file, &format!("{PATH}.force_table.points"))?,
        )),
        None => None,
    };
    let (t0, t1) = (o.start_time, o.end_time);
    let nodes = ((t1 - t0) / step).ceil() + 1.0;
    // NaN (a non-finite span) is refused with the rest.
    if nodes.is_nan() || nodes > MAX_NODES {
        return Err(ModelError::new(
            file,
            format!("{PATH}.step"),
            format!(
                "{} nodes of the integrated speed from t = {} to {} s at a step of {} s; the limit is {}: use a larger step",
                fmt_num(nodes),
                fmt_num(t0),
                fmt_num(t1),
                fmt_num(step),
                fmt_num(MAX_NODES)
            ),
        ));
    }
    let law = Law {
        m,
        force,
        table: table.as_ref().map(|(a, t)| (*a, t)),
        davis: dof.davis,
    };
    let mut ts: Vec<f64> = (0..nodes as usize)
        .map(|k| t0 + k as f64 * step)
        .filter(|&t| t < t1)
        .collect();
    ts.push(t1);
    if let Some((ForceAgainst::Time, tab)) = &table {
        ts.extend(tab.breakpoints().iter().filter(|&&b| b > t0 && b < t1));
        ts.sort_by(f64::total_cmp);
        // Nodes closer than a rounding error would give a zero-length piece.
        ts.dedup_by(|b, a| *b - *a <= 1e-12 * (1.0 + a.abs()));
    }
    let mut vs = Vec::with_capacity(ts.len());
    let mut v = v0;
    vs.push(v);
    for w in ts.windows(2) {
        let h = (w[1] - w[0]) / SUBSTEPS as f64;
        for j in 0..SUBSTEPS {
            v = law.rk4(w[0] + j as f64 * h, v, h);
        }
        vs.push(v);
    }
    Ok((ts, vs))
}
