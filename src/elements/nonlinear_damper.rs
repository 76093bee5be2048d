//! Nonlinear damper: tension from a tabulated force-velocity curve, `T = curve(e')` with
//! `e = u_b - u_a` along the direction (lever arms included, see `connector`). Interpolated
//! linearly and extrapolated along the end segments; an asymmetric curve models a shock absorber
//! with different bound and rebound damping.

use super::connector::{Connector, Motion};
use super::table::Table;
use super::{BuildCtx, ChannelSpec, Element, ElementSpec, EvalCtx, Point};
use crate::error::ModelError;
use crate::units::Quantity;
use schemars::JsonSchema;
use serde::Deserialize;

/// Parameters of a `nonlinear_damper` element.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NonlinearDamperParams {
    /// First end (ground when left out).
    #[serde(default)]
    pub a: Option<Point>,
    /// Second end (ground when left out).
    #[serde(default)]
    pub b: Option<Point>,
    /// x, y, z (translational) or rx, ry, rz (torsional), or a generalized component.
    pub direction: String,
    /// Force-velocity curve [[e', T], ...]: extension rate (m/s, in/s; rad/s) against tension
    /// (N, lbf; N·m, lbf·in), e' strictly increasing.
    pub curve: Vec<[f64; 2]>,
}

/// A built nonlinear damper.
#[derive(Debug)]
pub struct NonlinearDamper {
    conn: Connector,
    curve: Table,
}

/// JSON Schema of the parameters.
pub fn schema() -> schemars::Schema {
    super::schema_of::<NonlinearDamperParams>()
}

/// Build a `nonlinear_damper` from its parameters.
/// Parse and build from JSON (the unit tests below).
#[cfg(test)]
pub(crate) fn build(
    v: &serde_json::Value,
    name: &str,
    ctx: &BuildCtx,
    path: &str,
) -> Result<Box<dyn Element>, ModelError> {
    super::build_value::<NonlinearDamperParams>(v, name, ctx, path)
}

impl ElementSpec for NonlinearDamperParams {
    fn build(
        &self,
        name: &str,
        ctx: &BuildCtx,
        path: &str,
    ) -> Result<Box<dyn Element>, ModelError> {
        let p = self;
        let curve = Table::new(&p.curve, ctx.file, &format!("{path}.curve"))?;
        let conn = Connector::new(ctx, &p.a, &p.b, &p.direction, name, path)?;
        Ok(Box::new(NonlinearDamper { conn, curve }))
    }
    fn quantity(&self, field: &str, index: &[usize]) -> Option<Quantity> {
        let rot = crate::dofs::is_rotation(&self.direction);
        match (field, index.get(1)) {
            // [[e', T], ...]: extension rate, tension.
            ("curve", Some(0)) => Some(if rot {
                Quantity::AngularVelocity
            } else {
                Quantity::Velocity
            }),
            ("curve", Some(1)) => Some(if rot {
                Quantity::Moment
            } else {
                Quantity::Force
            }),
            _ => super::connector::parameter_quantity(&self.direction, field),
        }
    }
}

