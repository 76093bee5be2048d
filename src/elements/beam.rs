//! Euler-Bernoulli beam finite element between two nodes along the x axis, bending in one plane.
//!
//! Local DOFs `u = [w1, s1, w2, s2]`: the deflection w and slope `s = dw/dx` at each end. In plane
//! `xz` the deflection is z and the slope is `-ry` (a positive pitch rotation ry turns +x towards
//! -z, as the lever arms in `connector` have it); in plane `xy` the deflection is y and the slope
//! is `+rz`. Cubic Hermite shape functions give the consistent matrices (Przemieniecki, Theory of
//! Matrix Structural Analysis, 1968, sec. 5.6 and 11.3):
//!
//! ```text
//! K = EI/L^3 [ 12   6L  -12   6L ;  6L  4L^2  -6L  2L^2 ; -12  -6L  12  -6L ;  6L  2L^2  -6L  4L^2 ]
//! M = mL/420 [ 156 22L   54 -13L ; 22L  4L^2  13L -3L^2 ;  54  13L 156 -22L ; -13L -3L^2 -22L 4L^2 ]
//! ```
//!
//! An end left out is clamped to ground; a node without one of the two components holds that one
//! at zero (a node with only the rotation is a pinned support). The element adds
//! `-K u - beta K u'` (stiffness-proportional damping) and, in plane xz with gravity on, the
//! consistent load of its own weight.

use super::{non_negative, positive, BuildCtx, ChannelSpec, Element, ElementSpec, EvalCtx};
use crate::error::ModelError;
use crate::units::Quantity;
use schemars::JsonSchema;
use serde::Deserialize;

/// Bending plane of a beam element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "lowercase")]
pub enum Plane {
    /// Vertical bending: deflection z, slope dw/dx = -ry.
    #[default]
    Xz,
    /// Lateral bending: deflection y, slope dv/dx = +rz.
    Xy,
}

impl Plane {
    /// Deflection component, rotation component, and the sign taking the rotation to the slope.
    fn components(self) -> (&'static str, &'static str, f64) {
        match self {
            Plane::Xz => ("z", "ry", -1.0),
            Plane::Xy => ("y", "rz", 1.0),
        }
    }
}

/// Parameters of a `beam` element.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BeamParams {
    /// Node at the rear end (smaller x); clamped to ground when left out.
    #[serde(default)]
    pub a: Option<String>,
    /// Node at the front end (larger x); clamped to ground when left out.
    #[serde(default)]
    pub b: Option<String>,
    /// Element length (m, in).
    pub length: f64,
    /// Bending stiffness EI (N·m², lbf·in²).
    #[serde(rename = "EI")]
    pub ei: f64,
    /// Mass per unit length (kg/m, lbf·s²/in²). Default 0 (massless).
    #[serde(default)]
    pub mass_per_length: f64,
    /// "xz" (vertical bending, the default) or "xy" (lateral bending).
    #[serde(default)]
    pub plane: Plane,
    /// Stiffness-proportional damping: damping matrix `beta K` (s). Default 0.
    #[serde(default)]
    pub damping_beta: f64,
}

/// A built beam element.
#[derive(Debug)]
pub struct Beam {
    name: String,
    /// Local DOF k -> (full DOF, sign: local = sign * full); None when held at zero.
    loc: [Option<(usize, f64)>; 4],
    k: [[f64; 4]; 4],
    m: [[f64; 4]; 4],
    length: f64,
    ei: f64,
    mass_per_length: f64,
    beta: f64,
    plane: Plane,
}

/// JSON Schema of the parameters.
pub fn schema() -> schemars::Schema {
    super::schema_of::<BeamParams>()
}

/// Full DOFs of one end: (deflection, slope) local entries.
fn end_dofs(
    ctx: &BuildCtx,
    node: &Option<String>,
    plane: Plane,
    path: &str,
) -> Result<[Option<(usize, f64)>; 2], ModelError> {
    let Some(n) = node else {
        return Ok([None, None]);
    };
    let info = ctx.node(n, path)?;
    let (wc, rc, sign) = plane.components();
    let w = ctx.dofs.index(n, wc).map(|i| (i, 1.0));
    let r = ctx.dofs.index(n, rc).map(|i| (i, sign));
    if w.is_none() && r.is_none() {
        let plane_name = if plane == Plane::Xz { "xz" } else { "xy" };
        return Err(ModelError::new(
            ctx.file,
            path,
            format!(
                "node \"{n}\" (components {}) has neither {wc} nor {rc}: a beam in plane {plane_name} needs at least one",
                info.components.join(", ")
            ),
        ));
    }
    Ok([w, r])
}

