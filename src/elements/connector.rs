//! Attachment points and the linear functional `e = u_b - u_a` along one direction.
//!
//! A point at offset r from a body's reference point moves, for small rotations theta, by
//! `u_P = u + theta x r` (the small-angle lever arm). Along direction x, y or z that is a linear
//! functional of the node's DOFs; along a rotation (rx, ry, rz) or a generalized component it is
//! the component itself. Springs, dampers, contacts, bump stops and actuators all act through it:
//! with tension T along the connector, the generalized forces are `-T * grad(e)`.

use super::{BuildCtx, ChannelSpec, Element, EvalCtx, Point};
use crate::error::ModelError;
use crate::units::Quantity;

/// A sparse linear functional over full DOFs: `sum w_i Y_i`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Lin {
    pub terms: Vec<(usize, f64)>,
}

impl Lin {
    #[inline]
    pub fn eval(&self, y: &[f64]) -> f64 {
        self.terms.iter().map(|&(i, w)| w * y[i]).sum()
    }
    /// `(eval(y), eval(yd))` in one pass over the terms (the same sums, bit for bit).
    #[inline]
    pub fn eval2(&self, y: &[f64], yd: &[f64]) -> (f64, f64) {
        // -0, as `Iterator::sum` starts.
        let (mut a, mut b) = (-0.0, -0.0);
        for &(i, w) in &self.terms {
            a += w * y[i];
            b += w * yd[i];
        }
        (a, b)
    }
    /// `f += s * grad`.
    #[inline]
    pub fn scatter(&self, s: f64, f: &mut [f64]) {
        for &(i, w) in &self.terms {
            f[i] += s * w;
        }
    }
    pub fn dofs(&self) -> Vec<usize> {
        self.terms.iter().map(|&(i, _)| i).collect()
    }
    fn add(&mut self, i: usize, w: f64) {
        if w == 0.0 {
            return;
        }
        if let Some(t) = self.terms.iter_mut().find(|t| t.0 == i) {
            t.1 += w;
        } else {
            self.terms.push((i, w));
        }
    }
}

/// The displacement of `p` along `direction` as a functional of the node's DOFs.
pub fn point_functional(
    ctx: &BuildCtx,
    p: &Point,
    direction: &str,
    path: &str,
) -> Result<Lin, ModelError> {
    let node = ctx.node(&p.node, &format!("{path}.node"))?;
    for (k, v) in p.offset.iter().enumerate() {
        if !v.is_finite() {
            return Err(ModelError::new(
                ctx.file,
                format!("{path}.offset[{k}]"),
                format!("must be finite, got {v}"),
            ));
        }
    }
    let [rx, ry, rz] = p.offset;
    let comp = |c: &str| ctx.dofs.index(&p.node, c);
    let mut lin = Lin::default();
    // u_P = u + theta x r, component by component.
    let arms: &[(&str, f64)] = match direction {
        "x" => &[("x", 1.0), ("ry", rz), ("rz", -ry)],
        "y" => &[("y", 1.0), ("rz", rx), ("rx", -rz)],
        "z" => &[("z", 1.0), ("rx", ry), ("ry", -rx)],
        _ => &[],
    };
    if arms.is_empty() {
        match comp(direction) {
            Some(i) => lin.add(i, 1.0),
            None => {
                return Err(ModelError::new(
                    ctx.file,
                    format!("{path}.node"),
                    format!(
                        "node \"{}\" has no component \"{direction}\" (it has {})",
                        p.node,
                        node.components.join(", ")
                    ),
                ))
            }
        }
    } else {
        for &(c, w) in arms {
            if let Some(i) = comp(c) {
                lin.add(i, w);
            }
        }
        if lin.terms.is_empty() {
            return Err(ModelError::new(
                ctx.file,
                format!("{path}.node"),
                format!(
                    "node \"{}\" (components {}) cannot move a point along {direction}: it has neither {direction} nor a rotation with a lever arm",
                    p.node,
                    node.components.join(", ")
                ),
            ));
        }
    }
    Ok(lin)
}

