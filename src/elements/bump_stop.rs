//! Bump stop (and rebound stop): no force while the extension is within the clearance, a linear
//! spring-damper beyond it, one-sided like a contact.
//!
//! With `e = u_b - u_a` along the direction (lever arms included, see `connector`) and clearance
//! `gap` >= 0:
//!
//! ```text
//! compression side, e < -gap:  T = min(0, k (e + gap) + c e')   (pushes the ends apart)
//! extension side,   e > +gap:  T = max(0, k (e - gap) + c e')   (pulls them together)
//! ```
//!
//! and T = 0 otherwise. `side` selects which stops exist (default both).

use super::connector::{Connector, OneSided, OneSidedLaw};
use super::{non_negative, positive, BuildCtx, Element, ElementSpec, Point};
use crate::error::ModelError;
use crate::units::Quantity;
use schemars::JsonSchema;
use serde::Deserialize;

/// Which side(s) of the clearance have a stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Only in compression (e < -gap): a bump stop.
    Compression,
    /// Only in extension (e > gap): a rebound stop.
    Extension,
    /// Both.
    #[default]
    Both,
}

/// Parameters of a `bump_stop` element.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BumpStopParams {
    /// First end (ground when left out).
    #[serde(default)]
    pub a: Option<Point>,
    /// Second end (ground when left out).
    #[serde(default)]
    pub b: Option<Point>,
    /// x, y, z (translational) or rx, ry, rz (torsional), or a generalized component.
    pub direction: String,
    /// Clearance before the stop engages (m, in; rad), >= 0.
    pub gap: f64,
    /// Stop stiffness beyond the clearance (N/m, lbf/in; N·m/rad, lbf·in/rad), > 0.
    pub k: f64,
    /// Stop damping while engaged (N·s/m, lbf·s/in; torsional per rad/s). Default 0.
    #[serde(default)]
    pub c: f64,
    /// "compression", "extension" or "both" (default).
    #[serde(default)]
    pub side: Side,
}

/// A built bump stop.
pub type BumpStop = OneSided<BumpStopLaw>;

/// The stop's tension law.
#[derive(Debug)]
pub struct BumpStopLaw {
    gap: f64,
    k: f64,
    c: f64,
    side: Side,
}

/// JSON Schema of the parameters.
pub fn schema() -> schemars::Schema {
    super::schema_of::<BumpStopParams>()
}

/// Build a `bump_stop` from its parameters.
/// Parse and build from JSON (the unit tests below).
#[cfg(test)]
pub(crate) fn build(
    v: &serde_json::Value,
    name: &str,
    ctx: &BuildCtx,
    path: &str,
) -> Result<Box<dyn Element>, ModelError> {
    super::build_value::<BumpStopParams>(v, name, ctx, path)
}

impl ElementSpec for BumpStopParams {
    fn build(
        &self,
        name: &str,
        ctx: &BuildCtx,
        path: &str,
    ) -> Result<Box<dyn Element>, ModelError> {
        let p = self;
        let gap = non_negative(ctx.file, &format!("{path}.gap"), p.gap)?;
        let k = positive(ctx.file, &format!("{path}.k"), p.k)?;
        let c = non_negative(ctx.file, &format!("{path}.c"), p.c)?;
        let conn = Connector::new(ctx, &p.a, &p.b, &p.direction, name, path)?;
        let law = BumpStopLaw {
            gap,
            k,
            c,
            side: p.side,
        };
        Ok(Box::new(BumpStop { conn, law }))
    }
    fn quantity(&self, field: &str, _index: &[usize]) -> Option<Quantity> {
        super::connector::parameter_quantity(&self.direction, field)
    }
}

