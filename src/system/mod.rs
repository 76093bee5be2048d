//! The assembled system: DOF map, elements, constraints and forcing. It knows nothing of files
//! beyond what the builder reads, and nothing of FMI.
//!
//! Constraints `Y = C(t) Yc + Y0(t)` (paper eq. 11) are stored as an expansion of every full DOF
//! into primitives with constant weights: an independent DOF, a contact point riding on a
//! guideway line (a time-varying row over the modes of the span it is on), a prescribed function
//! or an input. With `Y' = C Yc' + C' Yc + Y0'` and `Y'' = C Yc'' + Ybar''`, where
//! `Ybar'' = 2 C' Yc' + C'' Yc + Y0''`, the reduced equations (the corrected eqs. 12-13) are
//!
//! ```text
//!   C^T M C Yc'' = C^T ( F(t) + G(t, Y, Y') - D Y' - K Y - M Ybar'' )
//! ```
//!
//! with every force evaluated element by element at the full (Y, Y'); this is the same as the
//! matrix form `C^T M C Yc'' + (2 C^T M C' + C^T D C) Yc' + (C^T M C'' + C^T D C' + C^T K C) Yc
//! = C^T (F + G) - C^T M Y0'' - C^T D Y0' - C^T K Y0` and costs one pass over the elements.

pub mod banded;
pub mod build;
pub mod inputs;
pub mod mass;
pub mod stability;
pub mod statics;

pub use crate::dofs::DofMap;
pub use inputs::InputValue;

use crate::elements::connector::Lin;
use crate::elements::{Element, EvalCtx};
use crate::error::IntegratorError;
use crate::guideway::profile::{Arg, Profile};
use crate::guideway::{mode_shapes, Line, Motion};
use crate::integrators::Dynamics;
use crate::model::table::Table;
use crate::model::TimeFunction;
use crate::units::UnitSystem;
use mass::{MassSolver, Row};

/// Full (Y, Y', Y'').
pub type FullState = (Vec<f64>, Vec<f64>, Vec<f64>);

/// A primitive of a DOF's expansion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Prim {
    /// Independent DOF `Yc[j]`.
    Free(usize),
    /// Contact point `c` on a guideway line.
    Contact(usize),
    /// Prescribed function `k`.
    Func(usize),
    /// Input `k` (a prescribed displacement set from outside).
    Input(usize),
    /// The constant 1 (offsets of linear constraints).
    One,
}

/// A contact point: follows a line's deflection and roughness at x(t) = x0 + v t.
#[derive(Debug, Clone)]
pub struct Contact {
    pub name: String,
    pub line: usize,
    pub x0: f64,
    pub roughness: Vec<usize>,
}

/// A prescribed function read at time t, or at x(t) = x0 + v t.
#[derive(Debug, Clone)]
pub struct Func {
    pub profile: usize,
    pub x0: f64,
    pub scale: f64,
}

/// A time history: the model's formula as written, or its table read and checked once.
#[derive(Debug, Clone)]
pub enum TimeFn {
    Formula(TimeFunction),
    Table(Table),
}

impl TimeFn {
    /// The history of `f` (at `path` in `file`; a table's file relative to `base_dir`).
    pub fn new(
        f: &TimeFunction,
        base_dir: &std::path::Path,
        file: &str,
        path: &str,
    ) -> Result<TimeFn, crate::error::ModelError> {
        Ok(match f.read_table(base_dir, file, path)? {
            Some(table) => TimeFn::Table(table),
            None => TimeFn::Formula(f.clone()),
        })
    }
    pub fn eval(&self, t: f64) -> f64 {
        match self {
            // `new` holds only formulas here.
            TimeFn::Formula(f) => f.formula(t).unwrap_or(f64::NAN),
            TimeFn::Table(tab) => tab.eval(t).0,
        }
    }
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            TimeFn::Formula(f) => f.formula_breakpoints(),
            TimeFn::Table(tab) => tab.breakpoints().to_vec(),
        }
    }
}