/// Build a `beam` from its parameters.
/// Parse and build from JSON (the unit tests below).
#[cfg(test)]
pub(crate) fn build(
    v: &serde_json::Value,
    name: &str,
    ctx: &BuildCtx,
    path: &str,
) -> Result<Box<dyn Element>, ModelError> {
    super::build_value::<BeamParams>(v, name, ctx, path)
}

impl ElementSpec for BeamParams {
    fn build(
        &self,
        name: &str,
        ctx: &BuildCtx,
        path: &str,
    ) -> Result<Box<dyn Element>, ModelError> {
        let p = self;
        Ok(Box::new(Beam::new(p, name, ctx, path)?))
    }
    fn quantity(&self, field: &str, _index: &[usize]) -> Option<Quantity> {
        match field {
            "length" => Some(Quantity::Length),
            "EI" => Some(Quantity::BendingStiffness),
            "mass_per_length" => Some(Quantity::MassPerLength),
            "damping_beta" => Some(Quantity::Time),
            _ => None,
        }
    }
}

impl Beam {
    /// Check parameters and number the local DOFs.
    pub fn new(p: &BeamParams, name: &str, ctx: &BuildCtx, path: &str) -> Result<Beam, ModelError> {
        let l = positive(ctx.file, &format!("{path}.length"), p.length)?;
        let ei = positive(ctx.file, &format!("{path}.EI"), p.ei)?;
        let mpl = non_negative(
            ctx.file,
            &format!("{path}.mass_per_length"),
            p.mass_per_length,
        )?;
        let beta = non_negative(ctx.file, &format!("{path}.damping_beta"), p.damping_beta)?;
        super::distinct_ends(ctx.file, path, &p.a, &p.b, "a beam")?;
        let [wa, sa] = end_dofs(ctx, &p.a, p.plane, &format!("{path}.a"))?;
        let [wb, sb] = end_dofs(ctx, &p.b, p.plane, &format!("{path}.b"))?;
        let c = ei / (l * l * l);
        let k = [
            [12.0 * c, 6.0 * l * c, -12.0 * c, 6.0 * l * c],
            [6.0 * l * c, 4.0 * l * l * c, -6.0 * l * c, 2.0 * l * l * c],
            [-12.0 * c, -6.0 * l * c, 12.0 * c, -6.0 * l * c],
            [6.0 * l * c, 2.0 * l * l * c, -6.0 * l * c, 4.0 * l * l * c],
        ];
        let q = mpl * l / 420.0;
        let m = [
            [156.0 * q, 22.0 * l * q, 54.0 * q, -13.0 * l * q],
            [
                22.0 * l * q,
                4.0 * l * l * q,
                13.0 * l * q,
                -3.0 * l * l * q,
            ],
            [54.0 * q, 13.0 * l * q, 156.0 * q, -22.0 * l * q],
            [
                -13.0 * l * q,
                -3.0 * l * l * q,
                -22.0 * l * q,
                4.0 * l * l * q,
            ],
        ];
        Ok(Beam {
            name: name.to_string(),
            loc: [wa, sa, wb, sb],
            k,
            m,
            length: l,
            ei,
            mass_per_length: mpl,
            beta,
            plane: p.plane,
        })
    }

    /// Local vector `[w1, s1, w2, s2]` of a full vector.
    fn local(&self, y: &[f64]) -> [f64; 4] {
        self.loc.map(|d| d.map_or(0.0, |(i, s)| s * y[i]))
    }

    /// Deflection at midspan and curvature w'' at both ends, from local `u`.
    fn observe(&self, u: &[f64; 4]) -> [f64; 3] {
        let l = self.length;
        let mid = 0.5 * (u[0] + u[2]) + l * (u[1] - u[3]) / 8.0;
        let ca = (-6.0 * u[0] - 4.0 * l * u[1] + 6.0 * u[2] - 2.0 * l * u[3]) / (l * l);
        let cb = (6.0 * u[0] + 2.0 * l * u[1] - 6.0 * u[2] + 4.0 * l * u[3]) / (l * l);
        [mid, ca, cb]
    }
}