impl OneSidedLaw for BumpStopLaw {
    const FLAG: &'static str = "engaged";
    fn flag_description(name: &str) -> String {
        format!("1 while {name} is beyond its clearance, else 0")
    }
    /// Tension, its rate, and whether a stop is engaged.
    fn state(&self, e: f64, ed: f64, edd: f64) -> (f64, f64, bool) {
        let compression = self.side != Side::Extension && e < -self.gap;
        let extension = self.side != Side::Compression && e > self.gap;
        if !compression && !extension {
            return (0.0, 0.0, false);
        }
        let shift = if compression { self.gap } else { -self.gap };
        let t = self.k * (e + shift) + self.c * ed;
        // One-sided: damping cannot make a stop hold the ends while they separate.
        if (compression && t < 0.0) || (extension && t > 0.0) {
            (t, self.k * ed + self.c * edd, true)
        } else {
            (0.0, 0.0, true)
        }
    }
    fn n_indicators(&self) -> usize {
        match self.side {
            Side::Both => 4,
            _ => 2,
        }
    }
    /// Per stop: the clearance left (`e + gap` in compression, `gap - e` in extension) and the
    /// stop's spring-damper tension with the sign it acts with.
    fn indicators(&self, e: f64, ed: f64, out: &mut Vec<f64>) {
        if self.side != Side::Extension {
            out.push(e + self.gap);
            out.push(-(self.k * (e + self.gap) + self.c * ed));
        }
        if self.side != Side::Compression {
            out.push(self.gap - e);
            out.push(self.k * (e - self.gap) + self.c * ed);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::beam::linear_test::*;
    use crate::elements::mass;
    use serde_json::json;

    fn force(s: &dyn Element, e: f64, ed: f64) -> f64 {
        let mut f = vec![0.0];
        s.add_forces(&eval(0.0), &[e], &[ed], &mut f);
        f[0]
    }

    #[test]
    fn clearance_and_sides() {
        let d = dofmap(&[("m", &["z"])]);
        let spec = |side: &str| json!({"b": {"node": "m"}, "direction": "z", "gap": 0.02, "k": 1000.0, "c": 10.0, "side": side});
        let both = make(&d, build, spec("both"));
        let comp = make(&d, build, spec("compression"));
        let ext = make(&d, build, spec("extension"));
        // Inside the clearance: nothing.
        for s in [&both, &comp, &ext] {
            assert_eq!(force(s.as_ref(), 0.019, -5.0), 0.0);
            assert_eq!(force(s.as_ref(), -0.019, 5.0), 0.0);
        }
        // 1 cm past the compression stop, closing at 0.1: T = 1000 (-0.01) + 10 (-0.1) = -11,
        // the force on the body is +11; the rebound-only stop does nothing there.
        assert!((force(both.as_ref(), -0.03, -0.1) - 11.0).abs() < 1e-12);
        assert!((force(comp.as_ref(), -0.03, -0.1) - 11.0).abs() < 1e-12);
        assert_eq!(force(ext.as_ref(), -0.03, -0.1), 0.0);
        // Mirror image in extension.
        assert!((force(both.as_ref(), 0.03, 0.1) + 11.0).abs() < 1e-12);
        assert!((force(ext.as_ref(), 0.03, 0.1) + 11.0).abs() < 1e-12);
        assert_eq!(force(comp.as_ref(), 0.03, 0.1), 0.0);
        // Separating fast: one-sided, no pull.
        assert_eq!(force(both.as_ref(), -0.03, 2.0), 0.0);
    }

    #[test]
    fn undamped_impact_lasts_half_a_period_and_rebounds_elastically() {
        // A mass moving at v0 towards a stop at distance gap: free flight gap / v0, contact for
        // half a period pi sqrt(m / k), free flight back; it leaves at +v0 (energy conserved).
        // Closed form return time to e = 0: 2 gap / v0 + pi sqrt(m / k). Integrated here with
        // classical RK4 at h = 1e-5 s (~1600 steps in contact): RK4's error is O(h^4) away from
        // the two kinks and O(h^3) per kink crossing, far below the 1e-5 relative tolerance.
        let d = dofmap(&[("m", &["z"])]);
        let (m, k, gap, v0) = (2.0, 8.0e4, 0.01, 1.0);
        let els = vec![
            make(&d, mass::build, json!({"node": "m", "mass": m})),
            make(
                &d,
                build,
                json!({"b": {"node": "m"}, "direction": "z", "gap": gap, "k": k, "side": "compression"}),
            ),
        ];
        let acc = |z: f64, v: f64| forces(1, &els, &eval(0.0), &[z], &[v])[0] / m;
        let (mut t, mut z, mut v, h) = (0.0, 0.0, -v0, 1e-5);
        let exact = 2.0 * gap / v0 + std::f64::consts::PI * (m / k).sqrt();
        loop {
            let (k1z, k1v) = (v, acc(z, v));
            let (k2z, k2v) = (v + 0.5 * h * k1v, acc(z + 0.5 * h * k1z, v + 0.5 * h * k1v));
            let (k3z, k3v) = (v + 0.5 * h * k2v, acc(z + 0.5 * h * k2z, v + 0.5 * h * k2v));
            let (k4z, k4v) = (v + h * k3v, acc(z + h * k3z, v + h * k3v));
            let zn = z + h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
            let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            if t > 0.0 && z < 0.0 && zn >= 0.0 {
                // Back at the start: free flight here, so the crossing interpolates linearly.
                let tc = t + h * (-z) / (zn - z);
                assert!(
                    ((tc - exact) / exact).abs() < 1e-5,
                    "return at {tc}, closed form {exact}"
                );
                assert!((vn - v0).abs() < 1e-5, "rebound speed {vn}");
                break;
            }
            (t, z, v) = (t + h, zn, vn);
            assert!(t < 2.0 * exact, "never came back");
        }
    }

    #[test]
    fn errors_name_path_and_value() {
        let d = dofmap(&[("m", &["z"])]);
        let c = ctx(&d);
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "z", "gap": -0.1, "k": 1.0}),
            "s",
            &c,
            "$.elements[4]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[4].gap");
        assert!(e.message.contains("-0.1"), "{e}");
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "z", "gap": 0.1, "k": 1.0, "side": "up"}),
            "s",
            &c,
            "$.elements[4]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[4].side");
        assert!(e.message.contains("up"), "{e}");
        let e = build(
            &json!({"b": {"node": "m"}, "direction": "rz", "gap": 0.1, "k": 1.0}),
            "s",
            &c,
            "$.elements[4]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[4].b.node");
        assert!(e.message.contains("rz"), "{e}");
    }
}
