//! A parameter set after loading that patches its slot in place: a number of one element
//! (`elements.<name>.<field>`, `$.elements[3].k`) rebuilds that element from its spec, a
//! number of one roughness function (`roughness.<name>.<field>`) re-synthesizes that profile,
//! and a change of mass values refactors the mass solve. The result is what a rebuild of the
//! whole model with the same values gives, bit for bit; where it could not be (the structure
//! changes: DOFs, spans, events, the pattern of the mass; or any other path: options, trains),
//! [`Simulation::patch_param`] declines and the caller rebuilds.

use super::Simulation;
use crate::elements::BuildCtx;
use crate::error::{ModelError, Result};
use crate::guideway::profile::Profile;
use crate::model::path::{set_number, tokens};
use crate::model::Roughness;
use serde_json::Value;

/// Which slot a parameter's path names.
enum Slot {
    Element(usize),
    Roughness(usize),
}

impl Simulation {
    /// Set parameter `k` to `value` in place; `Ok(false)` if it must rebuild instead. Errors
    /// (a value the element refuses, a singular mass) leave the simulation as it was.
    pub(super) fn patch_param(&mut self, k: usize, value: f64) -> Result<bool> {
        let paths = self.table.param_paths();
        let path = &paths[k];
        // Two parameters on one path: the rebuild applies them in order; keep that rule.
        if paths.iter().filter(|p| *p == path).count() != 1 {
            return Ok(false);
        }
        let Some((slot, rest)) = self.slot_of(path) else {
            return Ok(false);
        };
        let done = match slot {
            Slot::Element(i) => {
                let mut item = self.model.elements[i].clone();
                if set_number(&mut item, &rest, value).is_err() {
                    return Ok(false); // the rebuild reports the path's error
                }
                self.patch_element(i, item)?
            }
            Slot::Roughness(r) => {
                let Ok(mut item) = serde_json::to_value(&self.model.roughness[r]) else {
                    return Ok(false);
                };
                if set_number(&mut item, &rest, value).is_err() {
                    return Ok(false);
                }
                self.patch_roughness(r, item)?
            }
        };
        if !done {
            return Ok(false);
        }
        self.param_values[k] = value;
        // As the rebuild: a fresh integrator, restarted (its history was of the old model).
        self.integ = self.model.options.integrator.build();
        self.integ.restart(&mut self.state);
        self.cache = None;
        Ok(true)
    }

