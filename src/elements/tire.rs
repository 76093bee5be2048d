//! Tire side-slip (the paper's side-slip element, problem 1): a lateral force proportional to the
//! slip angle at the vehicle's forward speed.
//!
//! The contact patch sits at longitudinal offset `x_p` from the node's reference point, so its
//! lateral velocity is `v_p = y' + x_p rz'` (the small-angle lever arm of `connector`). With the
//! wheel's heading `psi` (a sum of DOFs: the node's yaw, plus a steer angle where there is one),
//! the slip angle is `alpha = v_p / V - psi` and the lateral force `F_y = -C_alpha alpha` acts at
//! the patch, which gives the node also the yaw moment `x_p F_y` (the linear tire of the bicycle
//! model: Gillespie, Fundamentals of Vehicle Dynamics, 1992, ch. 6).
//!
//! The builder cannot know the speed V: the force is evaluated with `EvalCtx::speed` and is zero
//! when V = 0 (the slip angle is then undefined). The engine refuses a model with a tire and no
//! forward speed.

use super::connector::{point_functional, Lin};
use super::{finite, positive, BuildCtx, ChannelSpec, Element, ElementSpec, EvalCtx, Point};
use crate::error::ModelError;
use crate::units::Quantity;
use schemars::JsonSchema;
use serde::Deserialize;

/// Parameters of a `tire_side_slip` element.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TireParams {
    /// Wheel or body node; it needs y (or rz with an offset) to give the patch a lateral velocity.
    pub node: String,
    /// Longitudinal position x of the contact patch from the node's reference point (m, in),
    /// positive forward. Default 0.
    #[serde(default)]
    pub offset: f64,
    /// Cornering stiffness C_alpha: lateral force per radian of slip (N/rad, lbf/rad), > 0.
    pub cornering_stiffness: f64,
    /// DOFs (`node.component`) summed to give the wheel's heading angle, e.g.
    /// ["body.rz", "steer.delta"]; `[]` for a wheel that does not yaw. Default: the node's rz.
    #[serde(default)]
    pub heading: Option<Vec<String>>,
}

/// A built side-slip tire.
#[derive(Debug)]
pub struct Tire {
    name: String,
    /// Lateral displacement of the patch (its rate is the patch's lateral velocity).
    patch: Lin,
    /// Heading angle.
    heading: Lin,
    c_alpha: f64,
}

/// JSON Schema of the parameters.
pub fn schema() -> schemars::Schema {
    super::schema_of::<TireParams>()
}

/// Build a `tire_side_slip` from its parameters.
/// Parse and build from JSON (the unit tests below).
#[cfg(test)]
pub(crate) fn build(
    v: &serde_json::Value,
    name: &str,
    ctx: &BuildCtx,
    path: &str,
) -> Result<Box<dyn Element>, ModelError> {
    super::build_value::<TireParams>(v, name, ctx, path)
}

impl ElementSpec for TireParams {
    fn build(
        &self,
        name: &str,
        ctx: &BuildCtx,
        path: &str,
    ) -> Result<Box<dyn Element>, ModelError> {
        let p = self;
        let c_alpha = positive(
            ctx.file,
            &format!("{path}.cornering_stiffness"),
            p.cornering_stiffness,
        )?;
        let x = finite(ctx.file, &format!("{path}.offset"), p.offset)?;
        let patch = point_functional(
            ctx,
            &Point {
                node: p.node.clone(),
                offset: [x, 0.0, 0.0],
            },
            "y",
            path,
        )?;
        let mut heading = Lin::default();
        match &p.heading {
            None => {
                let i = ctx.dofs.index(&p.node, "rz").ok_or_else(|| {
                    ModelError::new(
                        ctx.file,
                        format!("{path}.heading"),
                        format!(
                            "node \"{}\" has no rz to take the heading from: list the DOFs that give the wheel's heading (e.g. [\"body.rz\", \"steer.delta\"]), or [] for a wheel that does not yaw",
                            p.node
                        ),
                    )
                })?;
                heading.terms.push((i, 1.0));
            }
            Some(list) => {
                for (k, dof) in list.iter().enumerate() {
                    let i = ctx
                        .dofs
                        .resolve(dof, ctx.file, &format!("{path}.heading[{k}]"))?;
                    match heading.terms.iter_mut().find(|t| t.0 == i) {
                        Some(t) => t.1 += 1.0,
                        None => heading.terms.push((i, 1.0)),
                    }
                }
            }
        }
        Ok(Box::new(Tire {
            name: name.to_string(),
            patch,
            heading,
            c_alpha,
        }))
    }
    fn needs_forward_speed(&self) -> bool {
        true
    }
    fn quantity(&self, field: &str, _index: &[usize]) -> Option<Quantity> {
        match field {
            "offset" => Some(Quantity::Length),
            "cornering_stiffness" => Some(Quantity::CorneringStiffness),
            _ => None,
        }
    }
}

