//! Assembly: from a validated [`Model`] to a [`System`] (paper section III: eqs. 6, 9, 10, 11).

use super::*;
use crate::elements::connector::{extension, point_functional};
use crate::elements::{BuildCtx, Point};
use crate::error::ModelError;
use crate::guideway::PlacedSpan;
use crate::model::{Constraint, FmiInput, Model, Roughness};
use std::collections::HashMap;
use std::path::Path;

/// Where a constrained DOF gets its value from, before resolution.
enum Def<'a> {
    Linear(&'a [crate::model::Term], f64, String),
    Prim(Prim),
}

impl System {
    /// Assemble `model` (read from `file`, data files relative to `base_dir`).
    pub fn build(model: &Model, base_dir: &Path, file: &str) -> Result<System, ModelError> {
        let dofs = DofMap::new(&model.nodes, file)?;
        let ctx = BuildCtx {
            dofs: &dofs,
            units: model.units,
            file,
        };
        let opt = &model.options;
        let motion = Motion { speed: opt.speed };
        if !opt.speed.is_finite() {
            return Err(ModelError::new(
                file,
                "$.options.speed",
                format!("must be finite, got {}", opt.speed),
            ));
        }

        // Elements (eq. 9: M = sum C_i^T m_i C_i, kept as index triplets).
        let (elements, names) = build_elements(model, &ctx)?;
        let mut mass_terms = Vec::new();
        for e in &elements {
            e.mass(&mut mass_terms);
        }
        // Inputs are numbered in fmi-section order.
        let fmi_inputs: &[FmiInput] = model
            .fmi
            .as_ref()
            .map(|f| f.inputs.as_slice())
            .unwrap_or(&[]);

        // Profiles.
        let mut profiles = Vec::new();
        let mut pnames: HashMap<String, usize> = HashMap::new();
        for (k, r) in model.roughness.iter().enumerate() {
            let path = format!("$.roughness[{k}]");
            let input = match r {
                Roughness::Input { name } => fmi_inputs
                    .iter()
                    .position(
                        |i| matches!(i, FmiInput::Roughness { roughness, .. } if roughness == name),
                    )
                    .unwrap_or(usize::MAX),
                _ => usize::MAX,
            };
            let per_metre =
                1.0 / crate::units::unit_of(model.units, crate::units::Quantity::Length).factor;
            let p = Profile::new(r, input, per_metre, base_dir, file, &path)?;
            if pnames.insert(r.name().to_string(), k).is_some() {
                return Err(ModelError::new(
                    file,
                    format!("{path}.name"),
                    format!("duplicate roughness name \"{}\"", r.name()),
                ));
            }
            profiles.push(p);
        }
        let profile = |name: &str, path: &str| -> Result<usize, ModelError> {
            pnames.get(name).copied().ok_or_else(|| {
                ModelError::new(file, path, format!("unknown roughness function \"{name}\""))
            })
        };

        // Constraint definitions per full DOF.
        let mut defs: Vec<Option<Def>> = (0..dofs.len()).map(|_| None).collect();
        let mut contacts = Vec::new();
        let mut funcs = Vec::new();
        let mut line_index: HashMap<&str, usize> = HashMap::new();
        for (k, g) in model.guideways.iter().enumerate() {
            line_index.insert(g.name.as_str(), k);
        }
        fn set_def<'a>(
            defs: &mut [Option<Def<'a>>],
            i: usize,
            d: Def<'a>,
            dofs: &DofMap,
            file: &str,
            path: &str,
        ) -> Result<(), ModelError> {
            if defs[i].is_some() {
                return Err(ModelError::new(
                    file,
                    path,
                    format!("DOF \"{}\" is constrained twice", dofs.name(i)),
                ));
            }
            defs[i] = Some(d);
            Ok(())
        }
        for (k, c) in model.constraints.iter().enumerate() {
            let path = format!("$.constraints[{k}]");
            match c {
                Constraint::Linear { dof, terms, offset } => {
                    let i = dofs.resolve(dof, file, &format!("{path}.dof"))?;
                    for (t, term) in terms.iter().enumerate() {
                        dofs.resolve(&term.dof, file, &format!("{path}.terms[{t}].dof"))?;
                        crate::elements::finite(
                            file,
                            &format!("{path}.terms[{t}].coef"),
                            term.coef,
                        )?;
                    }
                    set_def(
                        &mut defs,
                        i,
                        Def::Linear(terms, *offset, path.clone()),
                        &dofs,
                        file,
                        &format!("{path}.dof"),
                    )?;
                }
                Constraint::Prescribed {
                    dof,
                    function,
                    x0,
                    scale,
                } => {
                    let i = dofs.resolve(dof, file, &format!("{path}.dof"))?;
                    let p = profile(function, &format!("{path}.function"))?;
                    funcs.push(Func {
                        profile: p,
                        x0: *x0,
                        scale: *scale,
                    });
                    set_def(
                        &mut defs,
                        i,
                        Def::Prim(Prim::Func(funcs.len() - 1)),
                        &dofs,
                        file,
                        &format!("{path}.dof"),
                    )?;
                }
                Constraint::Guideway {
                    dof,
                    guideway,
                    x0,
                    roughness,
                } => {
                    let i = dofs.resolve(dof, file, &format!("{path}.dof"))?;
                    let line = *line_index.get(guideway.as_str()).ok_or_else(|| {
                        ModelError::new(
                            file,
                            format!("{path}.guideway"),
                            format!("unknown guideway \"{guideway}\""),
                        )
                    })?;
                    let mut rough = Vec::new();
                    if let Some(r) = &model.guideways[line].roughness {
                        rough.push(profile(r, &format!("$.guideways[{line}].roughness"))?);
                    }
                    if let Some(r) = roughness {
                        rough.push(profile(r, &format!("{path}.roughness"))?);
                    }
                    contacts.push(Contact {
                        name: dof.clone(),
                        line,
                        x0: *x0,
                        roughness: rough,
                    });
                    set_def(
                        &mut defs,
                        i,
                        Def::Prim(Prim::Contact(contacts.len() - 1)),
                        &dofs,
                        file,
                        &format!("{path}.dof"),
                    )?;
                }
            }
        }
        for (k, inp) in fmi_inputs.iter().enumerate() {
            if let FmiInput::Displacement { dof, .. } = inp {
                let path = format!("$.fmi.inputs[{k}].dof");
                let i = dofs.resolve(dof, file, &path)?;
                set_def(&mut defs, i, Def::Prim(Prim::Input(k)), &dofs, file, &path)?;
            }
        }

        // Independent DOFs, in file order.
        let mut free = Vec::new();
        let mut resolved: Vec<Option<Vec<(Prim, f64)>>> = vec![None; dofs.len()];
        for i in 0..dofs.len() {
            match &defs[i] {
                None => {
                    resolved[i] = Some(vec![(Prim::Free(free.len()), 1.0)]);
                    free.push(i);
                }
                Some(Def::Prim(p)) => resolved[i] = Some(vec![(*p, 1.0)]),
                Some(Def::Linear(..)) => {}
            }
        }
        // Linear constraints may refer to other constrained DOFs: resolve depth first.
        fn resolve(
            i: usize,
            defs: &[Option<Def>],
            resolved: &mut Vec<Option<Vec<(Prim, f64)>>>,
            visiting: &mut Vec<bool>,
            dofs: &DofMap,
            file: &str,
        ) -> Result<Vec<(Prim, f64)>, ModelError> {
            if let Some(r) = &resolved[i] {
                return Ok(r.clone());
            }
            let Some(Def::Linear(terms, offset, path)) = &defs[i] else {
                return Err(ModelError::new(
                    file,
                    "$.constraints",
                    format!("internal: DOF \"{}\" has no expansion", dofs.name(i)),
                ));
            };
            if visiting[i] {
                return Err(ModelError::new(
                    file,
                    path.as_str(),
                    format!("circular linear constraints through \"{}\"", dofs.name(i)),
                ));
            }
            visiting[i] = true;
            let mut out: Vec<(Prim, f64)> = Vec::new();
            for term in terms.iter() {
                let j = dofs.lookup(&term.dof).unwrap_or(0);
                for (p, w) in resolve(j, defs, resolved, visiting, dofs, file)? {
                    match out.iter_mut().find(|e| e.0 == p) {
                        Some(e) => e.1 += term.coef * w,
                        None => out.push((p, term.coef * w)),
                    }
                }
            }
            if *offset != 0.0 {
                out.push((Prim::One, *offset));
            }
            visiting[i] = false;
            resolved[i] = Some(out.clone());
            Ok(out)
        }
        let mut visiting = vec![false; dofs.len()];
        for i in 0..dofs.len() {
            if resolved[i].is_none() {
                resolve(i, &defs, &mut resolved, &mut visiting, &dofs, file)?;
            }
        }
        let mut exp_start = vec![0];
        let mut exp = Vec::new();
        for r in resolved {
            exp.extend(r.unwrap_or_default());
            exp_start.push(exp.len());
        }

        // Guideway lines: spans by element name, placed end to end. Modal DOFs must be free.
        let free_of = |i: usize| -> Option<usize> {
            match &exp[exp_start[i]..exp_start[i + 1]] {
                [(Prim::Free(j), w)] if *w == 1.0 => Some(*j),
                _ => None,
            }
        };
        let mut lines = Vec::new();
        for (k, g) in model.guideways.iter().enumerate() {
            let path = format!("$.guideways[{k}]");
            let mut x = crate::elements::finite(file, &format!("{path}.start"), g.start)?;
            let mut spans = Vec::new();
            for (s, sname) in g.spans.iter().enumerate() {
                let sp = format!("{path}.spans[{s}]");
                let ei = *names.get(sname).ok_or_else(|| {
                    ModelError::new(file, &sp, format!("unknown span element \"{sname}\""))
                })?;
                let info = elements[ei].span().ok_or_else(|| {
                    ModelError::new(file, &sp, format!("element \"{sname}\" is not a span"))
                })?;
                let mut modes = Vec::new();
                for &m in &info.modes {
                    modes.push(free_of(m).ok_or_else(|| {
                        ModelError::new(
                            file,
                            &sp,
                            format!(
                                "modal DOF \"{}\" of span \"{sname}\" must not be constrained",
                                dofs.name(m)
                            ),
                        )
                    })?);
                }
                spans.push(PlacedSpan {
                    x0: x,
                    length: info.length,
                    modes,
                });
                x += info.length;
            }
            if g.spans.is_empty() {
                return Err(ModelError::new(
                    file,
                    format!("{path}.spans"),
                    "a guideway needs at least one span",
                ));
            }
            let roughness = match &g.roughness {
                Some(r) => Some(profile(r, &format!("{path}.roughness"))?),
                None => None,
            };
            lines.push(Line {
                name: g.name.clone(),
                spans,
                roughness,
            });
        }

        // A mass may not ride on a profile without a second derivative: refused when the DOF is
        // prescribed by it directly; through a linear constraint (problem 1's steering linkage
        // reading a wall table), the inertia impulses at the table's kinks are neglected, with a
        // warning.
        let mut varying_terms = Vec::new();
        let mut warnings = Vec::new();
        for (k, &(i, j, _)) in mass_terms.iter().enumerate() {
            let mut varying = false;
            for d in [i, j] {
                let terms = &exp[exp_start[d]..exp_start[d + 1]];
                for &(p, _) in terms {
                    let kinked = match p {
                        Prim::Func(f) => !profiles[funcs[f].profile].is_smooth(),
                        Prim::Input(_) => true,
                        Prim::Contact(c) => {
                            varying = true;
                            contacts[c]
                                .roughness
                                .iter()
                                .any(|&r| !profiles[r].is_smooth())
                        }
                        _ => false,
                    };
                    if !kinked {
                        continue;
                    }
                    let direct = terms.len() == 1;
                    let msg = format!(
                        "DOF \"{}\" carries mass but follows a piecewise-linear profile or an input, which has no second derivative",
                        dofs.name(d)
                    );
                    if direct {
                        return Err(ModelError::new(
                            file,
                            "$.constraints",
                            format!("{msg}; put the mass on an independent DOF connected through a spring (a massless contact point)"),
                        ));
                    }
                    let w = format!("{msg} (through a linear constraint): its inertia impulses at the profile's kinks are neglected");
                    if !warnings.contains(&w) {
                        warnings.push(w);
                    }
                }
            }
            if varying {
                varying_terms.push(k);
            }
        }

        // External forces.
        let mut forces = Vec::new();
        for (k, f) in model.forces.iter().enumerate() {
            let path = format!("$.forces[{k}]");
            let lin = point_functional(
                &ctx,
                &Point {
                    node: f.node.clone(),
                    offset: f.offset,
                },
                &f.direction,
                &path,
            )?;
            let history = TimeFn::new(&f.history, base_dir, file, &format!("{path}.history"))?;
            forces.push(ExtForce { lin, history });
        }
        let mut input_forces = Vec::new();
        for (k, inp) in fmi_inputs.iter().enumerate() {
            let path = format!("$.fmi.inputs[{k}]");
            match inp {
                FmiInput::Force {
                    node,
                    direction,
                    offset,
                    ..
                } => {
                    let lin = point_functional(
                        &ctx,
                        &Point {
                            node: node.clone(),
                            offset: *offset,
                        },
                        direction,
                        &path,
                    )?;
                    input_forces.push(InputForce { input: k, lin });
                }
                FmiInput::Actuator {
                    a, b, direction, ..
                } => {
                    // Pushing the ends apart is a negative tension: F = -T grad(e) = u grad(e).
                    let lin = extension(&ctx, a, b, direction, &path)?;
                    input_forces.push(InputForce { input: k, lin });
                }
                FmiInput::Roughness { roughness, .. } => {
                    let p = profile(roughness, &format!("{path}.roughness"))?;
                    if !matches!(profiles[p], Profile::Input(_)) {
                        return Err(ModelError::new(
                            file,
                            format!("{path}.roughness"),
                            format!("roughness \"{roughness}\" must have type \"input\""),
                        ));
                    }
                }
                FmiInput::Displacement { .. } => {}
            }
        }

        // Known events: support crossings of every contact, breakpoints of tables and bumps.
        let mut events = Vec::new();
        for c in &contacts {
            for xs in lines[c.line].supports() {
                events.extend(motion.passing_time(c.x0, xs));
            }
            for &r in &c.roughness {
                push_profile_events(&profiles[r], c.x0, &motion, &mut events);
            }
        }
        for f in &funcs {
            push_profile_events(&profiles[f.profile], f.x0, &motion, &mut events);
        }
        for f in &forces {
            events.extend(f.history.breakpoints());
        }
        for e in &elements {
            events.extend(e.events(f64::INFINITY));
        }
        events.retain(|t| t.is_finite() && *t > opt.start_time);
        events.sort_by(f64::total_cmp);
        events.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1.0));

        let mut probes = Vec::new();
        for (k, p) in model.outputs.probes.iter().enumerate() {
            let line = *line_index.get(p.guideway.as_str()).ok_or_else(|| {
                ModelError::new(
                    file,
                    format!("$.outputs.probes[{k}].guideway"),
                    format!("unknown guideway \"{}\"", p.guideway),
                )
            })?;
            probes.push(ProbeDef {
                name: p.name.clone(),
                line,
                x: p.x,
            });
        }

        let mut sys = System {
            units: model.units,
            gravity: opt.gravity.value(model.units),
            dofs,
            elements,
            free,
            exp_start,
            exp,
            contacts,
            lines,
            profiles,
            funcs,
            forces,
            input_forces,
            mass_terms,
            varying_terms,
            motion,
            events,
            probes,
            inputs: vec![InputValue::default(); fmi_inputs.len()],
            #[cfg(test)]
            drop_moving_terms: false,
            warnings,
            scratch: Scratch::default(),
        };
        // Factor the mass blocks now: a DOF without mass is a model error, reported at load.
        sys.frame(opt.start_time)
            .map_err(|e| ModelError::new(file, "$.nodes", e.to_string()))?;
        Ok(sys)
    }
}

