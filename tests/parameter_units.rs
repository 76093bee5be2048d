//! The unit of every FMU parameter comes from the element (or model section) that owns it.
//! Every number of every example's elements is exported as a parameter here; its unit must be
//! the owner's declaration, and for the values whose unit a last-key guess got wrong (spin_rpm,
//! a torsional k) the unit a reader of the paper expects, written out independently.

use guideway::interface::units::declared_quantity;
use guideway::interface::Causality;
use guideway::units::{unit_of, UnitSystem};
use guideway::Simulation;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// examples/*.json and examples/elements/*.json.
fn examples() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["examples", "examples/elements"] {
        for e in std::fs::read_dir(root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().and_then(|x| x.to_str()) == Some("json") {
                out.push(p);
            }
        }
    }
    out.sort();
    assert!(out.len() >= 16, "{out:?}");
    out
}

/// Paths of the numbers under `v`, prefixed by `path`.
fn numbers(v: &Value, path: String, out: &mut Vec<String>) {
    match v {
        Value::Number(_) => out.push(path),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                numbers(x, format!("{path}[{i}]"), out);
            }
        }
        Value::Object(m) => {
            for (k, x) in m {
                numbers(x, format!("{path}.{k}"), out);
            }
        }
        _ => {}
    }
}

/// The example with every number of its elements exported as a parameter (after the ones it
/// exports itself), loaded; returns the parameters' (path, unit) pairs and the simulation.
fn export_all(file: &Path) -> (Vec<(String, &'static str)>, Simulation) {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    let mut paths: Vec<String> = v["fmi"]["parameters"]
        .as_array()
        .map(|ps| {
            ps.iter()
                .map(|p| p["path"].as_str().unwrap().to_string())
                .collect()
        })
        .unwrap_or_default();
    for (k, e) in v["elements"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .enumerate()
    {
        let mut e = e.clone();
        e.as_object_mut().unwrap().remove("type");
        numbers(&e, format!("$.elements[{k}]"), &mut paths);
    }
    let params: Vec<Value> = paths
        .iter()
        .enumerate()
        .map(|(i, p)| json!({"name": format!("p{i}"), "path": p}))
        .collect();
    if v.get("fmi").is_none() {
        v["fmi"] = json!({});
    }
    v["fmi"]["parameters"] = Value::Array(params);
    let label = file.display().to_string();
    let sim = Simulation::from_json_str(&v.to_string(), file.parent().unwrap(), &label)
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    let units: Vec<&'static str> = sim
        .variables()
        .iter()
        .filter(|x| x.causality == Causality::Parameter)
        .map(|x| unit_of(sim.units(), x.quantity).name)
        .collect();
    assert_eq!(units.len(), paths.len(), "{label}");
    (paths.into_iter().zip(units).collect(), sim)
}

/// The unit a reader expects for the values a last-key guess got wrong or that are easy to get
/// wrong, by element type, key and whether the element acts in torsion. None: not listed here.
fn expected(units: UnitSystem, ty: &str, key: &str, torsional: bool) -> Option<&'static str> {
    let si = units == UnitSystem::Si;
    Some(match (ty, key, torsional) {
        ("rotor", "spin_rpm", _) => "rev/min",
        ("rotor", "spin", _) => "rad/s",
        ("spring" | "contact" | "bump_stop", "k", false) => ["lbf/in", "N/m"][si as usize],
        ("spring" | "contact" | "bump_stop", "k", true) => ["lbf.in/rad", "N.m/rad"][si as usize],
        ("spring" | "damper" | "contact" | "bump_stop", "c", false) => {
            ["lbf.s/in", "N.s/m"][si as usize]
        }
        ("spring" | "damper", "c", true) => ["lbf.in.s/rad", "N.m.s/rad"][si as usize],
        ("mass", "mass", _) => ["lbf.s2/in", "kg"][si as usize],
        ("mass", "inertia", _) => ["lbf.in.s2", "kg.m2"][si as usize],
        ("torsion_rod", "GJ", _) => ["lbf.in2/rad", "N.m2/rad"][si as usize],
        ("tire_side_slip", "cornering_stiffness", _) => ["lbf/rad", "N/rad"][si as usize],
        _ => return None,
    })
}

#[test]
fn every_parameter_of_every_example_has_its_owners_unit() {
    let mut checked = 0;
    let mut independent = 0;
    for file in examples() {
        let (params, sim) = export_all(&file);
        let label = file.display();
        for (path, unit) in &params {
            let q = declared_quantity(path, sim.model(), sim.elements())
                .unwrap_or_else(|| panic!("{label}: {path} has no declared quantity"));
            assert_eq!(*unit, unit_of(sim.units(), q).name, "{label}: {path}");
            checked += 1;
            let Some(rest) = path.strip_prefix("$.elements[") else {
                continue;
            };
            let k: usize = rest[..rest.find(']').unwrap()].parse().unwrap();
            let key = rest[rest.find("].").unwrap() + 2..]
                .split(['.', '['])
                .next()
                .unwrap();
            let e = &sim.model().elements[k];
            let dir = e["direction"].as_str().unwrap_or("");
            let torsional = matches!(dir, "rx" | "ry" | "rz");
            if let Some(want) = expected(sim.units(), e["type"].as_str().unwrap(), key, torsional) {
                assert_eq!(*unit, want, "{label}: {path}");
                independent += 1;
            }
        }
    }
    assert!(checked > 100, "{checked}");
    assert!(independent > 20, "{independent}");
}

/// The checked-in problem 3 exports the flywheel speed in rev/min, 2 pi/60 rad/s (it said "1").
#[test]
fn spin_rpm_is_exported_in_rev_per_min() {
    let xml = std::fs::read_to_string(root().join("modelDescription/problem3_flywheel_bump.xml"))
        .unwrap();
    let var = &xml[xml.find("name=\"spin_rpm\"").unwrap()..];
    let var = &var[..var.find("</ScalarVariable>").unwrap()];
    assert!(var.contains("unit=\"rev/min\""), "{var}");
    let def = &xml[xml.find("<Unit name=\"rev/min\">").unwrap()..];
    let def = &def[..def.find("</Unit>").unwrap()];
    assert!(def.contains("s=\"-1\" rad=\"1\""), "{def}");
    let f = unit_of(UnitSystem::Si, guideway::units::Quantity::RotationalSpeed).factor;
    assert_eq!(f, 2.0 * std::f64::consts::PI / 60.0);
}

/// A torsional spring's k is a moment per radian, a translational one a force per length, in
/// both unit systems (a guess from the key "k" said N/m for both).
#[test]
fn torsional_and_translational_spring_k_in_both_unit_systems() {
    for (units, lin, rot, mass) in [
        ("SI", "N/m", "N.m/rad", "kg"),
        ("lbf-in-s", "lbf/in", "lbf.in/rad", "lbf.s2/in"),
    ] {
        let model = json!({
            "units": units,
            "nodes": [{"name": "b", "components": ["z", "rx"]}],
            "elements": [
                {"type": "mass", "name": "m", "node": "b", "mass": 2.0, "inertia": [1.0, 0.0, 0.0]},
                {"type": "spring", "name": "lin", "b": {"node": "b"}, "direction": "z", "k": 10.0},
                {"type": "spring", "name": "rot", "b": {"node": "b"}, "direction": "rx", "k": 3.0}
            ],
            "fmi": {"parameters": [
                {"name": "k_lin", "path": "elements.lin.k"},
                {"name": "k_rot", "path": "elements.rot.k"},
                {"name": "mass", "path": "elements.m.mass"}
            ]}
        });
        let sim = Simulation::from_json_str(&model.to_string(), &root(), "springs.json").unwrap();
        let got: Vec<&str> = sim.variables()[..3]
            .iter()
            .map(|v| unit_of(sim.units(), v.quantity).name)
            .collect();
        assert_eq!(got, [lin, rot, mass], "{units}");
    }
}