impl Element for Beam {
    fn name(&self) -> &str {
        &self.name
    }
    fn dofs(&self) -> Vec<usize> {
        self.loc.iter().flatten().map(|&(i, _)| i).collect()
    }
    fn mass(&self, out: &mut Vec<(usize, usize, f64)>) {
        if self.mass_per_length == 0.0 {
            return;
        }
        for (r, dr) in self.loc.iter().enumerate() {
            for (c, dc) in self.loc.iter().enumerate() {
                if let (Some((i, si)), Some((j, sj))) = (dr, dc) {
                    out.push((*i, *j, si * sj * self.m[r][c]));
                }
            }
        }
    }
    fn add_forces(&self, ctx: &EvalCtx, y: &[f64], yd: &[f64], f: &mut [f64]) {
        let u = self.local(y);
        let ud = self.local(yd);
        let mut fl = [0.0; 4];
        for (r, out) in fl.iter_mut().enumerate() {
            *out = -(0..4)
                .map(|c| self.k[r][c] * (u[c] + self.beta * ud[c]))
                .sum::<f64>();
        }
        if self.plane == Plane::Xz && ctx.gravity != 0.0 && self.mass_per_length != 0.0 {
            // Consistent load of a uniform load q = -m g: q L [1/2, L/12, 1/2, -L/12].
            let ql = -self.mass_per_length * ctx.gravity * self.length;
            let l = self.length;
            for (o, w) in fl.iter_mut().zip([0.5, l / 12.0, 0.5, -l / 12.0]) {
                *o += ql * w;
            }
        }
        for (d, fk) in self.loc.iter().zip(fl) {
            if let Some((i, s)) = d {
                f[*i] += s * fk;
            }
        }
    }
    fn linear(&self, gravity: f64, _steady: bool) -> Option<super::LinearForce> {
        // f_r = s_r fl_r with fl = -K (u + beta u') + load, u_c = s_c Y_i(c).
        let mut out = super::LinearForce::default();
        let l = self.length;
        let load = self.plane == Plane::Xz && gravity != 0.0 && self.mass_per_length != 0.0;
        let ql = -self.mass_per_length * gravity * l;
        for (r, dr) in self.loc.iter().enumerate() {
            let Some((i, si)) = *dr else { continue };
            for (c, dc) in self.loc.iter().enumerate() {
                let Some((j, sj)) = *dc else { continue };
                let kij = si * self.k[r][c] * sj;
                out.k.push((i, j, kij));
                if self.beta != 0.0 {
                    out.d.push((i, j, kij * self.beta));
                }
            }
            if load {
                out.f0
                    .push((i, si * ql * [0.5, l / 12.0, 0.5, -l / 12.0][r]));
            }
        }
        Some(out)
    }
    fn channels(&self) -> Vec<ChannelSpec> {
        let n = &self.name;
        vec![
            ChannelSpec {
                suffix: "midspan".into(),
                quantity: Quantity::Length,
                description: format!("deflection of {n} at its middle"),
            },
            ChannelSpec {
                suffix: "moment_a".into(),
                quantity: Quantity::Moment,
                description: format!(
                    "bending moment EI w'' of {n} at end a (positive curving towards +w)"
                ),
            },
            ChannelSpec {
                suffix: "moment_b".into(),
                quantity: Quantity::Moment,
                description: format!(
                    "bending moment EI w'' of {n} at end b (positive curving towards +w)"
                ),
            },
        ]
    }
    fn channel_values(
        &self,
        _ctx: &EvalCtx,
        y: &[f64],
        yd: &[f64],
        _ydd: &[f64],
        out: &mut Vec<(f64, f64)>,
    ) {
        let v = self.observe(&self.local(y));
        let r = self.observe(&self.local(yd));
        out.push((v[0], r[0]));
        out.push((self.ei * v[1], self.ei * r[1]));
        out.push((self.ei * v[2], self.ei * r[2]));
    }
}

/// Helpers shared by the element tests: build elements on a small DOF map and linearize them.
#[cfg(test)]
pub(crate) mod linear_test {
    use crate::dofs::DofMap;
    use crate::elements::{BuildCtx, Builder, Element, EvalCtx};
    use crate::model::Node;
    use crate::units::UnitSystem;
    use nalgebra::{DMatrix, DVector};

    pub const FILE: &str = "t.json";