/// An external force: a time history acting through a point functional.
#[derive(Debug, Clone)]
pub struct ExtForce {
    pub lin: Lin,
    pub history: TimeFn,
}

/// An input force: input value times a functional.
#[derive(Debug, Clone)]
pub struct InputForce {
    pub input: usize,
    pub lin: Lin,
}

/// A fixed point on a line, observed.
#[derive(Debug, Clone)]
pub struct ProbeDef {
    pub name: String,
    pub line: usize,
    pub x: f64,
}

/// Per-contact values at the current time.
#[derive(Debug, Clone, Default)]
struct ContactFrame {
    span: Option<usize>,
    phi: Vec<f64>,
    /// d/dt of phi along the motion: v * phi'(x).
    dphi: Vec<f64>,
    /// d2/dt2 of phi: v^2 phi''(x).
    ddphi: Vec<f64>,
    /// Roughness value and its first two time derivatives.
    r: [f64; 3],
}

/// Scratch space of one evaluation (kept to avoid allocation in the time loop).
#[derive(Debug, Clone, Default)]
struct Scratch {
    t: f64,
    frame_valid: bool,
    contacts: Vec<ContactFrame>,
    funcs: Vec<[f64; 3]>,
    inputs: Vec<[f64; 2]>,
    y: Vec<f64>,
    yd: Vec<f64>,
    ybar: Vec<f64>,
    f: Vec<f64>,
    rows: Vec<(Row, Row, bool)>,
    config: Vec<Option<usize>>,
    solver: Option<MassSolver>,
    /// C a, M C a and C^T M C a of the implicit methods' residual.
    ca: Vec<f64>,
    ma: Vec<f64>,
    cma: Vec<f64>,
    /// The last accelerations and what they were computed from (bitwise), valid with the
    /// frame: an explicit step's first stage at the state where an observer (a comfort meter)
    /// just evaluated them, or an observer after an FSAL method, gets them without a solve.
    /// Kept only when asked for ([`System::keep_last_accel`]): without an observer it would be
    /// a copy on every evaluation for nothing.
    memo: Option<AccelMemo>,
    keep_memo: bool,
}

#[derive(Debug, Clone, Default)]
struct AccelMemo {
    t: u64,
    q: Vec<u64>,
    v: Vec<u64>,
    a: Vec<f64>,
}

impl AccelMemo {
    fn matches(&self, t: f64, q: &[f64], v: &[f64]) -> bool {
        let same = |bits: &[u64], x: &[f64]| {
            bits.len() == x.len() && bits.iter().zip(x).all(|(b, x)| *b == x.to_bits())
        };
        self.t == t.to_bits() && same(&self.q, q) && same(&self.v, v)
    }
    fn store(&mut self, t: f64, q: &[f64], v: &[f64], a: &[f64]) {
        self.t = t.to_bits();
        self.q.clear();
        self.q.extend(q.iter().map(|x| x.to_bits()));
        self.v.clear();
        self.v.extend(v.iter().map(|x| x.to_bits()));
        self.a.clear();
        self.a.extend_from_slice(a);
    }
}

/// The assembled system.
#[derive(Debug)]
pub struct System {
    pub units: UnitSystem,
    pub dofs: DofMap,
    pub elements: Vec<Box<dyn Element>>,
    /// Yc index -> full DOF.
    pub free: Vec<usize>,
    /// Expansion of full DOF i: `exp[exp_start[i]..exp_start[i+1]]`.
    pub exp_start: Vec<usize>,
    pub exp: Vec<(Prim, f64)>,
    pub contacts: Vec<Contact>,
    pub lines: Vec<Line>,
    pub profiles: Vec<Profile>,
    pub funcs: Vec<Func>,
    pub forces: Vec<ExtForce>,
    pub input_forces: Vec<InputForce>,
    /// Mass terms `(i, j, m_ij)` over full DOFs, from every element.
    pub mass_terms: Vec<(usize, usize, f64)>,
    /// Mass terms whose rows vary with time (a mass riding on a contact point).
    pub varying_terms: Vec<usize>,
    pub motion: Motion,
    pub gravity: f64,
    pub events: Vec<f64>,
    pub probes: Vec<ProbeDef>,
    /// Current input values (set by the simulation).
    pub inputs: Vec<InputValue>,
    /// Unit tests only (absent from the built library): drop the C' and C'' terms, to show that
    /// they matter (src/sim/hook_tests.rs).
    #[cfg(test)]
    pub(crate) drop_moving_terms: bool,
    /// Things the user should know that do not stop the run.
    pub warnings: Vec<String>,
    scratch: Scratch,
}

