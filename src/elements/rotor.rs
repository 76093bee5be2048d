//! Gyroscopic rotor (flywheel) hard-mounted on a body node.
//!
//! The rotor spins at a constant rate Omega about a body-fixed axis, so its angular momentum
//! relative to the body is `H = J Omega e_axis`. While the body turns at small rates w, H turns
//! with it (`dH/dt = w x H`) and the rotor's bearings push the body with the moment `-w x H`
//! (Meirovitch, Methods of Analytical Dynamics, 1970, sec. 4.9): a skew-symmetric coupling
//! `J Omega` between the two rotation rates normal to the axis. A vertical (z) axis turns pitch
//! into roll, a longitudinal (x) one pitch into yaw. The rotor's own mass and inertia belong in a
//! `mass` element on the same node; this element adds only the gyroscopic moment.

use super::{finite, positive, BuildCtx, ChannelSpec, Element, ElementSpec, EvalCtx};
use crate::error::ModelError;
use crate::units::Quantity;
use schemars::JsonSchema;
use serde::Deserialize;

/// Body-fixed spin axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    X,
    Y,
    Z,
}

/// Parameters of a `rotor` element.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RotorParams {
    /// Body node carrying the rotor; it must have the two rotations normal to the axis.
    pub node: String,
    /// Polar moment of inertia J of the rotor about its spin axis (kg·m², lbf·in·s²).
    pub polar_inertia: f64,
    /// Spin rate Omega (rad/s), positive right-handed about the axis. Give this or `spin_rpm`.
    #[serde(default)]
    pub spin: Option<f64>,
    /// Spin rate in revolutions per minute. Give this or `spin`.
    #[serde(default)]
    pub spin_rpm: Option<f64>,
    /// Body-fixed spin axis: "x", "y" or "z".
    pub axis: Axis,
}