    /// A DOF map from (name, components) pairs.
    pub fn dofmap(nodes: &[(&str, &[&str])]) -> DofMap {
        let nodes: Vec<Node> = nodes
            .iter()
            .map(|(n, c)| Node {
                name: n.to_string(),
                components: c.iter().map(|s| s.to_string()).collect(),
                modes: None,
            })
            .collect();
        DofMap::new(&nodes, FILE).unwrap()
    }

    pub fn ctx(d: &DofMap) -> BuildCtx<'_> {
        BuildCtx {
            dofs: d,
            units: UnitSystem::Si,
            file: FILE,
            track: None,
        }
    }

    /// Build one element, panicking with the model error on failure.
    pub fn make(d: &DofMap, b: Builder, v: serde_json::Value) -> Box<dyn Element> {
        b(&v, "e", &ctx(d), "$.elements[0]").unwrap_or_else(|e| panic!("{e}"))
    }

    pub fn eval(speed: f64) -> EvalCtx<'static> {
        EvalCtx {
            t: 0.0,
            speed,
            gravity: 0.0,
            ..Default::default()
        }
    }

    /// Sum of the elements' mass entries, dense.
    pub fn mass(n: usize, els: &[Box<dyn Element>]) -> DMatrix<f64> {
        let mut out = Vec::new();
        for e in els {
            e.mass(&mut out);
        }
        let mut m = DMatrix::zeros(n, n);
        for (i, j, v) in out {
            m[(i, j)] += v;
        }
        m
    }

    pub fn forces(
        n: usize,
        els: &[Box<dyn Element>],
        c: &EvalCtx,
        y: &[f64],
        yd: &[f64],
    ) -> DVector<f64> {
        let mut f = vec![0.0; n];
        for e in els {
            e.add_forces(c, y, yd, &mut f);
        }
        DVector::from_vec(f)
    }

    /// `K = -dF/dy` and `D = -dF/dy'` by unit vectors (exact for forces linear in y, y').
    pub fn stiffness_damping(
        n: usize,
        els: &[Box<dyn Element>],
        c: &EvalCtx,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let zero = vec![0.0; n];
        let f0 = forces(n, els, c, &zero, &zero);
        let mut k = DMatrix::zeros(n, n);
        let mut d = DMatrix::zeros(n, n);
        for j in 0..n {
            let mut e = zero.clone();
            e[j] = 1.0;
            k.set_column(j, &-(forces(n, els, c, &e, &zero) - &f0));
            d.set_column(j, &-(forces(n, els, c, &zero, &e) - &f0));
        }
        (k, d)
    }

    /// First-order state matrix `[0 I; -M^-1 K  -M^-1 D]` of `M y'' + D y' + K y = 0`.
    pub fn state_matrix(m: &DMatrix<f64>, k: &DMatrix<f64>, d: &DMatrix<f64>) -> DMatrix<f64> {
        let n = m.nrows();
        let lu = m.clone().lu();
        let mk = lu.solve(k).unwrap();
        let md = lu.solve(d).unwrap();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
                a[(n + i, n + j)] = -md[(i, j)];
            }
        }
        a
    }

    /// Natural circular frequencies of `K x = w^2 M x`, ascending (Cholesky of M, symmetric
    /// eigenproblem of `L^-1 K L^-T`).
    pub fn omegas(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
        let l = m
            .clone()
            .cholesky()
            .expect("M must be positive definite")
            .l();
        let li = l.clone().try_inverse().unwrap();
        let a = &li * k * li.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let mut w: Vec<f64> = a
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .map(|&l| l.max(0.0).sqrt())
            .collect();
        w.sort_by(|a, b| a.partial_cmp(b).unwrap());
        w
    }
}

#[cfg(test)]
mod tests {
    use super::linear_test::*;
    use super::*;
    use nalgebra::DVector;
    use serde_json::json;

    /// A chain of `n` elements from a clamped root (no `a`) to nodes n1..nN, each with z and ry.
    fn cantilever(
        n: usize,
        total: f64,
        ei: f64,
        m: f64,
    ) -> (crate::dofs::DofMap, Vec<Box<dyn Element>>) {
        let names: Vec<String> = (1..=n).map(|i| format!("n{i}")).collect();
        let nodes: Vec<(&str, &[&str])> = names
            .iter()
            .map(|s| (s.as_str(), &["z", "ry"][..]))
            .collect();
        let d = dofmap(&nodes);
        let l = total / n as f64;
        let els = (0..n)
            .map(|i| {
                let mut v = json!({"b": names[i], "length": l, "EI": ei, "mass_per_length": m});
                if i > 0 {
                    v["a"] = json!(names[i - 1]);
                }
                make(&d, build, v)
            })
            .collect();
        (d, els)
    }