fn push_profile_events(p: &Profile, x0: f64, motion: &Motion, events: &mut Vec<f64>) {
    match p.arg() {
        Arg::Time => events.extend(p.breakpoints()),
        Arg::Position => events.extend(
            p.breakpoints()
                .into_iter()
                .filter_map(|x| motion.passing_time(x0, x)),
        ),
    }
}

/// The elements stage: every element of the model built from its spec, and the index of each by
/// name (a name may appear once). An element that needs a forward speed refuses a model without
/// one here.
fn build_elements(
    model: &Model,
    ctx: &BuildCtx,
) -> Result<(Vec<Box<dyn Element>>, HashMap<String, usize>), ModelError> {
    let mut elements: Vec<Box<dyn Element>> = Vec::new();
    let mut names: HashMap<String, usize> = HashMap::new();
    for (k, ev) in model.elements.iter().enumerate() {
        let path = format!("$.elements[{k}]");
        let e = crate::elements::build(ev, k, ctx, &path)?;
        if names.insert(e.name().to_string(), k).is_some() {
            return Err(ModelError::new(
                ctx.file,
                format!("{path}.name"),
                format!("duplicate element name \"{}\"", e.name()),
            ));
        }
        elements.push(e);
    }
    let has_tire = model
        .elements
        .iter()
        .any(|e| e.get("type").and_then(|t| t.as_str()) == Some("tire_side_slip"));
    if has_tire && model.options.speed <= 0.0 {
        return Err(ModelError::new(
            ctx.file,
            "$.options.speed",
            format!(
                "tire side-slip needs a forward speed > 0, got {}",
                model.options.speed
            ),
        ));
    }
    Ok((elements, names))
}
