//! Nonlinear spring: tension from a tabulated force-deflection curve, interpolated linearly and
//! extrapolated along its end segments, plus optional linear damping:
//! `T = curve(e) + c e'` with `e = u_b - u_a` along the direction (lever arms included, see
//! `connector`). The curve is in extension: compression is negative e, and a spring that pushes
//! back in compression has negative T there.

use super::connector::{Connector, Motion};
use super::table::Table;
use super::{non_negative, BuildCtx, ChannelSpec, Element, ElementSpec, EvalCtx, Point};
use crate::error::ModelError;
use crate::units::Quantity;
use schemars::JsonSchema;
use serde::Deserialize;

/// Parameters of a `nonlinear_spring` element.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NonlinearSpringParams {
    /// First end (ground when left out).
    #[serde(default)]
    pub a: Option<Point>,
    /// Second end (ground when left out).
    #[serde(default)]
    pub b: Option<Point>,
    /// x, y, z (translational) or rx, ry, rz (torsional), or a generalized component.
    pub direction: String,
    /// Force-deflection curve [[e, T], ...]: extension (m, in; rad) against tension (N, lbf;
    /// N·m, lbf·in), e strictly increasing.
    pub curve: Vec<[f64; 2]>,
    /// Parallel viscous damping (N·s/m, lbf·s/in; torsional per rad/s). Default 0.
    #[serde(default)]
    pub c: f64,
}

/// A built nonlinear spring.
#[derive(Debug)]
pub struct NonlinearSpring {
    conn: Connector,
    curve: Table,
    c: f64,
}

/// JSON Schema of the parameters.
pub fn schema() -> schemars::Schema {
    super::schema_of::<NonlinearSpringParams>()
}

/// Build a `nonlinear_spring` from its parameters.
/// Parse and build from JSON (the unit tests below).
#[cfg(test)]
pub(crate) fn build(
    v: &serde_json::Value,
    name: &str,
    ctx: &BuildCtx,
    path: &str,
) -> Result<Box<dyn Element>, ModelError> {
    super::build_value::<NonlinearSpringParams>(v, name, ctx, path)
}

