//! One-sided (compression-only) spring-damper: a tire on the road that can lift off, a wheel on
//! a rail, a body resting on a stop.
//!
//! With `e = u_b - u_a` along the direction (a below, b above for a vertical contact; lever arms
//! included, see `connector`) and the free-length offset `e0 = static_load / k`, the ends touch
//! while `e < e0` and the tension is
//!
//! ```text
//! T = min(0, k (e - e0) + c e')   while e < e0,     T = 0 otherwise:
//! ```
//!
//! it pushes, never pulls (damping cannot make it stick while the ends separate). With
//! `static_load` W the contact carries W at e = 0: with gravity on and positions measured from
//! static equilibrium, W is the weight it supports, and it lifts off when the extension exceeds
//! W / k.

use super::connector::{Connector, OneSided, OneSidedLaw};
use super::{non_negative, positive, BuildCtx, Element, ElementSpec, Point};
use crate::error::ModelError;
use crate::units::Quantity;
use schemars::JsonSchema;
use serde::Deserialize;

/// Parameters of a `contact` element.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Lower end, e.g. the road or contact point (ground when left out).
    #[serde(default)]
    pub a: Option<Point>,
    /// Upper end, e.g. the axle (ground when left out).
    #[serde(default)]
    pub b: Option<Point>,
    /// x, y, z (translational) or rx, ry, rz (torsional), or a generalized component.
    pub direction: String,
    /// Contact stiffness (N/m, lbf/in; torsional N·m/rad, lbf·in/rad), > 0.
    pub k: f64,
    /// Contact damping (N·s/m, lbf·s/in; torsional per rad/s). Default 0.
    #[serde(default)]
    pub c: f64,
    /// Compressive force at zero extension (N, lbf; N·m, lbf·in), >= 0: the static load carried
    /// when positions are measured from static equilibrium with gravity on. Default 0 (the ends
    /// just touch at e = 0).
    #[serde(default)]
    pub static_load: f64,
}

/// A built contact.
pub type Contact = OneSided<ContactLaw>;

/// The contact's tension law.
#[derive(Debug)]
pub struct ContactLaw {
    k: f64,
    c: f64,
    /// Extension at which the ends separate.
    e0: f64,
}

/// JSON Schema of the parameters.
pub fn schema() -> schemars::Schema {
    super::schema_of::<ContactParams>()
}

/// Build a `contact` from its parameters.
/// Parse and build from JSON (the unit tests below).
#[cfg(test)]
pub(crate) fn build(
    v: &serde_json::Value,
    name: &str,
    ctx: &BuildCtx,
    path: &str,
) -> Result<Box<dyn Element>, ModelError> {
    super::build_value::<ContactParams>(v, name, ctx, path)
}

impl ElementSpec for ContactParams {
    fn build(
        &self,
        name: &str,
        ctx: &BuildCtx,
        path: &str,
    ) -> Result<Box<dyn Element>, ModelError> {
        let p = self;
        let k = positive(ctx.file, &format!("{path}.k"), p.k)?;
        let c = non_negative(ctx.file, &format!("{path}.c"), p.c)?;
        let w = non_negative(ctx.file, &format!("{path}.static_load"), p.static_load)?;
        let conn = Connector::new(ctx, &p.a, &p.b, &p.direction, name, path)?;
        let law = ContactLaw { k, c, e0: w / k };
        Ok(Box::new(Contact { conn, law }))
    }
    fn quantity(&self, field: &str, _index: &[usize]) -> Option<Quantity> {
        super::connector::parameter_quantity(&self.direction, field)
    }
}

