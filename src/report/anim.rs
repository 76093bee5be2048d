//! The animation's data: the guideway lines (spans placed along the track, their modal
//! coordinates per frame; the page draws `w(x) = sum q_k sin(k pi xi / L)`, the spans' shapes,
//! `guideway::mode_shapes`), the vehicle's nodes (one motion each: z, or the first of y, x, rx,
//! ry, rz that a node of the model has) and the elements between them, and the frame's position s(t).
//!
//! The model is run a second time with just these channels (the run folder's results.csv holds
//! only the channels the model asked for); the same model and options give the same motion.
//!
//! Where a node sits along the vehicle is not in the model file: nodes tied to the track (a
//! guideway, prescribed or rail constraint) sit at their `x0`; every other node at the mean of
//! its neighbours' attachment points less its own offset (elements' `a`/`b`/`node` points and
//! linear constraints' terms), solved by repeated averaging. Its height in the drawing is its
//! distance (in elements) from the track.

use crate::error::{Error, Result};
use crate::model::{Constraint, Model};
use crate::sim::Simulation;
use serde_json::{json, Value};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use super::{nums, MAX_FRAMES};

/// The node of a full DOF name `node.component`.
fn node_of(dof: &str) -> &str {
    dof.rsplit_once('.').map_or(dof, |(n, _)| n)
}

/// A span element's (node, length) by element name.
fn span_elements(m: &Model) -> BTreeMap<String, (String, f64)> {
    let mut out = BTreeMap::new();
    for e in &m.elements {
        if e.get("type").and_then(Value::as_str) != Some("span") {
            continue;
        }
        let name = e.get("name").and_then(Value::as_str).unwrap_or_default();
        let node = e.get("node").and_then(Value::as_str).unwrap_or(name);
        let len = e.get("length").and_then(Value::as_f64).unwrap_or(0.0);
        out.insert(name.to_string(), (node.to_string(), len));
    }
    out
}

/// The nodes an element attaches to, with the x offset of each attachment point.
fn element_points(e: &Value) -> Vec<(String, f64)> {
    let mut pts = Vec::new();
    let Some(obj) = e.as_object() else {
        return pts;
    };
    for (k, v) in obj {
        if k == "node" {
            if let Some(n) = v.as_str() {
                pts.push((n.to_string(), 0.0));
            }
        } else if let Some(n) = v.get("node").and_then(Value::as_str) {
            let dx = v
                .get("offset")
                .and_then(|o| o.get(0))
                .and_then(Value::as_f64)
                .unwrap_or(0.0);
            pts.push((n.to_string(), dx));
        }
    }
    pts
}

/// A span on a line: (span node, x0, length, mode channels).
type Placed = (String, f64, f64, Vec<String>);

struct Geometry {
    /// (line name, its spans).
    lines: Vec<(String, Vec<Placed>)>,
    /// Vehicle nodes drawn: (name, channel, x, level, on the track).
    nodes: Vec<(String, String, f64, usize, bool)>,
    edges: Vec<(usize, usize)>,
    comp: &'static str,
}