impl System {
    /// Number of independent DOFs.
    pub fn nfree(&self) -> usize {
        self.free.len()
    }

    fn terms(&self, i: usize) -> &[(Prim, f64)] {
        &self.exp[self.exp_start[i]..self.exp_start[i + 1]]
    }

    /// Evaluate C(t), C', C'' and Y0 pieces at time t (cached per time).
    fn frame(&mut self, t: f64) -> Result<(), IntegratorError> {
        if self.scratch.frame_valid && self.scratch.t == t {
            return Ok(());
        }
        let v = self.motion.speed(t);
        let s = &mut self.scratch;
        let inputs = &self.inputs;
        let input = |k: usize| -> (f64, f64) {
            match inputs.get(k) {
                Some(iv) => (iv.value + iv.derivative * (t - iv.t_set), iv.derivative),
                None => (0.0, 0.0),
            }
        };
        s.inputs.clear();
        for k in 0..inputs.len() {
            let (u, du) = input(k);
            s.inputs.push([u, du]);
        }
        let eval_profile = |p: &Profile, x0: f64| -> [f64; 3] {
            match p.arg() {
                Arg::Time => p.eval(t, input),
                Arg::Position => {
                    let [g, g1, g2] = p.eval(self.motion.position(x0, t), input);
                    [g, v * g1, v * v * g2]
                }
            }
        };
        s.funcs.clear();
        for f in &self.funcs {
            let [a, b, c] = eval_profile(&self.profiles[f.profile], f.x0);
            s.funcs.push([f.scale * a, f.scale * b, f.scale * c]);
        }
        let mut changed = false;
        s.contacts
            .resize(self.contacts.len(), ContactFrame::default());
        for (c, cf) in self.contacts.iter().zip(s.contacts.iter_mut()) {
            let line = &self.lines[c.line];
            let x = self.motion.position(c.x0, t);
            let loc = line.locate(x);
            let span = loc.map(|l| l.0);
            if span != cf.span {
                changed = true;
                cf.span = span;
            }
            cf.r = [0.0; 3];
            for &p in &c.roughness {
                let r = eval_profile(&self.profiles[p], c.x0);
                for (acc, v) in cf.r.iter_mut().zip(r) {
                    *acc += v;
                }
            }
            if let Some((si, xi)) = loc {
                let sp = &line.spans[si];
                let n = sp.modes.len();
                cf.phi.resize(n, 0.0);
                cf.dphi.resize(n, 0.0);
                cf.ddphi.resize(n, 0.0);
                mode_shapes(xi, sp.length, &mut cf.phi, &mut cf.dphi, &mut cf.ddphi);
                for k in 0..n {
                    cf.dphi[k] *= v;
                    cf.ddphi[k] *= v * v;
                }
                #[cfg(test)]
                if self.drop_moving_terms {
                    cf.dphi.iter_mut().for_each(|d| *d = 0.0);
                    cf.ddphi.iter_mut().for_each(|d| *d = 0.0);
                }
            } else {
                cf.phi.clear();
                cf.dphi.clear();
                cf.ddphi.clear();
            }
        }
        s.t = t;
        s.frame_valid = true;
        // Rows of C for the mass terms: all of them on a new configuration, else the varying ones.
        let rebuild = changed || s.solver.is_none() || s.config.len() != self.contacts.len();
        if rebuild {
            s.config = s.contacts.iter().map(|c| c.span).collect();
            s.rows.clear();
            for &(i, j, _) in &self.mass_terms {
                let (ri, vi) = row_of(
                    &self.exp,
                    &self.exp_start,
                    &self.contacts,
                    &self.lines,
                    &s.contacts,
                    i,
                );
                let (rj, vj) = row_of(
                    &self.exp,
                    &self.exp_start,
                    &self.contacts,
                    &self.lines,
                    &s.contacts,
                    j,
                );
                s.rows.push((ri, rj, vi || vj));
            }
            let dofs = &self.dofs;
            let free = &self.free;
            s.solver = Some(MassSolver::build(
                free.len(),
                &self.mass_terms,
                &s.rows,
                |a| dofs.name(free[a]).to_string(),
            )?);
        } else {
            for &k in &self.varying_terms {
                let (i, j, _) = self.mass_terms[k];
                let (ri, _) = row_of(
                    &self.exp,
                    &self.exp_start,
                    &self.contacts,
                    &self.lines,
                    &s.contacts,
                    i,
                );
                let (rj, _) = row_of(
                    &self.exp,
                    &self.exp_start,
                    &self.contacts,
                    &self.lines,
                    &s.contacts,
                    j,
                );
                s.rows[k].0 = ri;
                s.rows[k].1 = rj;
            }
        }
        Ok(())
    }