impl ElementSpec for NonlinearSpringParams {
    fn build(
        &self,
        name: &str,
        ctx: &BuildCtx,
        path: &str,
    ) -> Result<Box<dyn Element>, ModelError> {
        let p = self;
        let curve = Table::new(&p.curve, ctx.file, &format!("{path}.curve"))?;
        let c = non_negative(ctx.file, &format!("{path}.c"), p.c)?;
        let conn = Connector::new(ctx, &p.a, &p.b, &p.direction, name, path)?;
        Ok(Box::new(NonlinearSpring { conn, curve, c }))
    }
    fn quantity(&self, field: &str, index: &[usize]) -> Option<Quantity> {
        let rot = crate::dofs::is_rotation(&self.direction);
        match (field, index.get(1)) {
            // [[e, T], ...]: extension, tension.
            ("curve", Some(0)) => Some(if rot {
                Quantity::Angle
            } else {
                Quantity::Length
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

impl Element for NonlinearSpring {
    fn name(&self) -> &str {
        &self.conn.name
    }
    fn dofs(&self) -> Vec<usize> {
        self.conn.e.dofs()
    }
    fn add_forces(&self, _ctx: &EvalCtx, y: &[f64], yd: &[f64], f: &mut [f64]) {
        let e = &self.conn.e;
        let t = self.curve.eval(e.eval(y)).0 + self.c * e.eval(yd);
        e.scatter(-t, f);
    }
    fn channels(&self) -> Vec<ChannelSpec> {
        let desc = format!("tension (moment) in {}", self.conn.name);
        self.conn.channels(desc, Some(Motion::Deflection))
    }
    fn channel_values(
        &self,
        _ctx: &EvalCtx,
        y: &[f64],
        yd: &[f64],
        ydd: &[f64],
        out: &mut Vec<(f64, f64)>,
    ) {
        let (e, ed, edd) = self.conn.eval3(y, yd, ydd);
        // dT/dt = curve'(e) e' + c e'' (the one-sided slope at a kink).
        let (t, slope) = self.curve.eval(e);
        out.push((t + self.c * ed, slope * ed + self.c * edd));
        out.push((e, ed));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::beam::linear_test::*;
    use serde_json::json;

    #[test]
    fn piecewise_curve_force_and_lever_arm() {
        // Curve: stiffness 100 in compression, 300 in extension (bilinear through 0). A spring
        // from ground to a body point at x = 0.5 along z: e = z - 0.5 ry. At z = -0.02,
        // ry = 0.02: e = -0.03, T = -3; forces -T grad(e) = (+3, -1.5) on (z, ry). With c = 10
        // and e' = 0.4: T = -3 + 4 = 1.
        let d = dofmap(&[("body", &["z", "ry"])]);
        let s = make(
            &d,
            build,
            json!({"b": {"node": "body", "offset": [0.5, 0.0, 0.0]}, "direction": "z", "curve": [[-1.0, -100.0], [0.0, 0.0], [1.0, 300.0]]}),
        );
        let mut f = vec![0.0; 2];
        s.add_forces(&eval(0.0), &[-0.02, 0.02], &[0.0; 2], &mut f);
        assert!(
            (f[0] - 3.0).abs() < 1e-12 && (f[1] + 1.5).abs() < 1e-12,
            "{f:?}"
        );
        let s = make(
            &d,
            build,
            json!({"b": {"node": "body"}, "direction": "z", "curve": [[-1.0, -100.0], [0.0, 0.0], [1.0, 300.0]], "c": 10.0}),
        );
        let mut out = Vec::new();
        s.channel_values(
            &eval(0.0),
            &[-0.03, 0.0],
            &[0.4, 0.0],
            &[2.0, 0.0],
            &mut out,
        );
        // T = -3 + 10 * 0.4 = 1; T' = 100 * 0.4 + 10 * 2 = 60.
        assert!(
            (out[0].0 - 1.0).abs() < 1e-12 && (out[0].1 - 60.0).abs() < 1e-12,
            "{out:?}"
        );
        assert_eq!(out[1], (-0.03, 0.4));
    }

    #[test]
    fn linear_curve_gives_the_linear_oscillator_frequency() {
        // A curve through (-1, -k) and (1, k) is the linear spring k: with a mass m the frequency
        // is sqrt(k / m). Tolerance: round-off.
        let d = dofmap(&[("m", &["z"])]);
        let (k, m) = (2500.0_f64, 4.0);
        let els = vec![
            make(
                &d,
                build,
                json!({"b": {"node": "m"}, "direction": "z", "curve": [[-1.0, -k], [1.0, k]]}),
            ),
            make(
                &d,
                crate::elements::mass::build,
                json!({"node": "m", "mass": m}),
            ),
        ];
        let (kk, _) = stiffness_damping(1, &els, &eval(0.0));
        let w = omegas(&kk, &mass(1, &els));
        assert!((w[0] - (k / m).sqrt()).abs() < 1e-12 * w[0]);
    }

    #[test]
    fn bad_curve_names_the_point() {
        let d = dofmap(&[("m", &["z"])]);
        let c = ctx(&d);
        let e = build(&json!({"b": {"node": "m"}, "direction": "z", "curve": [[0.0, 0.0], [0.1, 5.0], [0.05, 9.0]]}), "s", &c, "$.elements[7]").unwrap_err();
        assert_eq!(e.path, "$.elements[7].curve[2][0]");
        assert!(e.message.contains("0.05"), "{e}");
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "z", "curve": []}),
            "s",
            &c,
            "$.elements[7]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[7].curve");
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "z", "curve": [[0.0, 0.0]], "c": -4.0}),
            "s",
            &c,
            "$.elements[7]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[7].c");
        assert!(e.message.contains("-4"), "{e}");
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "y", "curve": [[0.0, 0.0]]}),
            "s",
            &c,
            "$.elements[7]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[7].b.node");
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "z", "curve": [[0.0, 0.0, 1.0]]}),
            "s",
            &c,
            "$.elements[7]",
        )
        .unwrap_err();
        assert!(e.path.starts_with("$.elements[7].curve"), "{e}");
    }
}
