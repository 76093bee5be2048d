//! Rigid mass: mass on a node's translations, principal moments of inertia on its rotations,
//! a generalized mass on generalized components. Carries its weight when gravity is on.
//!
//! On a curved track (the model's `track` section) the node's x, y, z, rx, rz are in the track
//! frame at the body's `position` along the line, and the body carries the frame's motion as
//! d'Alembert loads (exact in the cant angle, for a body at rest in the frame; Coriolis terms of
//! its motion relative to the frame and its lateral offset from the centre line are neglected):
//! lateral `m (g sin φ - v² κ cos φ)`, normal `-m (g cos φ + v² κ sin φ)`, yaw
//! `-Izz (v' κ + v² κ')`, roll `Ixx v' φ'` (the track plane rolls by -φ), and longitudinal
//! `-m v'` whenever the speed varies. Without a track the weight alone, as in the paper.

use super::{non_negative, BuildCtx, ChannelSpec, Element, ElementSpec, EvalCtx};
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
    /// Position of the body's reference point ahead of the frame's origin along the line
    /// (length unit), where it reads the curved track. Default 0.
    #[serde(default)]
    pub position: f64,
}

#[derive(Debug)]
pub struct Mass {
    name: String,
    /// (full DOF, diagonal mass).
    diag: Vec<(usize, f64)>,
    /// Full DOF of z (weight acts there), with the translational mass.
    z: Option<(usize, f64)>,
    /// The track frame's loads, when the model has a curved track (and the frame's
    /// longitudinal acceleration on x whatever the track).
    frame: Frame,
}

/// What the frame's motion acts on: full DOFs of x, y, rx, rz with their mass or inertia.
#[derive(Debug, Default)]
struct Frame {
    on_track: bool,
    position: f64,
    x: Option<(usize, f64)>,
    y: Option<(usize, f64)>,
    rx: Option<(usize, f64)>,
    rz: Option<(usize, f64)>,
    /// Rail spacing over standard gravity: the cant deficiency (height) per unit of
    /// uncompensated acceleration.
    deficiency_per_acc: f64,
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
        let mut frame = Frame {
            on_track: ctx.track.is_some(),
            position: super::finite(ctx.file, &format!("{path}.position"), p.position)?,
            deficiency_per_acc: ctx.track.map_or(0.0, |t| t.rail_spacing()) / ctx.units.gravity(),
            ..Frame::default()
        };
        for (k, c) in node.components.iter().enumerate() {
            let i = node.first + k;
            let value = match c.as_str() {
                "rx" => p.inertia[0],
                "ry" => p.inertia[1],
                "rz" => p.inertia[2],
                _ => m,
            };
            match c.as_str() {
                "z" => z = Some((i, m)),
                "x" => frame.x = Some((i, m)),
                "y" => frame.y = Some((i, m)),
                "rx" => frame.rx = Some((i, value)),
                "rz" => frame.rz = Some((i, value)),
                _ => {}
            }
            if value > 0.0 {
                diag.push((i, value));
            }
        }
        Ok(Box::new(Mass {
            name: name.to_string(),
            diag,
            z,
            frame,
        }))
    }
    fn quantity(&self, field: &str, _index: &[usize]) -> Option<Quantity> {
        match field {
            "mass" => Some(Quantity::Mass),
            "inertia" => Some(Quantity::Inertia),
            "position" => Some(Quantity::Length),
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
        let fr = &self.frame;
        if ctx.accel != 0.0 {
            if let Some((i, m)) = fr.x {
                f[i] -= m * ctx.accel;
            }
        }
        let Some(track) = ctx.track.filter(|_| fr.on_track) else {
            if let Some((i, m)) = self.z {
                f[i] -= m * ctx.gravity;
            }
            return;
        };
        let [k, dk, phi, dphi] = track.local(ctx.s + fr.position);
        let (v, a, g) = (ctx.speed, ctx.accel, ctx.gravity);
        let (sn, cs) = phi.sin_cos();
        let v2k = v * v * k;
        if let Some((i, m)) = fr.y {
            f[i] += m * (g * sn - v2k * cs);
        }
        if let Some((i, m)) = self.z {
            f[i] -= m * (g * cs + v2k * sn);
        }
        if let Some((i, inertia)) = fr.rz {
            f[i] -= inertia * (a * k + v * v * dk);
        }
        if let Some((i, inertia)) = fr.rx {
            f[i] += inertia * a * dphi;
        }
    }
    fn linear(&self, gravity: f64, steady: bool) -> Option<super::LinearForce> {
        // Off a curved track at constant speed only the weight acts (see `add_forces`).
        if !steady {
            return None;
        }
        let mut out = super::LinearForce::default();
        if let Some((i, m)) = self.z {
            out.f0.push((i, -m * gravity));
        }
        Some(out)
    }
    fn channels(&self) -> Vec<ChannelSpec> {
        if !self.frame.on_track {
            return Vec::new();
        }
        vec![
            ChannelSpec {
                suffix: "lateral_acc".into(),
                quantity: Quantity::Acceleration,
                description: format!(
                    "uncompensated lateral acceleration in the track plane at {} (v² κ cos φ - g sin φ, +y left)",
                    self.name
                ),
            },
            ChannelSpec {
                suffix: "cant_deficiency".into(),
                quantity: Quantity::Length,
                description: format!(
                    "cant deficiency at {}: rail spacing × lateral_acc / standard g",
                    self.name
                ),
            },
        ]
    }
    fn channel_values(
        &self,
        ctx: &EvalCtx,
        _y: &[f64],
        _yd: &[f64],
        _ydd: &[f64],
        out: &mut Vec<(f64, f64)>,
    ) {
        if !self.frame.on_track {
            return;
        }
        let [k, _, phi, _] = ctx.curvature_at(self.frame.position);
        let acc = crate::track::uncompensated_acc(ctx.speed, k, phi, ctx.gravity);
        out.push((acc, f64::NAN));
        out.push((acc * self.frame.deficiency_per_acc, f64::NAN));
    }
    fn track_positions(&self) -> Vec<f64> {
        if self.frame.on_track {
            vec![self.frame.position]
        } else {
            Vec::new()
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
                ..Default::default()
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