impl Element for NonlinearDamper {
    fn name(&self) -> &str {
        &self.conn.name
    }
    fn dofs(&self) -> Vec<usize> {
        self.conn.e.dofs()
    }
    fn add_forces(&self, _ctx: &EvalCtx, _y: &[f64], yd: &[f64], f: &mut [f64]) {
        let e = &self.conn.e;
        let t = self.curve.eval(e.eval(yd)).0;
        e.scatter(-t, f);
    }
    fn channels(&self) -> Vec<ChannelSpec> {
        let desc = format!("damper tension (moment) in {}", self.conn.name);
        self.conn.channels(desc, Some(Motion::Velocity))
    }
    fn channel_values(
        &self,
        _ctx: &EvalCtx,
        _y: &[f64],
        yd: &[f64],
        ydd: &[f64],
        out: &mut Vec<(f64, f64)>,
    ) {
        let e = &self.conn.e;
        // Rates only: a damper's channels do not depend on Y.
        let (ed, edd) = (e.eval(yd), e.eval(ydd));
        let (t, slope) = self.curve.eval(ed);
        out.push((t, slope * edd));
        out.push((ed, edd));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::beam::linear_test::*;
    use serde_json::json;

    #[test]
    fn bilinear_shock_absorber_forces() {
        // Bound (compression) 1500 N s/m, rebound (extension) 4000 N s/m, between an axle (a) and
        // a body (b) along z. Body rising at 0.1 m/s over a still axle: e' = 0.1, T = 400 N:
        // -400 on the body, +400 on the axle. Body falling at 0.2 m/s: T = -300.
        let d = dofmap(&[("axle", &["z"]), ("body", &["z"])]);
        let s = make(
            &d,
            build,
            json!({"a": {"node": "axle"}, "b": {"node": "body"}, "direction": "z", "curve": [[-1.0, -1500.0], [0.0, 0.0], [1.0, 4000.0]]}),
        );
        let mut f = vec![0.0; 2];
        s.add_forces(&eval(0.0), &[0.3, -0.1], &[0.0, 0.1], &mut f);
        assert!(
            (f[0] - 400.0).abs() < 1e-9 && (f[1] + 400.0).abs() < 1e-9,
            "{f:?}"
        );
        let mut out = Vec::new();
        s.channel_values(&eval(0.0), &[0.0; 2], &[0.0, -0.2], &[0.0, 3.0], &mut out);
        // T = -300, T' = 1500 * 3 (the bound slope at e' = -0.2).
        assert!(
            (out[0].0 + 300.0).abs() < 1e-9 && (out[0].1 - 4500.0).abs() < 1e-9,
            "{out:?}"
        );
        assert_eq!(out[1], (-0.2, 3.0));
    }

    #[test]
    fn linear_curve_gives_the_closed_form_damping_ratio() {
        // Curve through (-1, -c), (1, c) is a linear damper: with spring k and mass m the
        // eigenvalues are -zeta w +- i w sqrt(1 - zeta^2), zeta = c / (2 sqrt(k m)). The element
        // forces are linear in y', so unit-vector differences give D exactly. Tolerance 1e-10.
        let d = dofmap(&[("m", &["z"])]);
        let (k, m, c) = (4.0e4_f64, 10.0_f64, 120.0);
        let els = vec![
            make(
                &d,
                build,
                json!({"b": {"node": "m"}, "direction": "z", "curve": [[-1.0, -c], [1.0, c]]}),
            ),
            make(
                &d,
                crate::elements::spring::build,
                json!({"b": {"node": "m"}, "direction": "z", "k": k}),
            ),
            make(
                &d,
                crate::elements::mass::build,
                json!({"node": "m", "mass": m}),
            ),
        ];
        let (kk, dd) = stiffness_damping(1, &els, &eval(0.0));
        let a = state_matrix(&mass(1, &els), &kk, &dd);
        let (w, zeta) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
        for z in a.complex_eigenvalues().iter() {
            assert!(
                (z.re + zeta * w).abs() < 1e-10 * w
                    && (z.im.abs() - w * (1.0 - zeta * zeta).sqrt()).abs() < 1e-10 * w,
                "{z}"
            );
        }
    }

    #[test]
    fn bad_curve_names_the_point() {
        let d = dofmap(&[("m", &["z"])]);
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "z", "curve": [[0.0, 0.0], [0.0, 5.0]]}),
            "s",
            &ctx(&d),
            "$.elements[1]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[1].curve[1][0]");
        assert!(e.message.contains("not monotonic"), "{e}");
        let e = build(
            &json!({"direction": "z", "curve": [[0.0, 0.0]]}),
            "s",
            &ctx(&d),
            "$.elements[1]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[1]");
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "z", "curve": [[0.0, 0.0]], "k": 3.0}),
            "s",
            &ctx(&d),
            "$.elements[1]",
        )
        .unwrap_err();
        assert!(e.message.contains("unknown field"), "{e}");
    }
}
