//! Rigid mass: mass on a node's translations, principal moments of inertia on its rotations,
//! a generalized mass on generalized components. Carries its weight when gravity is on.

use super::{non_negative, BuildCtx, Element, ElementSpec, EvalCtx};
use crate::error::ModelError;
use crate::units::Quantity;
use schemars::JsonSchema;
use serde::Deserialize;

/// Parameters of a `mass` element.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MassParams {
    /// Node carrying the mass.
    pub node: String,
    /// Mass (kg or lbf·s²/in) on x, y, z and on every generalized component of the node.
    pub mass: f64,
    /// Principal moments of inertia [Ixx, Iyy, Izz] about the node's reference point (kg·m² or
    /// lbf·in·s²), on rx, ry, rz. Default zero.
    #[serde(default)]
    pub inertia: [f64; 3],
}

#[derive(Debug)]
pub struct Mass {
    name: String,
    /// (full DOF, diagonal mass).
    diag: Vec<(usize, f64)>,
    /// Full DOF of z (weight acts there), with the translational mass.
    z: Option<(usize, f64)>,
}

pub fn schema() -> schemars::Schema {
    super::schema_of::<MassParams>()
}

/// Parse and build from JSON (the unit tests below).
#[cfg(test)]
pub(crate) fn build(
    v: &serde_json::Value,
    name: &str,
    ctx: &BuildCtx,
    path: &str,
) -> Result<Box<dyn Element>, ModelError> {
    super::build_value::<MassParams>(v, name, ctx, path)
}

impl ElementSpec for MassParams {
    fn build(
        &self,
        name: &str,
        ctx: &BuildCtx,
        path: &str,
    ) -> Result<Box<dyn Element>, ModelError> {
        let p = self;
        let m = non_negative(ctx.file, &format!("{path}.mass"), p.mass)?;
        for (k, &i) in p.inertia.iter().enumerate() {
            non_negative(ctx.file, &format!("{path}.inertia[{k}]"), i)?;
        }
        if m == 0.0 && p.inertia.iter().all(|&i| i == 0.0) {
            return Err(ModelError::new(
                ctx.file,
                format!("{path}.mass"),
                "must be > 0 (or give an inertia), got 0",
            ));
        }
        let node = ctx.node(&p.node, &format!("{path}.node"))?;
        let mut diag = Vec::new();
        let mut z = None;
        for (k, c) in node.components.iter().enumerate() {
            let i = node.first + k;
            let value = match c.as_str() {
                "rx" => p.inertia[0],
                "ry" => p.inertia[1],
                "rz" => p.inertia[2],
                _ => m,
            };
            if c == "z" {
                z = Some((i, m));
            }
            if value > 0.0 {
                diag.push((i, value));
            }
        }
        Ok(Box::new(Mass {
            name: name.to_string(),
            diag,
            z,
        }))
    }
    fn quantity(&self, field: &str, _index: &[usize]) -> Option<Quantity> {
        match field {
            "mass" => Some(Quantity::Mass),
            "inertia" => Some(Quantity::Inertia),
            _ => None,
        }
    }
}