    /// Form the per-time values and the mass factorization at `t`, to refuse at load a mass
    /// block past [`crate::limits::MAX_DENSE_DOFS`]. Only that error is returned: a singular
    /// mass is reported where it always was, when the run starts.
    pub fn check_mass_size(&mut self, t: f64) -> Result<(), IntegratorError> {
        let r = self.frame(t);
        self.invalidate_all();
        match r {
            Err(e @ IntegratorError::TooLarge(_)) => Err(e),
            _ => Ok(()),
        }
    }

    /// Structural pattern of `da/dq` at rest at time `t`, symmetrized: `adj[j]` lists the
    /// reduced DOFs whose acceleration may depend on `q[j]` or on which `a[j]` may depend.
    /// An element couples the reduced DOFs of all its full DOFs (a contact point: the modes of
    /// the span it is on at `t`), a mass term those of its two DOFs; the mass solve spreads a
    /// row over its mass block. `None` if the pattern would hold more than `max_entries`
    /// entries (it is then no use for a band anyway).
    pub fn jacobian_pattern(
        &mut self,
        t: f64,
        max_entries: usize,
    ) -> Result<Option<Vec<Vec<usize>>>, IntegratorError> {
        self.frame(t)?;
        let n = self.nfree();
        let reduced = |sys: &System, i: usize, out: &mut Vec<usize>| {
            for &(p, _) in sys.terms(i) {
                match p {
                    Prim::Free(j) => out.push(j),
                    Prim::Contact(c) => {
                        if let Some(si) = sys.scratch.contacts[c].span {
                            out.extend(&sys.lines[sys.contacts[c].line].spans[si].modes);
                        }
                    }
                    _ => {}
                }
            }
        };
        let mut groups: Vec<Vec<usize>> = self.elements.iter().map(|e| e.dofs()).collect();
        groups.extend(self.mass_terms.iter().map(|&(i, j, _)| vec![i, j]));
        let Some(solver) = self.scratch.solver.as_ref() else {
            return Err(IntegratorError::Singular {
                what: "mass solver not built".into(),
                t,
            });
        };
        let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut entries = 0usize;
        let (mut cols, mut rows): (Vec<usize>, Vec<usize>) = (Vec::new(), Vec::new());
        for g in &groups {
            cols.clear();
            for &i in g {
                reduced(self, i, &mut cols);
            }
            cols.sort_unstable();
            cols.dedup();
            rows.clear();
            for &j in &cols {
                rows.extend(&solver.blocks[solver.place[j].0].dofs);
            }
            rows.sort_unstable();
            rows.dedup();
            // Both directions, for the symmetric ordering.
            entries = entries.saturating_add(rows.len().saturating_mul(cols.len()) * 2);
            if entries > max_entries {
                return Ok(None);
            }
            for &r in &rows {
                for &c in &cols {
                    adj[r].push(c);
                    adj[c].push(r);
                }
            }
        }
        for a in &mut adj {
            a.sort_unstable();
            a.dedup();
        }
        Ok(Some(adj))
    }