impl Tire {
    /// Slip angle and its rate at speed `v` (both 0 when v = 0). The rate takes V as constant
    /// over the instant (a varying speed would add `-v_p V' / V^2`).
    fn slip(&self, v: f64, y: &[f64], yd: &[f64], ydd: &[f64]) -> (f64, f64) {
        if v == 0.0 {
            return (0.0, 0.0);
        }
        (
            self.patch.eval(yd) / v - self.heading.eval(y),
            self.patch.eval(ydd) / v - self.heading.eval(yd),
        )
    }
}

impl Element for Tire {
    fn name(&self) -> &str {
        &self.name
    }
    fn dofs(&self) -> Vec<usize> {
        let mut d = self.patch.dofs();
        for i in self.heading.dofs() {
            if !d.contains(&i) {
                d.push(i);
            }
        }
        d
    }
    fn add_forces(&self, ctx: &EvalCtx, y: &[f64], yd: &[f64], f: &mut [f64]) {
        if ctx.speed == 0.0 {
            return;
        }
        let alpha = self.patch.eval(yd) / ctx.speed - self.heading.eval(y);
        self.patch.scatter(-self.c_alpha * alpha, f);
    }
    fn channels(&self) -> Vec<ChannelSpec> {
        vec![
            ChannelSpec {
                suffix: "force".into(),
                quantity: Quantity::Force,
                description: format!("lateral force of {} (+y)", self.name),
            },
            ChannelSpec {
                suffix: "slip_angle".into(),
                quantity: Quantity::Angle,
                description: format!("slip angle of {}", self.name),
            },
        ]
    }
    fn channel_values(
        &self,
        ctx: &EvalCtx,
        y: &[f64],
        yd: &[f64],
        ydd: &[f64],
        out: &mut Vec<(f64, f64)>,
    ) {
        let (a, ad) = self.slip(ctx.speed, y, yd, ydd);
        out.push((-self.c_alpha * a, -self.c_alpha * ad));
        out.push((a, ad));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::beam::linear_test::*;
    use crate::elements::mass;
    use nalgebra::DMatrix;
    use serde_json::json;

    #[test]
    fn two_tires_on_a_body_give_the_bicycle_model_eigenvalues() {
        // Linear bicycle model in body-lateral velocity v and yaw rate r (Gillespie ch. 6;
        // Rajamani, Vehicle Dynamics and Control, 2nd ed., sec. 2.3, with one cornering stiffness
        // per axle):
        //   v' = -(Cf + Cr)/(m V) v + (-(a Cf - b Cr)/(m V) - V) r
        //   r' = -(a Cf - b Cr)/(Iz V) v - (a^2 Cf + b^2 Cr)/(Iz V) r.
        // In the ground-fixed DOFs (y, psi) used here, v = y' - V psi and r = psi'; y and psi add
        // a double zero eigenvalue (a Jordan block: a constant heading drifts y linearly). So the
        // 4x4 state matrix from the element forces must have the characteristic polynomial
        // lambda^2 (lambda^2 - tr lambda + det) of the 2x2 one. Numbers: the paper's problem 1
        // (C = 17,200 lbf/rad, m = 9.0674 lbf s^2/in, Iz = 8160.6 lbf in s^2), a = 45 in,
        // b = 55 in.
        // 30 mph gives two real eigenvalues, 100 mph a complex pair: both branches are checked.
        for v in [528.0, 1760.0] {
            check_bicycle(v);
        }
    }

    fn check_bicycle(v: f64) {
        let (cf, cr, m, iz, a, b) = (17_200.0, 17_200.0, 9.0674, 8160.6, 45.0, 55.0);
        let d = dofmap(&[("body", &["y", "rz"])]);
        let els = vec![
            make(
                &d,
                mass::build,
                json!({"node": "body", "mass": m, "inertia": [0.0, 0.0, iz]}),
            ),
            make(
                &d,
                build,
                json!({"node": "body", "offset": a, "cornering_stiffness": cf}),
            ),
            make(
                &d,
                build,
                json!({"node": "body", "offset": -b, "cornering_stiffness": cr}),
            ),
        ];
        let (k, dm) = stiffness_damping(2, &els, &eval(v));
        let big = state_matrix(&mass(2, &els), &k, &dm);
        let a2 = DMatrix::from_row_slice(
            2,
            2,
            &[
                -(cf + cr) / (m * v),
                -(a * cf - b * cr) / (m * v) - v,
                -(a * cf - b * cr) / (iz * v),
                -(a * a * cf + b * b * cr) / (iz * v),
            ],
        );
        let (tr, det) = (a2.trace(), a2.determinant());
        // Characteristic polynomials agree at several points. Tolerance 1e-9 relative: round-off
        // in a 4x4 LU determinant.
        for lam in [0.7, -2.5, 11.0, -40.0, 150.0] {
            let got = (DMatrix::<f64>::identity(4, 4) * lam - &big).determinant();
            let want = lam * lam * (lam * lam - tr * lam + det);
            assert!(
                (got - want).abs() < 1e-9 * want.abs(),
                "at {lam}: {got} vs {want}"
            );
        }
        // And the eigenvalues: the bicycle pair (simple, well conditioned: 1e-8 relative) and two
        // near-zero ones (a defective double zero, which QR resolves only to ~sqrt(eps) * |A|).
        let disc = nalgebra::Complex::new(tr * tr - 4.0 * det, 0.0).sqrt();
        let pair = [(disc + tr) * 0.5, (-disc + tr) * 0.5];
        let ev = big.complex_eigenvalues();
        for p in pair {
            let best = ev
                .iter()
                .map(|z| (z - p).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-8 * p.norm(), "bicycle eigenvalue {p} not in {ev}");
        }
        assert_eq!(
            ev.iter()
                .filter(|z| z.norm() < 1e-5 * pair[0].norm())
                .count(),
            2,
            "{ev}"
        );
        // Understeer (b Cr > a Cf) is stable at any speed: both real parts negative.
        assert!(pair.iter().all(|p| p.re < 0.0));
    }

    #[test]
    fn steered_wheel_force_and_moment() {
        // Heading = body yaw + steer angle; patch at x = 1.2 ahead of the body reference point:
        // alpha = (y' + 1.2 rz') / V - (rz + delta), F = -C alpha on y, 1.2 F on rz, nothing on
        // the steer DOF (it only sets the heading).
        let d = dofmap(&[("body", &["y", "rz"]), ("steer", &["delta"])]);
        let t = make(
            &d,
            build,
            json!({"node": "body", "offset": 1.2, "cornering_stiffness": 5.0e4, "heading": ["body.rz", "steer.delta"]}),
        );
        let (y, yd, v) = ([0.1, 0.02, 0.03], [0.5, -0.2, 0.0], 20.0);
        let alpha = (0.5 + 1.2 * -0.2) / v - (0.02 + 0.03);
        let mut f = vec![0.0; 3];
        t.add_forces(&eval(v), &y, &yd, &mut f);
        let fy = -5.0e4 * alpha;
        assert!(
            (f[0] - fy).abs() < 1e-9 && (f[1] - 1.2 * fy).abs() < 1e-9 && f[2] == 0.0,
            "{f:?}"
        );
        let mut out = Vec::new();
        t.channel_values(&eval(v), &y, &yd, &[0.0; 3], &mut out);
        assert!((out[0].0 - fy).abs() < 1e-9 && (out[1].0 - alpha).abs() < 1e-15);
        // Rate: alpha' = (y'' + 1.2 rz'') / V - (rz' + delta') = 0.2 with zero accelerations.
        assert!((out[1].1 - 0.2).abs() < 1e-15, "{out:?}");
        // No speed, no force.
        let mut f = vec![0.0; 3];
        t.add_forces(&eval(0.0), &y, &yd, &mut f);
        assert_eq!(f, vec![0.0; 3]);
    }

    #[test]
    fn errors_name_path_and_value() {
        let d = dofmap(&[("wheel", &["y"]), ("body", &["y", "rz"])]);
        let c = ctx(&d);
        let e = build(
            &json!({"node": "wheel", "cornering_stiffness": 1.0}),
            "t",
            &c,
            "$.elements[1]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[1].heading");
        assert!(e.message.contains("no rz"), "{e}");
        assert!(build(
            &json!({"node": "wheel", "cornering_stiffness": 1.0, "heading": []}),
            "t",
            &c,
            "$.elements[1]"
        )
        .is_ok());
        let e = build(&json!({"node": "body", "cornering_stiffness": 1.0, "heading": ["body.rz", "body.delta"]}), "t", &c, "$.elements[1]")
            .unwrap_err();
        assert_eq!(e.path, "$.elements[1].heading[1]");
        assert!(e.message.contains("delta"), "{e}");
        let e = build(
            &json!({"node": "body", "cornering_stiffness": -17200.0}),
            "t",
            &c,
            "$.elements[1]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[1].cornering_stiffness");
        assert!(e.message.contains("-17200"), "{e}");
        let e = build(
            &json!({"node": "cart", "cornering_stiffness": 1.0}),
            "t",
            &c,
            "$.elements[1]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[1].node");
    }
}
