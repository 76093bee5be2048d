//! The command-line program as a user runs it: results, plots, the state file (the paper's punch
//! option), errors that name the file, the JSON path and the value.

use std::path::PathBuf;

mod common;
use common::{example, gw, tmp};

#[test]
fn simulate_writes_results_plots_and_summary() {
    let out = tmp("p1");
    let o = gw()
        .args([
            "simulate",
            example("problem1_lateral_transient.json").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("time,body.y,body.rz"), "{header}");
    assert_eq!(csv.lines().count(), 3002); // header + 0..3 s at 1 ms
    for f in ["fig3_lateral.svg", "fig3_rotations.svg", "summary.txt"] {
        let p = out.join(f);
        assert!(
            std::fs::metadata(&p)
                .map(|m| m.len() > 200)
                .unwrap_or(false),
            "{}",
            p.display()
        );
    }
    // Nothing half-written is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn saved_state_restarts_the_run_where_it_stopped() {
    // Run problem 2 to 1.0 s and save the state; a model starting from that file at t = 1.0 must
    // continue on the same trajectory as the uninterrupted run (to round-off of the CSV text).
    let dir = tmp("punch");
    let text = std::fs::read_to_string(example("problem2_elevated_guideway.json")).unwrap();
    let mut m: serde_json::Value = serde_json::from_str(&text).unwrap();
    m["options"]["end_time"] = serde_json::json!(1.0);
    let first = dir.join("first.json");
    std::fs::write(&first, m.to_string()).unwrap();
    let state = dir.join("state.json");
    let o = gw()
        .args([
            "simulate",
            first.to_str().unwrap(),
            "--out",
            dir.join("a").to_str().unwrap(),
            "--quiet",
            "--save-state",
            state.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    m["options"]["start_time"] = serde_json::json!(1.0);
    m["options"]["end_time"] = serde_json::json!(1.5);
    m["initial"] = serde_json::json!({"type": "file", "file": "state.json"});
    let second = dir.join("second.json");
    std::fs::write(&second, m.to_string()).unwrap();
    let o = gw()
        .args([
            "simulate",
            second.to_str().unwrap(),
            "--out",
            dir.join("b").to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut whole = m.clone();
    whole["options"]["start_time"] = serde_json::json!(0.0);
    whole["initial"] = serde_json::json!({"type": "static"});
    let full = dir.join("full.json");
    std::fs::write(&full, whole.to_string()).unwrap();
    let o = gw()
        .args([
            "simulate",
            full.to_str().unwrap(),
            "--out",
            dir.join("c").to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    let read =
        |p: PathBuf| guideway::output::csv::read_csv(&std::fs::read_to_string(p).unwrap()).unwrap();
    let (b, c) = (
        read(dir.join("b/results.csv")),
        read(dir.join("c/results.csv")),
    );
    let zb = b.column("body.z").unwrap();
    let zc = c.column("body.z").unwrap();
    let offset = c.time.iter().position(|&t| (t - 1.0).abs() < 1e-9).unwrap();
    for (k, v) in zb.iter().enumerate() {
        assert!(
            (v - zc[offset + k]).abs() < 1e-9,
            "t = {}: {v} vs {}",
            b.time[k],
            zc[offset + k]
        );
    }
}

/// A change to a model, the JSON path the error must name, and the value it must quote.
type Mutation = Box<dyn Fn(&mut serde_json::Value)>;

#[test]
fn bad_input_names_file_path_and_value() {
    let dir = tmp("bad");
    let text = std::fs::read_to_string(example("problem2_elevated_guideway.json")).unwrap();
    let cases: Vec<(Mutation, &str, &str)> = vec![
        (
            Box::new(|m| m["elements"][0]["mass"] = serde_json::json!(-16.4)),
            "$.elements[0].mass",
            "-16.4",
        ),
        (
            Box::new(|m| m["elements"][4]["b"]["node"] = serde_json::json!("front_wheel")),
            "$.elements[4].b.node",
            "front_wheel",
        ),
        (
            Box::new(|m| m["constraints"][0]["dof"] = serde_json::json!("front_left_road.y")),
            "$.constraints[0].dof",
            "front_left_road.y",
        ),
        (
            Box::new(|m| m["units"] = serde_json::json!("cgs")),
            "$.units",
            "cgs",
        ),
        (
            Box::new(|m| m["options"]["step"] = serde_json::json!(0.0)),
            "$.options.step",
            "0",
        ),
        (
            Box::new(|m| m["elements"][4]["k"] = serde_json::json!("stiff")),
            "$.elements[4].k",
            "stiff",
        ),
    ];
    for (k, (mutate, path, value)) in cases.iter().enumerate() {
        let mut m: serde_json::Value = serde_json::from_str(&text).unwrap();
        mutate(&mut m);
        let f = dir.join(format!("case{k}.json"));
        std::fs::write(&f, m.to_string()).unwrap();
        let o = gw().args(["check", f.to_str().unwrap()]).output().unwrap();
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(&format!("case{k}.json")) && err.contains(path) && err.contains(value),
            "case {k}: {err}"
        );
    }
    // A missing data file and a non-monotonic table.
    let p1 = std::fs::read_to_string(example("problem1_lateral_transient.json")).unwrap();
    let mut m: serde_json::Value = serde_json::from_str(&p1).unwrap();
    m["roughness"][0]["file"] = serde_json::json!("data/no_such_file.csv");
    let f = example("_missing_data_file_case.json");
    std::fs::write(&f, m.to_string()).unwrap();
    let o = gw().args(["check", f.to_str().unwrap()]).output().unwrap();
    let _ = std::fs::remove_file(&f);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success()
            && err.contains("$.roughness[0].file")
            && err.contains("no_such_file.csv"),
        "{err}"
    );
    m["roughness"][0] = serde_json::json!({"name": "wall_ramp", "type": "table_t", "points": [[0.0, 0.0], [0.5, 1.0], [0.4, 1.0]]});
    let f = dir.join("nonmono.json");
    std::fs::write(&f, m.to_string()).unwrap();
    let o = gw().args(["check", f.to_str().unwrap()]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success()
            && err.contains("$.roughness[0].points[2][0]")
            && err.contains("not monotonic"),
        "{err}"
    );
}

#[test]
fn unwritable_output_directory_is_reported() {
    let dir = tmp("ro");
    let blocker = dir.join("a_file");
    std::fs::write(&blocker, b"x").unwrap();
    // A directory below a regular file cannot be created.
    let out = blocker.join("out");
    let o = gw()
        .args([
            "simulate",
            example("problem1_lateral_transient.json").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("output directory") && err.contains("a_file"),
        "{err}"
    );
}

#[test]
fn schema_describes_every_element_type() {
    let o = gw().arg("schema").output().unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let types = &v["x-element-types"]["types"];
    // The library's own list: a new element is checked without editing this test.
    assert!(!guideway::elements::REGISTRY.is_empty());
    for &(t, ..) in guideway::elements::REGISTRY {
        assert!(types.get(t).is_some(), "schema lacks {t}");
    }
}