// long: one pass over the model's lines, nodes, elements and constraints, each a short loop
fn geometry(m: &Model, have: &BTreeSet<String>) -> Geometry {
    let spans = span_elements(m);
    let span_nodes: BTreeSet<&str> = spans.values().map(|(n, _)| n.as_str()).collect();
    let mut lines = Vec::new();
    for l in &m.guideways {
        let mut x = l.start;
        let mut placed = Vec::new();
        for s in &l.spans {
            let Some((node, len)) = spans.get(s) else {
                continue;
            };
            let modes: Vec<String> = (1..)
                .map(|k| format!("{node}.q{k}"))
                .take_while(|c| have.contains(c))
                .collect();
            placed.push((node.clone(), x, *len, modes));
            x += len;
        }
        lines.push((l.name.clone(), placed));
    }
    // A span on no line (an element's example) is drawn on a line of its own.
    let on_lines: BTreeSet<String> = lines
        .iter()
        .flat_map(|(_, p)| p.iter().map(|s| s.0.clone()))
        .collect();
    for (node, len) in spans.values() {
        if !on_lines.contains(node) {
            let modes: Vec<String> = (1..)
                .map(|k| format!("{node}.q{k}"))
                .take_while(|c| have.contains(c))
                .collect();
            lines.push((node.clone(), vec![(node.clone(), 0.0, *len, modes)]));
        }
    }
    let vehicle: Vec<&crate::model::Node> = m
        .nodes
        .iter()
        .filter(|n| !span_nodes.contains(n.name.as_str()))
        .collect();
    // The motion drawn: the first of these that some vehicle node has.
    let comp = ["z", "y", "x", "rx", "ry", "rz"]
        .into_iter()
        .find(|c| vehicle.iter().any(|n| n.components.iter().any(|k| k == c)))
        .unwrap_or("z");
    let drawn: Vec<&str> = vehicle
        .iter()
        .filter(|n| n.components.iter().any(|c| c == comp))
        .map(|n| n.name.as_str())
        .collect();
    let index: BTreeMap<&str, usize> = drawn.iter().enumerate().map(|(i, n)| (*n, i)).collect();

    // Links (a, b, offset at a, offset at b) between drawn nodes.
    let mut links: Vec<(usize, usize, f64, f64)> = Vec::new();
    for e in &m.elements {
        let pts: Vec<(usize, f64)> = element_points(e)
            .into_iter()
            .filter_map(|(n, dx)| index.get(n.as_str()).map(|&i| (i, dx)))
            .collect();
        for w in pts.windows(2) {
            if w[0].0 != w[1].0 {
                links.push((w[0].0, w[1].0, w[0].1, w[1].1));
            }
        }
    }
    let mut fixed: BTreeMap<usize, f64> = BTreeMap::new();
    for c in &m.constraints {
        match c {
            Constraint::Guideway { dof, x0, .. }
            | Constraint::Prescribed { dof, x0, .. }
            | Constraint::Rail { dof, x0, .. } => {
                if let Some(&i) = index.get(node_of(dof)) {
                    fixed.insert(i, *x0);
                }
            }
            Constraint::Linear { dof, terms, .. } => {
                for t in terms {
                    if let (Some(&a), Some(&b)) =
                        (index.get(node_of(dof)), index.get(node_of(&t.dof)))
                    {
                        if a != b {
                            links.push((a, b, 0.0, 0.0));
                        }
                    }
                }
            }
        }
    }
    let n = drawn.len();
    let mut x: Vec<f64> = (0..n)
        .map(|i| fixed.get(&i).copied().unwrap_or(0.0))
        .collect();
    for _ in 0..200 {
        let mut sum = vec![0.0; n];
        let mut cnt = vec![0usize; n];
        for &(a, b, oa, ob) in &links {
            sum[a] += x[b] + ob - oa;
            cnt[a] += 1;
            sum[b] += x[a] + oa - ob;
            cnt[b] += 1;
        }
        for i in 0..n {
            if !fixed.contains_key(&i) && cnt[i] > 0 {
                x[i] = sum[i] / cnt[i] as f64;
            }
        }
    }
    // Levels: breadth first from the track.
    let mut level = vec![usize::MAX; n];
    let mut queue: std::collections::VecDeque<usize> = fixed.keys().copied().collect();
    for &i in &queue {
        level[i] = 0;
    }
    if queue.is_empty() && n > 0 {
        level[0] = 0;
        queue.push_back(0);
    }
    while let Some(i) = queue.pop_front() {
        for &(a, b, _, _) in &links {
            let j = if a == i {
                b
            } else if b == i {
                a
            } else {
                continue;
            };
            if level[j] == usize::MAX {
                level[j] = level[i] + 1;
                queue.push_back(j);
            }
        }
    }
    let nodes = drawn
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let lv = if level[i] == usize::MAX { 1 } else { level[i] };
            (
                name.to_string(),
                format!("{name}.{comp}"),
                x[i],
                lv,
                fixed.contains_key(&i),
            )
        })
        .collect();
    let mut edges: Vec<(usize, usize)> = links
        .iter()
        .map(|&(a, b, _, _)| (a.min(b), a.max(b)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    Geometry {
        lines,
        nodes,
        edges,
        comp,
    }
}

/// Runs the model at `path` for its animation; returns its title and the animation's JSON.
pub fn animation(path: &Path) -> Result<(String, Value)> {
    let sim0 = Simulation::from_file(path)?;
    let title = sim0.title().to_string();
    let have: BTreeSet<String> = crate::output::catalogue(sim0.system())
        .into_iter()
        .map(|c| c.name)
        .collect();
    let g = geometry(sim0.model(), &have);
    let mut chans: Vec<String> = g
        .lines
        .iter()
        .flat_map(|(_, s)| s.iter().flat_map(|sp| sp.3.iter().cloned()))
        .collect();
    chans.extend(g.nodes.iter().map(|n| n.1.clone()));
    chans.retain(|c| have.contains(c));
    if chans.is_empty() {
        return Err(Error::io(
            path,
            "the model has no span and no z or y motion to animate",
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut v: Value = serde_json::from_str(&text).map_err(|e| Error::io(path, e))?;
    // Only the animation's channels; no plots that name others (the meters stay: the FMU
    // section may name their channels).
    if let Some(o) = v.as_object_mut() {
        let outputs = o.entry("outputs").or_insert_with(|| json!({}));
        if let Some(out) = outputs.as_object_mut() {
            out.insert("channels".into(), json!(chans));
            out.insert("plots".into(), json!([]));
        }
    }
    let base = path.parent().unwrap_or(Path::new("."));
    let label = path.display().to_string();
    let mut sim = Simulation::from_json_str(&v.to_string(), base, &label)?;
    let rec = sim.run(|_| {})?;
    let n = rec.time.len();
    let k = n.div_ceil(MAX_FRAMES).max(1);
    let mut frames: Vec<usize> = (0..n).step_by(k).collect();
    if n > 0 && frames.last() != Some(&(n - 1)) {
        frames.push(n - 1);
    }
    let col = |name: &str| -> Value {
        match rec.names.iter().position(|c| c == name) {
            Some(j) => nums(frames.iter().map(|&i| rec.values[i][j])),
            None => Value::Null,
        }
    };
    let motion = sim.system().structure().motion();
    let lines: Vec<Value> = g
        .lines
        .iter()
        .map(|(name, spans)| {
            json!({"name": name, "spans": spans.iter().map(|(node, x0, len, modes)| json!({
                "node": node, "x0": x0, "length": len,
                "q": modes.iter().map(|m| col(m)).collect::<Vec<_>>(),
            })).collect::<Vec<_>>()})
        })
        .collect();
    let nodes: Vec<Value> = g
        .nodes
        .iter()
        .map(|(name, ch, x, lv, track)| {
            json!({"name": name, "x": x, "level": lv, "track": track, "d": col(ch)})
        })
        .collect();
    let length_unit = match sim.units() {
        crate::units::UnitSystem::Si => "m",
        crate::units::UnitSystem::LbfInS => "in",
    };
    let motion_unit = if g.comp.starts_with('r') {
        "rad"
    } else {
        length_unit
    };
    Ok((
        title,
        json!({
            "comp": g.comp,
            "lengthUnit": length_unit,
            "motionUnit": motion_unit,
            "every": k,
            "t": nums(frames.iter().map(|&i| rec.time[i])),
            "s": nums(frames.iter().map(|&i| motion.position(0.0, rec.time[i]))),
            "lines": lines,
            "nodes": nodes,
            "edges": g.edges,
        }),
    ))
}