impl Element for Mass {
    fn name(&self) -> &str {
        &self.name
    }
    fn dofs(&self) -> Vec<usize> {
        self.diag.iter().map(|d| d.0).collect()
    }
    fn mass(&self, out: &mut Vec<(usize, usize, f64)>) {
        out.extend(self.diag.iter().map(|&(i, m)| (i, i, m)));
    }
    fn add_forces(&self, ctx: &EvalCtx, _y: &[f64], _yd: &[f64], f: &mut [f64]) {
        if let Some((i, m)) = self.z {
            f[i] -= m * ctx.gravity;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::beam::linear_test::*;
    use serde_json::json;

    #[test]
    fn mass_matrix_is_the_mass_on_translations_and_the_inertia_on_rotations() {
        // A node with every kind of component: M = diag(m, m, m, Ixx, Iyy, Izz, m).
        let d = dofmap(&[("body", &["x", "y", "z", "rx", "ry", "rz", "q1"])]);
        let (m, i) = (120.0, [3.0, 5.5, 7.25]);
        let el = make(&d, build, json!({"node": "body", "mass": m, "inertia": i}));
        let mm = mass(7, std::slice::from_ref(&el));
        let want = [m, m, m, i[0], i[1], i[2], m];
        for r in 0..7 {
            for c in 0..7 {
                let w = if r == c { want[r] } else { 0.0 };
                assert_eq!(mm[(r, c)], w, "M[{r}][{c}]");
            }
        }
        let (k, dm) = stiffness_damping(7, std::slice::from_ref(&el), &eval(0.0));
        assert!(k.iter().chain(dm.iter()).all(|&v| v == 0.0));
    }

    #[test]
    fn weight_gives_free_fall_at_g_on_z_only() {
        // Free fall: z'' = F/m = -g whatever the mass; no weight on x, y or the rotations.
        let d = dofmap(&[("body", &["x", "z", "ry"])]);
        let g = 9.80665;
        for m in [0.5, 1200.0] {
            let el = make(
                &d,
                build,
                json!({"node": "body", "mass": m, "inertia": [0.0, 2.0, 0.0]}),
            );
            let c = EvalCtx {
                t: 0.0,
                speed: 0.0,
                gravity: g,
            };
            let f = forces(3, std::slice::from_ref(&el), &c, &[0.0; 3], &[0.0; 3]);
            assert_eq!(f[0], 0.0);
            assert!((f[1] / m + g).abs() < 1e-14 * g, "{}", f[1] / m);
            assert_eq!(f[2], 0.0);
        }
    }

    #[test]
    fn body_on_two_springs_bounces_at_sqrt_2k_over_m_and_pitches_at_sqrt_2k_a2_over_iyy() {
        // Springs k at x = +-a under a body (z, ry): uncoupled bounce sqrt(2k/m) and pitch
        // sqrt(2 k a^2 / Iyy).
        let d = dofmap(&[("body", &["z", "ry"])]);
        let (m, iyy, k, a): (f64, f64, f64, f64) = (900.0, 1400.0, 3.0e4, 1.2);
        let spring = |x: f64| {
            make(
                &d,
                crate::elements::spring::build,
                json!({"b": {"node": "body", "offset": [x, 0.0, 0.0]}, "direction": "z", "k": k}),
            )
        };
        let els = vec![
            make(
                &d,
                build,
                json!({"node": "body", "mass": m, "inertia": [0.0, iyy, 0.0]}),
            ),
            spring(a),
            spring(-a),
        ];
        let (kk, _) = stiffness_damping(2, &els, &eval(0.0));
        let mut want = [(2.0 * k / m).sqrt(), (2.0 * k * a * a / iyy).sqrt()];
        want.sort_by(|x, y| x.partial_cmp(y).unwrap());
        let w = omegas(&kk, &mass(2, &els));
        for (got, want) in w.iter().zip(want) {
            assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
        }
    }

    #[test]
    fn bad_mass_names_path_and_value() {
        let d = dofmap(&[("body", &["z", "ry"])]);
        let e = build(
            &json!({"node": "body", "mass": 0.0}),
            "m",
            &ctx(&d),
            "$.elements[1]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[1].mass");
        let e = build(
            &json!({"node": "body", "mass": -16.4}),
            "m",
            &ctx(&d),
            "$.elements[1]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[1].mass");
        assert!(e.message.contains("-16.4"), "{e}");
        let v = json!({"node": "body", "mass": 1.0, "inertia": [0.0, -2.0, 0.0]});
        let e = build(&v, "m", &ctx(&d), "$.elements[1]").unwrap_err();
        assert_eq!(e.path, "$.elements[1].inertia[1]");
        let e = build(
            &json!({"node": "nope", "mass": 1.0}),
            "m",
            &ctx(&d),
            "$.elements[1]",
        )
        .unwrap_err();
        assert_eq!(e.path, "$.elements[1].node");
    }
}