    /// Keep the last acceleration evaluation for an observer that evaluates at the states the
    /// integrator steps from (see `Scratch::memo`).
    pub fn keep_last_accel(&mut self, on: bool) {
        self.scratch.keep_memo = on;
        self.scratch.memo = None;
    }

    /// Invalidate cached per-time values (after inputs or parameters change).
    pub fn invalidate(&mut self) {
        self.scratch.frame_valid = false;
        self.scratch.memo = None;
    }

    /// Invalidate the mass factorization too (after a structural change).
    pub fn invalidate_all(&mut self) {
        self.invalidate();
        self.scratch.solver = None;
    }

    /// Full Y, Y' and Ybar'' (the part of Y'' without C Yc'') from Yc, Yc'.
    fn expand(&mut self, q: &[f64], v: &[f64]) {
        let n = self.dofs.len();
        let mut y = std::mem::take(&mut self.scratch.y);
        let mut yd = std::mem::take(&mut self.scratch.yd);
        let mut ybar = std::mem::take(&mut self.scratch.ybar);
        y.resize(n, 0.0);
        yd.resize(n, 0.0);
        ybar.resize(n, 0.0);
        for (i, ((y, yd), yb)) in y.iter_mut().zip(&mut yd).zip(&mut ybar).enumerate() {
            [*y, *yd, *yb] = self.expand_one(i, q, v);
        }
        self.scratch.y = y;
        self.scratch.yd = yd;
        self.scratch.ybar = ybar;
    }

    /// Y, Y' and Ybar'' of full DOF `i`, after `frame(t)`. Inlined: `expand` runs it for every
    /// DOF inside each right-hand side, where a call per DOF costs ~15 % of the evaluation.
    #[inline(always)]
    fn expand_one(&self, i: usize, q: &[f64], v: &[f64]) -> [f64; 3] {
        let s = &self.scratch;
        let (mut y, mut yd, mut yb) = (0.0, 0.0, 0.0);
        for &(p, w) in self.terms(i) {
            match p {
                Prim::Free(j) => {
                    y += w * q[j];
                    yd += w * v[j];
                }
                Prim::Contact(c) => {
                    let cf = &s.contacts[c];
                    let (mut a, mut b, mut d) = (cf.r[0], cf.r[1], cf.r[2]);
                    if let Some(si) = cf.span {
                        let modes = &self.lines[self.contacts[c].line].spans[si].modes;
                        for (k, &m) in modes.iter().enumerate() {
                            a += cf.phi[k] * q[m];
                            b += cf.phi[k] * v[m] + cf.dphi[k] * q[m];
                            d += 2.0 * cf.dphi[k] * v[m] + cf.ddphi[k] * q[m];
                        }
                    }
                    y += w * a;
                    yd += w * b;
                    yb += w * d;
                }
                Prim::Func(k) => {
                    let f = s.funcs[k];
                    y += w * f[0];
                    yd += w * f[1];
                    yb += w * f[2];
                }
                Prim::Input(k) => {
                    let u = s.inputs.get(k).copied().unwrap_or([0.0, 0.0]);
                    y += w * u[0];
                    yd += w * u[1];
                }
                Prim::One => y += w,
            }
        }
        [y, yd, yb]
    }

    /// The full force vector F + G - D Y' - K Y at the expanded state (into scratch.f).
    fn forces(&mut self, t: f64) {
        let n = self.dofs.len();
        let ctx = EvalCtx {
            t,
            speed: self.motion.speed(t),
            gravity: self.gravity,
        };
        let s = &mut self.scratch;
        s.f.clear();
        s.f.resize(n, 0.0);
        for e in &self.elements {
            e.add_forces(&ctx, &s.y, &s.yd, &mut s.f);
        }
        for ef in &self.forces {
            ef.lin.scatter(ef.history.eval(t), &mut s.f);
        }
        for fi in &self.input_forces {
            let u = s.inputs.get(fi.input).map(|u| u[0]).unwrap_or(0.0);
            fi.lin.scatter(u, &mut s.f);
        }
    }