impl OneSidedLaw for ContactLaw {
    const FLAG: &'static str = "in_contact";
    fn flag_description(name: &str) -> String {
        format!("1 while {name} touches, else 0")
    }
    /// Tension, its rate, and whether the ends touch, at extension e and its derivatives.
    fn state(&self, e: f64, ed: f64, edd: f64) -> (f64, f64, bool) {
        if e >= self.e0 {
            return (0.0, 0.0, false);
        }
        let t = self.k * (e - self.e0) + self.c * ed;
        if t < 0.0 {
            (t, self.k * ed + self.c * edd, true)
        } else {
            // Touching, but separating faster than the spring relaxes: no force.
            (0.0, 0.0, true)
        }
    }
    fn n_indicators(&self) -> usize {
        2
    }
    /// The penetration `e0 - e` (touch-down and lift-off: the damper's force jumps there) and the
    /// spring-damper's compression `-(k (e - e0) + c e')` (the force reaches 0 while touching).
    fn indicators(&self, e: f64, ed: f64, out: &mut Vec<f64>) {
        out.push(self.e0 - e);
        out.push(-(self.k * (e - self.e0) + self.c * ed));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::beam::linear_test::*;
    use crate::elements::{mass, EvalCtx};
    use serde_json::json;

    #[test]
    fn event_indicators_change_sign_where_the_law_switches() {
        // Ground below, axle above: e = z, e0 = 0 (no static load). The first indicator is
        // positive exactly while the ends touch, the second exactly while the contact pushes.
        let d = dofmap(&[("axle", &["z"])]);
        let t = make(
            &d,
            build,
            json!({"b": {"node": "axle"}, "direction": "z", "k": 2.0e5, "c": 500.0}),
        );
        assert_eq!(t.n_event_indicators(), 2);
        for (z, zd) in [
            (0.01, 0.0),
            (-0.01, 0.0),
            (-0.01, 10.0),
            (-0.01, -1.0),
            (0.001, -3.0),
        ] {
            let mut z_ind = Vec::new();
            t.event_indicators(&eval(0.0), &[z], &[zd], &mut z_ind);
            let mut f = vec![0.0];
            t.add_forces(&eval(0.0), &[z], &[zd], &mut f);
            assert_eq!(z_ind[0] > 0.0, z < 0.0, "touching at {z}");
            if z < 0.0 {
                assert_eq!(
                    z_ind[1] > 0.0,
                    f[0] != 0.0,
                    "force at ({z}, {zd}): {}",
                    f[0]
                );
            }
        }
    }

    #[test]
    fn pushes_in_compression_and_never_pulls() {
        // Road (ground) below, axle above along z: e = z. k = 2e5, c = 500.
        let d = dofmap(&[("axle", &["z"])]);
        let t = make(
            &d,
            build,
            json!({"b": {"node": "axle"}, "direction": "z", "k": 2.0e5, "c": 500.0}),
        );
        let force = |z: f64, zd: f64| {
            let mut f = vec![0.0];
            t.add_forces(&eval(0.0), &[z], &[zd], &mut f);
            f[0]
        };
        // Compressed 1 cm, still: pushes up with k * 0.01.
        assert!((force(-0.01, 0.0) - 2000.0).abs() < 1e-9);
        // Compressed and closing: spring plus damper.
        assert!((force(-0.01, -1.0) - 2500.0).abs() < 1e-9);
        // Compressed but opening faster than k e / c = 4 m/s: no pull.
        assert_eq!(force(-0.01, 5.0), 0.0);
        // Lifted off: nothing, whatever the velocity.
        assert_eq!(force(0.001, -3.0), 0.0);
        let mut out = Vec::new();
        t.channel_values(&eval(0.0), &[-0.01], &[-1.0], &[4.0], &mut out);
        // T = -(2000 + 500), T' = k e' + c e'' = -2e5 + 2000.
        assert_eq!(out, vec![(-2500.0, -198_000.0), (-0.01, -1.0), (1.0, 0.0)]);
    }

    #[test]
    fn static_load_balances_the_weight_and_lifts_off_beyond_w_over_k() {
        // A mass m on a contact with static_load = m g: with gravity on the net force at e = 0
        // is zero (static equilibrium at the reference), and it lifts off at z = m g / k.
        let d = dofmap(&[("m", &["z"])]);
        let (m, k, g) = (250.0, 1.0e5, 9.81);
        let els = vec![
            make(&d, mass::build, json!({"node": "m", "mass": m})),
            make(
                &d,
                build,
                json!({"b": {"node": "m"}, "direction": "z", "k": k, "static_load": m * g}),
            ),
        ];
        let c = EvalCtx {
            t: 0.0,
            speed: 0.0,
            gravity: g,
            ..Default::default()
        };
        assert!(forces(1, &els, &c, &[0.0], &[0.0])[0].abs() < 1e-9);
        // While in contact, on either side of the reference, the net force is -k z.
        for z in [-1e-3, 1e-3] {
            assert!(
                (forces(1, &els, &c, &[z], &[0.0])[0] + k * z).abs() < 1e-9,
                "at {z}"
            );
        }
        let just_above = m * g / k * (1.0 + 1e-9);
        assert!(
            (forces(1, &els, &c, &[just_above], &[0.0])[0] + m * g).abs() < 1e-9,
            "off the ground only gravity acts"
        );
    }

    #[test]
    fn errors_name_path_and_value() {
        let d = dofmap(&[("m", &["z"])]);
        let c = ctx(&d);
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "z", "k": 0.0}),
            "t",
            &c,
            "$.elements[2]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[2].k");
        assert!(e.message.contains("got 0"), "{e}");
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "z", "k": 1.0, "static_load": -5.0}),
            "t",
            &c,
            "$.elements[2]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[2].static_load");
        assert!(e.message.contains("-5"), "{e}");
        let e = build(
            &json!({"a": {"node": "road"}, "b": {"node": "m"}, "direction": "z", "k": 1.0}),
            "t",
            &c,
            "$.elements[2]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[2].a.node");
        assert!(e.message.contains("road"), "{e}");
    }
}