/// A built rotor.
#[derive(Debug)]
pub struct Rotor {
    name: String,
    /// The two rotations normal to the axis, in cyclic order (p, q) with p x q = axis:
    /// moment on p is `-H q'`, on q `+H p'`.
    p: usize,
    q: usize,
    /// Angular momentum J Omega.
    h: f64,
    labels: [&'static str; 2],
}

/// JSON Schema of the parameters.
pub fn schema() -> schemars::Schema {
    super::schema_of::<RotorParams>()
}

/// Build a `rotor` from its parameters.
/// Parse and build from JSON (the unit tests below).
#[cfg(test)]
pub(crate) fn build(
    v: &serde_json::Value,
    name: &str,
    ctx: &BuildCtx,
    path: &str,
) -> Result<Box<dyn Element>, ModelError> {
    super::build_value::<RotorParams>(v, name, ctx, path)
}

impl ElementSpec for RotorParams {
    fn build(
        &self,
        name: &str,
        ctx: &BuildCtx,
        path: &str,
    ) -> Result<Box<dyn Element>, ModelError> {
        let p = self;
        let j = positive(ctx.file, &format!("{path}.polar_inertia"), p.polar_inertia)?;
        let omega = match (p.spin, p.spin_rpm) {
            (Some(w), None) => finite(ctx.file, &format!("{path}.spin"), w)?,
            (None, Some(n)) => {
                finite(ctx.file, &format!("{path}.spin_rpm"), n)? * std::f64::consts::PI / 30.0
            }
            (Some(w), Some(n)) => {
                return Err(ModelError::new(
                    ctx.file,
                    format!("{path}.spin_rpm"),
                    format!("give either \"spin\" ({w} rad/s) or \"spin_rpm\" ({n}), not both"),
                ))
            }
            (None, None) => {
                return Err(ModelError::new(
                    ctx.file,
                    path,
                    "missing the spin rate: give \"spin\" (rad/s) or \"spin_rpm\"",
                ))
            }
        };
        let node = ctx.node(&p.node, &format!("{path}.node"))?;
        // (p, q) cyclic: x -> (ry, rz), y -> (rz, rx), z -> (rx, ry); -w x H = H (-w_q, w_p) on (p, q).
        let labels = match p.axis {
            Axis::X => ["ry", "rz"],
            Axis::Y => ["rz", "rx"],
            Axis::Z => ["rx", "ry"],
        };
        let idx = |c: &str| {
            ctx.dofs.index(&p.node, c).ok_or_else(|| {
                ModelError::new(
                    ctx.file,
                    format!("{path}.node"),
                    format!(
                        "node \"{}\" has no component \"{c}\" (it has {}): a rotor about {} couples {} and {}, and needs both",
                        p.node,
                        node.components.join(", "),
                        match p.axis {
                            Axis::X => "x",
                            Axis::Y => "y",
                            Axis::Z => "z",
                        },
                        labels[0],
                        labels[1]
                    ),
                )
            })
        };
        let (pi, qi) = (idx(labels[0])?, idx(labels[1])?);
        Ok(Box::new(Rotor {
            name: name.to_string(),
            p: pi,
            q: qi,
            h: j * omega,
            labels,
        }))
    }
    fn quantity(&self, field: &str, _index: &[usize]) -> Option<Quantity> {
        match field {
            "polar_inertia" => Some(Quantity::Inertia),
            "spin" => Some(Quantity::AngularVelocity),
            "spin_rpm" => Some(Quantity::RotationalSpeed),
            _ => None,
        }
    }
}

impl Rotor {
    /// Gyroscopic moments on (p, q) for rates `w`.
    fn moments(&self, w: &[f64]) -> [f64; 2] {
        [-self.h * w[self.q], self.h * w[self.p]]
    }
}

impl Element for Rotor {
    fn name(&self) -> &str {
        &self.name
    }
    fn dofs(&self) -> Vec<usize> {
        vec![self.p, self.q]
    }
    fn add_forces(&self, _ctx: &EvalCtx, _y: &[f64], yd: &[f64], f: &mut [f64]) {
        let [mp, mq] = self.moments(yd);
        f[self.p] += mp;
        f[self.q] += mq;
    }
    fn channels(&self) -> Vec<ChannelSpec> {
        self.labels
            .iter()
            .map(|c| ChannelSpec {
                suffix: format!("moment_{c}"),
                quantity: Quantity::Moment,
                description: format!("gyroscopic moment of {} on {c}", self.name),
            })
            .collect()
    }
    fn channel_values(
        &self,
        _ctx: &EvalCtx,
        _y: &[f64],
        yd: &[f64],
        ydd: &[f64],
        out: &mut Vec<(f64, f64)>,
    ) {
        let v = self.moments(yd);
        let r = self.moments(ydd);
        out.push((v[0], r[0]));
        out.push((v[1], r[1]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::beam::linear_test::*;
    use crate::elements::{mass, spring};
    use serde_json::json;

    /// Roll/pitch body on torsional springs with a rotor about z; returns the 4x4 state matrix
    /// and the 2x2 K and D.
    fn spinning_body(
        ix: f64,
        iy: f64,
        kx: f64,
        ky: f64,
        j: f64,
        omega: f64,
    ) -> (nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>) {
        let d = dofmap(&[("body", &["rx", "ry"])]);
        let els = vec![
            make(
                &d,
                mass::build,
                json!({"node": "body", "mass": 0.0, "inertia": [ix, iy, 0.0]}),
            ),
            make(
                &d,
                spring::build,
                json!({"b": {"node": "body"}, "direction": "rx", "k": kx}),
            ),
            make(
                &d,
                spring::build,
                json!({"b": {"node": "body"}, "direction": "ry", "k": ky}),
            ),
            make(
                &d,
                build,
                json!({"node": "body", "polar_inertia": j, "spin": omega, "axis": "z"}),
            ),
        ];
        let (k, dm) = stiffness_damping(2, &els, &eval(0.0));
        (state_matrix(&mass(2, &els), &k, &dm), dm)
    }

    #[test]
    fn spinning_flywheel_on_springs_matches_gyroscopic_frequencies() {
        // Undamped gyroscopic 2-DOF system Ix rx'' + H ry' + kx rx = 0, Iy ry'' - H rx' + ky ry = 0
        // (H = J Omega): the eigenvalues are +-i w with (kx - Ix w^2)(ky - Iy w^2) = (H w)^2, i.e.
        // Ix Iy w^4 - (kx Iy + ky Ix + H^2) w^2 + kx ky = 0. Tolerance 1e-8 relative: the QR
        // eigenvalues of a well-scaled 4x4 matrix.
        let (ix, iy, kx, ky, j, omega) = (450.0, 2100.0, 4.0e5, 1.5e6, 9.0, 3141.6);
        let (a, _) = spinning_body(ix, iy, kx, ky, j, omega);
        let h = j * omega;
        let (qa, qb, qc) = (ix * iy, -(kx * iy + ky * ix + h * h), kx * ky);
        let disc = (qb * qb - 4.0 * qa * qc).sqrt();
        let mut exact = [
            ((-qb - disc) / (2.0 * qa)).sqrt(),
            ((-qb + disc) / (2.0 * qa)).sqrt(),
        ];
        exact.sort_by(|x, y| x.partial_cmp(y).unwrap());
        let ev = a.complex_eigenvalues();
        let mut w: Vec<f64> = ev.iter().filter(|z| z.im > 0.0).map(|z| z.im).collect();
        w.sort_by(|x, y| x.partial_cmp(y).unwrap());
        assert_eq!(w.len(), 2, "{ev}");
        for (got, want) in w.iter().zip(exact) {
            assert!((got - want).abs() < 1e-8 * want, "{got} vs {want}");
        }
        for z in ev.iter() {
            assert!(
                z.re.abs() < 1e-8 * exact[1],
                "gyroscopic coupling is conservative: {z}"
            );
        }
        // The coupling splits the uncoupled frequencies apart (a gyroscopic system's slow mode
        // gets slower, its fast mode faster).
        let (w1, w2) = ((kx / ix).sqrt(), (ky / iy).sqrt());
        assert!(exact[0] < w1.min(w2) && exact[1] > w1.max(w2));
    }

    #[test]
    fn no_coupling_without_spin() {
        // At Omega = 0: D = 0 and the frequencies are sqrt(kx / Ix), sqrt(ky / Iy).
        let (ix, iy, kx, ky) = (450.0, 2100.0, 4.0e5, 1.5e6);
        let (a, dm) = spinning_body(ix, iy, kx, ky, 0.9, 0.0);
        assert!(dm.iter().all(|&v| v == 0.0), "{dm}");
        let mut w: Vec<f64> = a
            .complex_eigenvalues()
            .iter()
            .filter(|z| z.im > 0.0)
            .map(|z| z.im)
            .collect();
        w.sort_by(|x, y| x.partial_cmp(y).unwrap());
        let mut exact = [(kx / ix).sqrt(), (ky / iy).sqrt()];
        exact.sort_by(|x, y| x.partial_cmp(y).unwrap());
        for (got, want) in w.iter().zip(exact) {
            assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
        }
    }

    #[test]
    fn moment_is_minus_w_cross_h_for_every_axis() {
        // The moment on the body is -w x H, H = J Omega e_axis, computed here by the cross
        // product. With axis x a pitch rate gives a yaw moment and no roll (DESIGN.md); with z a
        // pitch rate gives roll. 600 rpm = 20 pi rad/s.
        let d = dofmap(&[("car", &["z", "rx", "ry", "rz"])]);
        let h = 2.0 * 600.0 * std::f64::consts::PI / 30.0;
        let w = [0.3, -0.7, 0.2];
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let r = make(
                &d,
                build,
                json!({"node": "car", "polar_inertia": 2.0, "spin_rpm": 600.0, "axis": axis}),
            );
            let mut hv = [0.0; 3];
            hv[k] = h;
            let cross = [
                w[1] * hv[2] - w[2] * hv[1],
                w[2] * hv[0] - w[0] * hv[2],
                w[0] * hv[1] - w[1] * hv[0],
            ];
            let mut f = vec![0.0; 4];
            r.add_forces(&eval(0.0), &[0.0; 4], &[0.0, w[0], w[1], w[2]], &mut f);
            let want = [0.0, -cross[0], -cross[1], -cross[2]];
            for (a, b) in f.iter().zip(want) {
                assert!((a - b).abs() < 1e-12 * h, "axis {axis}: {f:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn errors_name_path_and_value() {
        let d = dofmap(&[("car", &["z", "rx"])]);
        let c = ctx(&d);
        let e = build(
            &json!({"node": "car", "polar_inertia": 1.0, "spin": 10.0, "axis": "z"}),
            "r",
            &c,
            "$.elements[5]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[5].node");
        assert!(e.message.contains("\"ry\""), "{e}");
        let e = build(&json!({"node": "car", "polar_inertia": 1.0, "spin": 10.0, "spin_rpm": 5.0, "axis": "z"}), "r", &c, "$.elements[5]")
            .unwrap_err();
        assert_eq!(e.path, "$.elements[5].spin_rpm");
        let e = build(
            &json!({"node": "car", "polar_inertia": -2.0, "spin": 1.0, "axis": "z"}),
            "r",
            &c,
            "$.elements[5]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[5].polar_inertia");
        assert!(e.message.contains("-2"), "{e}");
        let e = build(
            &json!({"node": "car", "polar_inertia": 2.0, "spin": 1.0, "axis": "w"}),
            "r",
            &c,
            "$.elements[5]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[5].axis");
    }
}