/// `e = u_b - u_a` along the direction (extension positive).
pub fn extension(
    ctx: &BuildCtx,
    a: &Option<Point>,
    b: &Option<Point>,
    direction: &str,
    path: &str,
) -> Result<Lin, ModelError> {
    if a.is_none() && b.is_none() {
        return Err(ModelError::new(
            ctx.file,
            path,
            "both ends are ground: give \"a\", \"b\" or both",
        ));
    }
    let mut lin = Lin::default();
    if let Some(pb) = b {
        for (i, w) in point_functional(ctx, pb, direction, &format!("{path}.b"))?.terms {
            lin.add(i, w);
        }
    }
    if let Some(pa) = a {
        for (i, w) in point_functional(ctx, pa, direction, &format!("{path}.a"))?.terms {
            lin.add(i, -w);
        }
    }
    Ok(lin)
}

/// The quantity of a two-ended element's parameter `field` along `direction` (rx, ry, rz
/// torsional, else translational): the attachment points' offsets, k, c, preloads and gaps.
pub fn parameter_quantity(direction: &str, field: &str) -> Option<Quantity> {
    use Quantity::*;
    let rot = crate::dofs::is_rotation(direction);
    let pick = |lin, ang| Some(if rot { ang } else { lin });
    match field {
        "a" | "b" => Some(Length),
        "k" => pick(Stiffness, RotationalStiffness),
        "c" => pick(Damping, RotationalDamping),
        "preload" | "static_load" => pick(Force, Moment),
        "gap" => pick(Length, Angle),
        _ => None,
    }
}

/// What every two-ended element (spring, damper, contact, bump stop, nonlinear spring and
/// damper) holds besides its own parameters: its name, its extension `e` and whether it acts in
/// torsion, which changes only the quantities of its channels.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub name: String,
    pub e: Lin,
    pub torsional: bool,
}

/// The motion channel an element reports after its `force`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// `deflection`: e and e'.
    Deflection,
    /// `velocity`: e' and e'' (for elements driven by the rate alone).
    Velocity,
}

impl Connector {
    /// The element `name` between `a` and `b` along `direction`; errors as [`extension`].
    pub fn new(
        ctx: &BuildCtx,
        a: &Option<Point>,
        b: &Option<Point>,
        direction: &str,
        name: &str,
        path: &str,
    ) -> Result<Connector, ModelError> {
        Ok(Connector {
            name: name.to_string(),
            e: extension(ctx, a, b, direction, path)?,
            torsional: crate::dofs::is_rotation(direction),
        })
    }

    /// `(e, e', e'')` at `(Y, Y', Y'')`.
    #[inline]
    pub fn eval3(&self, y: &[f64], yd: &[f64], ydd: &[f64]) -> (f64, f64, f64) {
        (self.e.eval(y), self.e.eval(yd), self.e.eval(ydd))
    }

    pub fn force_quantity(&self) -> Quantity {
        if self.torsional {
            Quantity::Moment
        } else {
            Quantity::Force
        }
    }

    pub fn deflection_quantity(&self) -> Quantity {
        if self.torsional {
            Quantity::Angle
        } else {
            Quantity::Length
        }
    }

    pub fn velocity_quantity(&self) -> Quantity {
        if self.torsional {
            Quantity::AngularVelocity
        } else {
            Quantity::Velocity
        }
    }

    /// `force` with the element's own description, then the `motion` channel if any. The
    /// descriptions end up in FMU model descriptions, so each element keeps its wording; an
    /// element with more channels pushes them after these.
    pub fn channels(&self, force_description: String, motion: Option<Motion>) -> Vec<ChannelSpec> {
        let mut out = vec![ChannelSpec {
            suffix: "force".into(),
            quantity: self.force_quantity(),
            description: force_description,
        }];
        match motion {
            Some(Motion::Deflection) => out.push(ChannelSpec {
                suffix: "deflection".into(),
                quantity: self.deflection_quantity(),
                description: format!("extension of {}", self.name),
            }),
            Some(Motion::Velocity) => out.push(ChannelSpec {
                suffix: "velocity".into(),
                quantity: self.velocity_quantity(),
                description: format!("extension rate of {}", self.name),
            }),
            None => {}
        }
        out
    }
}