    #[test]
    fn cantilever_tip_load_matches_closed_form() {
        // Cubic Hermite elements reproduce the exact cubic deflection of a cantilever under a tip
        // load: tip w = -P L^3 / (3 EI), tip slope -P L^2 / (2 EI), i.e. ry = +P L^2 / (2 EI),
        // and root moment EI w''(0) = -P L. Tolerance: round-off of a 8x8 solve only.
        let (total, ei, p) = (2.5, 4.0e5, 1200.0);
        let (d, els) = cantilever(4, total, ei, 0.0);
        let n = d.len();
        let (k, _) = stiffness_damping(n, &els, &eval(0.0));
        let mut f = DVector::zeros(n);
        let tip = d.index("n4", "z").unwrap();
        f[tip] = -p;
        let u = k.lu().solve(&f).unwrap();
        let w = -p * total.powi(3) / (3.0 * ei);
        assert!((u[tip] - w).abs() < 1e-12 * w.abs(), "{} vs {w}", u[tip]);
        let ry = u[d.index("n4", "ry").unwrap()];
        let ry_exact = p * total * total / (2.0 * ei);
        assert!(
            (ry - ry_exact).abs() < 1e-12 * ry_exact,
            "{ry} vs {ry_exact}"
        );
        let mut out = Vec::new();
        els[0].channel_values(
            &eval(0.0),
            u.as_slice(),
            &vec![0.0; n],
            &vec![0.0; n],
            &mut out,
        );
        assert!(
            (out[1].0 + p * total).abs() < 1e-9 * p * total,
            "root moment {}",
            out[1].0
        );
    }

    #[test]
    fn cantilever_frequencies_converge_to_analytic() {
        // Cantilever: omega_n = (beta_n L)^2 sqrt(EI / (m L^4)), beta_1 L = 1.875104069,
        // beta_2 L = 4.694091133 (Blevins, Formulas for Natural Frequency and Mode Shape, table
        // 8-1). Consistent-mass Hermite elements converge from above at O(h^4) in frequency: with
        // 10 elements the error is below 1e-5 (mode 1) and 1e-4 (mode 2) (measured 8.5e-7 and
        // 3.3e-5), and halving h must cut it by about 16.
        let (total, ei, m) = (3.0_f64, 2.0e6, 45.0);
        let exact: Vec<f64> = [1.875_104_069, 4.694_091_133]
            .iter()
            .map(|b: &f64| b * b * (ei / (m * total.powi(4))).sqrt())
            .collect();
        let err = |n: usize| -> Vec<f64> {
            let (d, els) = cantilever(n, total, ei, m);
            let (k, _) = stiffness_damping(d.len(), &els, &eval(0.0));
            let w = omegas(&k, &mass(d.len(), &els));
            (0..2).map(|i| (w[i] - exact[i]) / exact[i]).collect()
        };
        let e5 = err(5);
        let e10 = err(10);
        assert!(e10[0] > 0.0 && e10[0] < 1e-5, "mode 1 error {}", e10[0]);
        assert!(e10[1] > 0.0 && e10[1] < 1e-4, "mode 2 error {}", e10[1]);
        for i in 0..2 {
            let ratio = e5[i] / e10[i];
            assert!(
                (10.0..22.0).contains(&ratio),
                "mode {}: error ratio {ratio} (O(h^4) gives ~16)",
                i + 1
            );
        }
    }