    /// `out += C^T g` (g over full DOFs).
    fn scatter_ct(&self, g: &[f64], out: &mut [f64]) {
        for (i, &gi) in g.iter().enumerate() {
            if gi == 0.0 {
                continue;
            }
            for &(p, w) in self.terms(i) {
                match p {
                    Prim::Free(j) => out[j] += w * gi,
                    Prim::Contact(c) => {
                        let cf = &self.scratch.contacts[c];
                        if let Some(si) = cf.span {
                            let modes = &self.lines[self.contacts[c].line].spans[si].modes;
                            for (k, &m) in modes.iter().enumerate() {
                                out[m] += w * cf.phi[k] * gi;
                            }
                        }
                    }
                    _ => {}
                }
            }
        }
    }

    /// `C^T (F - M Ybar'')` at (t, q, v), into `rhs`, after `frame(t)`.
    fn reduced_force(&mut self, t: f64, q: &[f64], v: &[f64], rhs: &mut [f64]) {
        self.expand(q, v);
        self.forces(t);
        let mut g = std::mem::take(&mut self.scratch.f);
        for &(i, j, m) in &self.mass_terms {
            g[i] -= m * self.scratch.ybar[j];
        }
        rhs.iter_mut().for_each(|r| *r = 0.0);
        self.scatter_ct(&g, rhs);
        self.scratch.f = g;
    }