/// The law of a one-sided element (contact, bump stop): tension T, its rate and whether the law
/// is active at `(e, e', e'')`. T is zero while the ends are apart or inside a clearance.
pub trait OneSidedLaw: Send + Sync + std::fmt::Debug {
    /// Suffix of the 0/1 channel saying whether the law is active.
    const FLAG: &'static str;
    /// Description of that channel for the element `name`.
    fn flag_description(name: &str) -> String;
    fn state(&self, e: f64, ed: f64, edd: f64) -> (f64, f64, bool);
    /// How many switching functions [`OneSidedLaw::indicators`] pushes.
    fn n_indicators(&self) -> usize;
    /// Switching functions at `(e, e')`: each changes sign where the law's tension jumps or
    /// starts or stops acting (the gap closing, the tension of the spring-damper crossing 0).
    fn indicators(&self, e: f64, ed: f64, out: &mut Vec<f64>);
}

/// A one-sided element: the elements differ only in their law, so they share this one impl.
#[derive(Debug)]
pub struct OneSided<L> {
    pub conn: Connector,
    pub law: L,
}

impl<L: OneSidedLaw> Element for OneSided<L> {
    fn name(&self) -> &str {
        &self.conn.name
    }
    fn dofs(&self) -> Vec<usize> {
        self.conn.e.dofs()
    }
    fn add_forces(&self, _ctx: &EvalCtx, y: &[f64], yd: &[f64], f: &mut [f64]) {
        let e = &self.conn.e;
        let (ey, eyd) = e.eval2(y, yd);
        let (t, _, _) = self.law.state(ey, eyd, 0.0);
        if t != 0.0 {
            e.scatter(-t, f);
        }
    }
    fn channels(&self) -> Vec<ChannelSpec> {
        let name = &self.conn.name;
        let desc = format!("tension in {name} (negative in compression)");
        let mut out = self.conn.channels(desc, Some(Motion::Deflection));
        out.push(ChannelSpec {
            suffix: L::FLAG.into(),
            quantity: Quantity::Dimensionless,
            description: L::flag_description(name),
        });
        out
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
        let (t, td, active) = self.law.state(e, ed, edd);
        out.push((t, td));
        out.push((e, ed));
        out.push((if active { 1.0 } else { 0.0 }, 0.0));
    }
    fn n_event_indicators(&self) -> usize {
        self.law.n_indicators()
    }
    fn event_indicators(&self, _ctx: &EvalCtx, y: &[f64], yd: &[f64], out: &mut Vec<f64>) {
        let (e, ed) = self.conn.e.eval2(y, yd);
        self.law.indicators(e, ed, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::beam::linear_test::*;

    #[test]
    fn connector_channels_follow_the_direction() {
        let d = dofmap(&[("m", &["z", "rz"])]);
        let c = ctx(&d);
        let b = Some(Point {
            node: "m".into(),
            offset: [0.0; 3],
        });
        let lin = Connector::new(&c, &None, &b, "z", "s", "$.elements[0]").unwrap();
        let rot = Connector::new(&c, &None, &b, "rz", "s", "$.elements[0]").unwrap();
        assert!(!lin.torsional && rot.torsional);
        let specs = |k: &Connector, m| {
            k.channels("f".into(), m)
                .into_iter()
                .map(|s| (s.suffix, s.quantity))
                .collect::<Vec<_>>()
        };
        use Quantity::*;
        let f = |s: &str, q| (s.to_string(), q);
        assert_eq!(specs(&lin, None), vec![f("force", Force)]);
        assert_eq!(
            specs(&lin, Some(Motion::Deflection)),
            vec![f("force", Force), f("deflection", Length)]
        );
        assert_eq!(
            specs(&rot, Some(Motion::Deflection)),
            vec![f("force", Moment), f("deflection", Angle)]
        );
        assert_eq!(
            specs(&rot, Some(Motion::Velocity)),
            vec![f("force", Moment), f("velocity", AngularVelocity)]
        );
        // e = rz of m: the three evaluations are of Y, Y' and Y''.
        assert_eq!(
            rot.eval3(&[1.0, 2.0], &[3.0, 4.0], &[5.0, 6.0]),
            (2.0, 4.0, 6.0)
        );
        let e = Connector::new(&c, &None, &None, "z", "s", "$.elements[5]").unwrap_err();
        assert_eq!(e.path, "$.elements[5]");
    }
}