    /// The element or roughness function `path` names, and the rest of the path inside it.
    fn slot_of(&self, path: &str) -> Option<(Slot, String)> {
        let toks = tokens(path).ok()?;
        let [section, item, rest @ ..] = toks.as_slice() else {
            return None;
        };
        if rest.is_empty() {
            return None;
        }
        let name_at = |i: usize| -> Option<&str> {
            match section.as_str() {
                "elements" => self.model.elements[i].get("name").and_then(Value::as_str),
                _ => Some(self.model.roughness[i].name()),
            }
        };
        let len = match section.as_str() {
            "elements" => self.model.elements.len(),
            "roughness" => self.model.roughness.len(),
            _ => return None,
        };
        // As `model::path::get_mut`: `[i]` by index, else the first item of that name.
        let index = match item.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
            Some(i) => i.parse::<usize>().ok().filter(|&i| i < len)?,
            None => (0..len).find(|&i| name_at(i) == Some(item.as_str()))?,
        };
        let mut sub = String::new();
        for t in rest {
            if !sub.is_empty() && !t.starts_with('[') {
                sub.push('.');
            }
            sub.push_str(t);
        }
        let slot = match section.as_str() {
            "elements" => Slot::Element(index),
            _ => Slot::Roughness(index),
        };
        Some((slot, sub))
    }

    /// Rebuild element `i` from `item` (its JSON with the new number) and put it in place.
    fn patch_element(&mut self, i: usize, item: Value) -> Result<bool> {
        let path = format!("$.elements[{i}]");
        let pe = crate::elements::parse_one(&item, i, &self.file, &path)?;
        let ctx = BuildCtx {
            dofs: self.sys.dofs(),
            units: self.model.units,
            file: &self.file,
            track: self.sys.structure().track(),
        };
        let e = pe.build(&ctx)?;
        let Ok(replaced) = self.sys.replace_element(i, e) else {
            return Ok(false);
        };
        if replaced.mass_changed {
            // As `System::build`: the mass blocks factored at the start time, or an error.
            let t0 = self.model.options.start_time;
            if let Err(e) = self.sys.refactor_at(t0) {
                let _ = self.sys.replace_element(i, replaced.old);
                self.sys.invalidate_all();
                return Err(ModelError::new(&self.file, "$.nodes", e.to_string()).into());
            }
        }
        self.elements[i] = pe;
        self.model.elements[i] = item;
        Ok(true)
    }

    /// Rebuild roughness function `r` from `item` (its JSON with the new number) and put its
    /// profile in place.
    fn patch_roughness(&mut self, r: usize, item: Value) -> Result<bool> {
        let path = format!("$.roughness[{r}]");
        let rough: Roughness = crate::model::check::parse(&item, &self.file, &path)?;
        if matches!(rough, Roughness::Input { .. }) {
            return Ok(false);
        }
        let units = self.model.units;
        let per_metre = 1.0 / crate::units::unit_of(units, crate::units::Quantity::Length).factor;
        let p = Profile::new(
            &rough,
            usize::MAX,
            per_metre,
            &self.base_dir,
            &self.file,
            &path,
        )?;
        if self.sys.replace_profile(r, p).is_err() {
            return Ok(false);
        }
        self.model.roughness[r] = rough;
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn example(name: &str) -> Value {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("examples")
            .join(name);
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    }

    fn load(model: &Value) -> Simulation {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
        Simulation::from_json_str(&model.to_string(), &dir, "test.json").unwrap()
    }

    fn vr(sim: &Simulation, name: &str) -> usize {
        sim.variables()
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    #[derive(Clone, Copy, PartialEq)]
    enum How {
        Patch,
        Rebuild,
        Unset,
    }

    /// Initialize, run to t1, set `name` = `value` (by `how`), run on to t2 sampling the
    /// channels every `dt`: the samples' bits and the number of rebuilds.
    fn trace(model: &Value, name: &str, value: f64, how: How, t: [f64; 3]) -> (Vec<u64>, u64) {
        let mut sim = load(model);
        sim.initialize(sim.model().options.start_time).unwrap();
        sim.advance_to(t[0]).unwrap();
        let k = vr(&sim, name);
        match how {
            How::Patch => sim.set_real(k, value).unwrap(),
            How::Rebuild => {
                let mut values = sim.param_values.clone();
                values[k] = value;
                sim.apply_params(&values).unwrap();
            }
            How::Unset => {}
        }
        let mut bits = Vec::new();
        let mut time = t[0];
        while time < t[1] {
            time += t[2];
            sim.advance_to(time).unwrap();
            bits.extend(sim.sample().unwrap().into_iter().map(f64::to_bits));
        }
        (bits, sim.rebuilds())
    }

    /// A tunable parameter of every kind the examples have, and then some: set after
    /// initialization it is patched in place (no rebuild), and the run that follows is
    /// bit-identical to a rebuild of the whole model with the same value, and differs from the
    /// run without the set. Speed is an event structure (support crossings): it rebuilds.
    #[test]
    fn patched_parameters_match_a_full_rebuild_bit_for_bit() {
        let qc = example("quarter_car_iso8608.json");
        let mut more = qc.clone();
        let extra = serde_json::json!([
            {"name": "m_body", "path": "elements.body_mass.mass", "tunable": true},
            {"name": "k_tire", "path": "$.elements[3].k", "tunable": true},
            {"name": "road_class_lambda", "path": "roughness.road_profile.lambda_min", "tunable": true},
            {"name": "v", "path": "options.speed", "tunable": true}
        ]);
        let params = more["fmi"]["parameters"].as_array_mut().unwrap();
        params.retain(|p| p["name"] != "speed");
        params
            .iter_mut()
            .filter(|p| p["name"] == "seed")
            .for_each(|p| p["tunable"] = true.into());
        params.extend(extra.as_array().unwrap().iter().cloned());
        let mut sine = more.clone();
        sine["roughness"] = serde_json::json!([
            {"type": "sine_x", "name": "road_profile", "amplitude": 0.01, "wavenumber": 0.7}
        ]);
        sine["fmi"]["parameters"] = serde_json::json!([
            {"name": "amp", "path": "roughness.road_profile.amplitude", "tunable": true}
        ]);
        let p2 = example("problem2_elevated_guideway.json");
        // A suspension spring between car nodes (a connector, evaluated by the generic path:
        // see `LinearForce::connector`), patched as the tire is.
        let mut p2s = p2.clone();
        p2s["fmi"]["parameters"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!(
                {"name": "k_susp", "path": "elements.front_left_suspension.k", "tunable": true}
            ));
        let qt = [0.2, 0.3, 0.02];
        let cases: [(&Value, &str, f64, [f64; 3], bool); 10] = [
            (&qc, "c_susp", 900.0, qt, true),            // damping
            (&more, "m_body", 300.0, qt, true),          // mass: refactor
            (&more, "k_tire", 2.0e5, qt, true),          // stiffness, by index
            (&more, "seed", 7.0, qt, true),              // re-synthesized roughness
            (&more, "road_class_lambda", 0.7, qt, true), // roughness band
            (&more, "c_susp", 2500.0, qt, true),
            (&sine, "amp", 0.02, qt, true), // roughness amplitude
            (&more, "v", 25.0, qt, false),  // speed: rebuilds
            (&p2, "tire_k", 1.3 * 3.5e6, [0.05, 0.08, 0.01], true), // problem 2's tire
            (&p2s, "k_susp", 1.5 * 220.0, [0.05, 0.08, 0.01], true), // and its suspension
        ];
        for (model, name, value, t, patched) in cases {
            let (a, ra) = trace(model, name, value, How::Patch, t);
            let (b, rb) = trace(model, name, value, How::Rebuild, t);
            let (c, _) = trace(model, name, value, How::Unset, t);
            assert_eq!(ra, u64::from(!patched), "{name}: rebuilds");
            assert_eq!(rb, 1, "{name}");
            assert!(a == b, "{name}: patched run differs from the rebuild");
            assert!(a != c, "{name}: the set had no effect");
        }
    }

    /// A value the element refuses is an error, and leaves the run as it was.
    #[test]
    fn a_refused_value_changes_nothing() {
        let mut m = example("quarter_car_iso8608.json");
        m["fmi"]["parameters"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({"name": "m_body", "path": "elements.body_mass.mass", "tunable": true}));
        let t = [0.1, 0.2, 0.02];
        let (c, _) = trace(&m, "m_body", 400.0, How::Unset, t);
        let mut sim = load(&m);
        sim.initialize(0.0).unwrap();
        sim.advance_to(t[0]).unwrap();
        let k = vr(&sim, "m_body");
        let e = sim.set_real(k, -5.0).unwrap_err().to_string();
        assert!(e.contains("$.elements[0].mass") && e.contains("-5"), "{e}");
        assert_eq!(sim.get_real(k).unwrap(), 400.0);
        let mut bits = Vec::new();
        let mut time = t[0];
        while time < t[1] {
            time += t[2];
            sim.advance_to(time).unwrap();
            bits.extend(sim.sample().unwrap().into_iter().map(f64::to_bits));
        }
        assert!(bits == c);
        assert_eq!(sim.rebuilds(), 0);
    }
}