    #[test]
    fn pinned_ends_by_rotation_only_nodes_give_simply_supported_frequencies() {
        // Simply supported beam: omega_n = (n pi / L)^2 sqrt(EI / m). End nodes carry only ry
        // (deflection held at zero), interior nodes z and ry; plane xz. 8 elements: error < 1e-4
        // on mode 1 and < 2e-3 on mode 2 (O(h^4), checked against the closed form).
        let (total, ei, m, n) = (10.0_f64, 5.0e6_f64, 120.0, 8);
        let names: Vec<String> = (0..=n).map(|i| format!("p{i}")).collect();
        let nodes: Vec<(&str, &[&str])> = names
            .iter()
            .enumerate()
            .map(|(i, s)| {
                (
                    s.as_str(),
                    if i == 0 || i == n {
                        &["ry"][..]
                    } else {
                        &["z", "ry"][..]
                    },
                )
            })
            .collect();
        let d = dofmap(&nodes);
        let els: Vec<Box<dyn Element>> = (0..n)
            .map(|i| make(&d, build, json!({"a": names[i], "b": names[i + 1], "length": total / n as f64, "EI": ei, "mass_per_length": m})))
            .collect();
        let (k, _) = stiffness_damping(d.len(), &els, &eval(0.0));
        let w = omegas(&k, &mass(d.len(), &els));
        for (i, tol) in [(0usize, 1e-4), (1, 2e-3)] {
            let nn = (i + 1) as f64;
            let exact = (nn * std::f64::consts::PI / total).powi(2) * (ei / m).sqrt();
            assert!(
                ((w[i] - exact) / exact).abs() < tol,
                "mode {}: {} vs {exact}",
                i + 1,
                w[i]
            );
        }
    }

    #[test]
    fn lateral_plane_uses_positive_rz_slope() {
        // In plane xy the slope is +rz: a cantilever along x with a tip load +P along y bends to
        // v = P L^3 / (3 EI) with slope dv/dx = rz = P L^2 / (2 EI) > 0.
        let d = dofmap(&[("tip", &["y", "rz"])]);
        let (l, ei, p) = (1.5_f64, 3.0e4, 10.0);
        let els = vec![make(
            &d,
            build,
            json!({"b": "tip", "length": l, "EI": ei, "plane": "xy"}),
        )];
        let (k, _) = stiffness_damping(2, &els, &eval(0.0));
        let u = k.lu().solve(&DVector::from_vec(vec![p, 0.0])).unwrap();
        assert!((u[0] - p * l.powi(3) / (3.0 * ei)).abs() < 1e-12);
        assert!((u[1] - p * l * l / (2.0 * ei)).abs() < 1e-12);
    }

    #[test]
    fn self_weight_is_the_consistent_load() {
        // One cantilever element under its own weight q = m g: the tip deflection is
        // -q L^4 / (8 EI), which the consistent load vector reproduces exactly at the nodes
        // (Przemieniecki sec. 5.6). Tolerance: round-off.
        let d = dofmap(&[("tip", &["z", "ry"])]);
        let (l, ei, m, g) = (2.0_f64, 1.0e5, 30.0, 9.81);
        let els = vec![make(
            &d,
            build,
            json!({"b": "tip", "length": l, "EI": ei, "mass_per_length": m}),
        )];
        let c = EvalCtx {
            t: 0.0,
            speed: 0.0,
            gravity: g,
            ..Default::default()
        };
        let f = forces(2, &els, &c, &[0.0; 2], &[0.0; 2]);
        let (k, _) = stiffness_damping(2, &els, &c);
        let u = k.lu().solve(&f).unwrap();
        let w = -m * g * l.powi(4) / (8.0 * ei);
        assert!((u[0] - w).abs() < 1e-12 * w.abs(), "{} vs {w}", u[0]);
    }

    #[test]
    fn errors_name_path_and_value() {
        let d = dofmap(&[("n1", &["z", "ry"]), ("lat", &["y"])]);
        let c = ctx(&d);
        let e = build(
            &json!({"b": "n1", "length": 1.0, "EI": -3.0}),
            "b",
            &c,
            "$.elements[2]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[2].EI");
        assert!(e.message.contains("-3"), "{e}");
        let e = build(
            &json!({"b": "nx", "length": 1.0, "EI": 3.0}),
            "b",
            &c,
            "$.elements[2]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[2].b");
        assert!(e.message.contains("nx"), "{e}");
        let e = build(
            &json!({"a": "n1", "b": "lat", "length": 1.0, "EI": 3.0}),
            "b",
            &c,
            "$.elements[2]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[2].b");
        assert!(e.message.contains("neither z nor ry"), "{e}");
        let e = build(
            &json!({"b": "n1", "length": 1.0, "EI": 3.0, "plane": "yz"}),
            "b",
            &c,
            "$.elements[2]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[2].plane");
        assert!(e.message.contains("yz"), "{e}");
    }
}