    /// Full (Y, Y', Y'') at a state whose reduced acceleration is `a`.
    pub fn full_state(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<FullState, IntegratorError> {
        self.frame(t)?;
        // Y'' = C a + Ybar'': expand (a, 0) has Y = C a + Y0 pieces; compute C a directly.
        self.expand(q, v);
        let (y, yd, ybar) = (
            self.scratch.y.clone(),
            self.scratch.yd.clone(),
            self.scratch.ybar.clone(),
        );
        let ca = self.c_times(a);
        let ydd: Vec<f64> = ca.iter().zip(&ybar).map(|(x, b)| x + b).collect();
        Ok((y, yd, ydd))
    }

    /// C(t) x over full DOFs (rows only: no Y0), after `frame(t)`.
    fn c_times(&self, x: &[f64]) -> Vec<f64> {
        let mut out = Vec::new();
        self.c_times_into(x, &mut out);
        out
    }

    /// C(t) x into `out` (resized to the number of full DOFs).
    fn c_times_into(&self, x: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend((0..self.dofs.len()).map(|i| self.c_row(i, x)));
    }

    /// Row `i` of C(t) times x, after `frame(t)`.
    fn c_row(&self, i: usize, x: &[f64]) -> f64 {
        let mut o = 0.0;
        for &(p, w) in self.terms(i) {
            match p {
                Prim::Free(j) => o += w * x[j],
                Prim::Contact(c) => {
                    let cf = &self.scratch.contacts[c];
                    if let Some(si) = cf.span {
                        let modes = &self.lines[self.contacts[c].line].spans[si].modes;
                        for (k, &m) in modes.iter().enumerate() {
                            o += w * cf.phi[k] * x[m];
                        }
                    }
                }
                _ => {}
            }
        }
        o
    }

    /// Y, Y' and Y'' of full DOF `i` alone, from the reduced state and accelerations `a` (what
    /// [`System::full_state`] gives for every DOF, at the cost of one).
    pub fn dof_state(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        i: usize,
    ) -> Result<[f64; 3], IntegratorError> {
        self.frame(t)?;
        let [y, yd, yb] = self.expand_one(i, q, v);
        Ok([y, yd, self.c_row(i, a) + yb])
    }

    /// Evaluation context at t.
    pub fn ctx(&self, t: f64) -> EvalCtx {
        EvalCtx {
            t,
            speed: self.motion.speed(t),
            gravity: self.gravity,
        }
    }

    /// Deflection of line `l` at fixed x, with its first two time derivatives.
    pub fn line_point(&self, l: usize, x: f64, q: &[f64], v: &[f64], a: &[f64]) -> [f64; 3] {
        let line = &self.lines[l];
        let Some((si, xi)) = line.locate(x) else {
            return [0.0; 3];
        };
        let sp = &line.spans[si];
        let n = sp.modes.len();
        let (mut p, mut d, mut dd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        mode_shapes(xi, sp.length, &mut p, &mut d, &mut dd);
        let mut out = [0.0; 3];
        for (k, &m) in sp.modes.iter().enumerate() {
            out[0] += p[k] * q[m];
            out[1] += p[k] * v[m];
            out[2] += p[k] * a[m];
        }
        out
    }

    /// Is full DOF `i` an independent one?
    pub fn free_index(&self, i: usize) -> Option<usize> {
        match self.terms(i) {
            [(Prim::Free(j), w)] if *w == 1.0 => Some(*j),
            _ => None,
        }
    }
}

/// Row of C for full DOF i at the current frame; `true` if it varies with time.
fn row_of(
    exp: &[(Prim, f64)],
    exp_start: &[usize],
    contacts: &[Contact],
    lines: &[Line],
    frames: &[ContactFrame],
    i: usize,
) -> (Row, bool) {
    let mut row: Row = Vec::new();
    let mut varying = false;
    let mut add = |a: usize, c: f64| {
        if let Some(e) = row.iter_mut().find(|e| e.0 == a) {
            e.1 += c;
        } else {
            row.push((a, c));
        }
    };
    for &(p, w) in &exp[exp_start[i]..exp_start[i + 1]] {
        match p {
            Prim::Free(j) => add(j, w),
            Prim::Contact(c) => {
                varying = true;
                let cf = &frames[c];
                if let Some(si) = cf.span {
                    for (k, &m) in lines[contacts[c].line].spans[si].modes.iter().enumerate() {
                        add(m, w * cf.phi[k]);
                    }
                }
            }
            _ => {}
        }
    }
    (row, varying)
}

impl Dynamics for System {
    fn len(&self) -> usize {
        self.free.len()
    }
    fn accel(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), IntegratorError> {
        if let Some(m) = &self.scratch.memo {
            if m.matches(t, q, v) {
                a.copy_from_slice(&m.a);
                return Ok(());
            }
        }
        self.frame(t)?;
        self.reduced_force(t, q, v, a);
        let s = &self.scratch;
        match &s.solver {
            Some(solver) => solver.solve(&self.mass_terms, &s.rows, a, t)?,
            None => {
                return Err(IntegratorError::Singular {
                    what: "mass solver not built".into(),
                    t,
                })
            }
        }
        if self.scratch.keep_memo {
            let mut memo = self.scratch.memo.take().unwrap_or_default();
            memo.store(t, q, v, a);
            self.scratch.memo = Some(memo);
        }
        Ok(())
    }
    fn residual(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        r: &mut [f64],
    ) -> Result<(), IntegratorError> {
        self.frame(t)?;
        // r = C^T M (C a + Ybar'') - C^T F = C^T M C a - C^T (F - M Ybar'').
        // Called n + 1 times per Jacobian and a few times per step: reuse the scratch vectors.
        self.reduced_force(t, q, v, r);
        let mut ca = std::mem::take(&mut self.scratch.ca);
        let mut ma = std::mem::take(&mut self.scratch.ma);
        let mut cma = std::mem::take(&mut self.scratch.cma);
        self.c_times_into(a, &mut ca);
        ma.clear();
        ma.resize(ca.len(), 0.0);
        for &(i, j, m) in &self.mass_terms {
            ma[i] += m * ca[j];
        }
        cma.clear();
        cma.resize(r.len(), 0.0);
        self.scatter_ct(&ma, &mut cma);
        for (ri, c) in r.iter_mut().zip(&cma) {
            *ri = c - *ri;
        }
        self.scratch.ca = ca;
        self.scratch.ma = ma;
        self.scratch.cma = cma;
        Ok(())
    }
    fn dof_name(&self, i: usize) -> String {
        self.dofs.name(self.free[i]).to_string()
    }
}
