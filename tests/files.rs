//! Files the program writes, as a user runs it: nothing outside `--out`, no input overwritten,
//! temporary files created exclusively and removed on error and on SIGTERM, closed pipes and
//! full devices end without a panic; and what `export` packs (one copy per file, nothing from
//! outside the model's folder, identifiers a file system can carry).

use serde_json::{json, Value};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{gw, root, tmp};

fn run(args: &[&str]) -> Output {
    gw().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Problem 1 (a data file `data/problem1_wall.csv`, two plots) copied into `dir`, edited by `f`.
fn problem1(dir: &Path, f: impl FnOnce(&mut Value)) -> PathBuf {
    let text =
        std::fs::read_to_string(root().join("examples/problem1_lateral_transient.json")).unwrap();
    let mut m: Value = serde_json::from_str(&text).unwrap();
    f(&mut m);
    std::fs::create_dir_all(dir.join("data")).unwrap();
    std::fs::copy(
        root().join("examples/data/problem1_wall.csv"),
        dir.join("data/problem1_wall.csv"),
    )
    .unwrap();
    let p = dir.join("m.json");
    std::fs::write(&p, serde_json::to_string_pretty(&m).unwrap()).unwrap();
    p
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn plot_files_stay_inside_out_clear_of_the_programs_own_files() {
    let dir = tmp("plotfile");
    let outside = dir.join("outside.svg");
    let cases = [
        "../outside.svg".to_string(),
        s(&outside).to_string(),
        "results.csv".into(),
        "summary.txt".into(),
        ".results.csv.tmp-1.svg".into(),
        "sub/x.svg".into(),
        format!("{}.svg", "x".repeat(300)),
    ];
    for (k, file) in cases.iter().enumerate() {
        let d = dir.join(format!("c{k}"));
        std::fs::create_dir_all(&d).unwrap();
        let model = problem1(&d, |m| m["outputs"]["plots"][0]["file"] = json!(file));
        let o = run(&["check", s(&model)]);
        assert!(!o.status.success(), "check accepted {file:?}");
        assert!(
            stderr(&o).contains("$.outputs.plots[0].file"),
            "{file:?}: {}",
            stderr(&o)
        );
        let out = d.join("out");
        let o = run(&["simulate", s(&model), "--out", s(&out), "--quiet"]);
        assert!(!o.status.success(), "simulate accepted {file:?}");
        assert!(stderr(&o).contains("$.outputs.plots[0].file"));
        assert!(!outside.exists(), "{file:?} wrote outside --out");
        assert!(!out.join("results.csv").exists());
    }
    // Two plots into one file (ignoring case) would lose one.
    let d = dir.join("dup");
    let model = problem1(&d, |m| {
        m["outputs"]["plots"][0]["file"] = json!("Fig.svg");
        m["outputs"]["plots"][1]["file"] = json!("fig.SVG");
    });
    let o = run(&["check", s(&model)]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("$.outputs.plots[1].file"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("$.outputs.plots[0]"), "{}", stderr(&o));
}

#[test]
fn no_command_overwrites_its_own_input() {
    let dir = tmp("self");
    let model = problem1(&dir, |_| {});
    let before = std::fs::read(&model).unwrap();
    let refused = |args: &[&str], what: &str| {
        let o = run(args);
        assert!(!o.status.success(), "{args:?} succeeded");
        let e = stderr(&o);
        assert!(
            e.contains("refusing to overwrite") && e.contains(what),
            "{args:?}: {e}"
        );
    };
    refused(&["export", s(&model), "-o", s(&model)], "the model");
    let data = dir.join("data/problem1_wall.csv");
    let data_before = std::fs::read(&data).unwrap();
    refused(&["export", s(&model), "-o", s(&data)], "a data file");
    let out = dir.join("out");
    refused(
        &[
            "simulate",
            s(&model),
            "--out",
            s(&out),
            "--quiet",
            "--save-state",
            s(&model),
        ],
        "the model",
    );
    // Spelled differently, the same file.
    let dotted = dir.join(".").join("m.json");
    refused(
        &[
            "simulate",
            s(&model),
            "--out",
            s(&out),
            "--quiet",
            "--save-state",
            s(&dotted),
        ],
        "the model",
    );
    // The state file onto the run's own results.
    refused(
        &[
            "simulate",
            s(&model),
            "--out",
            s(&out),
            "--quiet",
            "--save-state",
            s(&out.join("results.csv")),
        ],
        "a file the run writes",
    );
    // An output folder that holds the model's data file as a results name.
    let o = run(&["simulate", s(&model), "--out", s(&out), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let results = out.join("results.csv");
    let csv = std::fs::read(&results).unwrap();
    refused(
        &["plot", s(&results), "-c", "body.y", "-o", s(&results)],
        "one of its results",
    );
    assert_eq!(std::fs::read(&results).unwrap(), csv);
    let a = dir.join("a.fmu");
    std::fs::write(&a, b"not really an FMU").unwrap();
    refused(&["ssp", "--fmu", s(&a), "-o", s(&a)], "one of its FMUs");
    assert_eq!(std::fs::read(&a).unwrap(), b"not really an FMU");
    // A sweep whose output folder holds its --cases list under the name of its own table.
    let sw = dir.join("sw");
    std::fs::create_dir_all(&sw).unwrap();
    let cases = sw.join("cases.csv");
    std::fs::write(&cases, "options.speed\n528.0\n").unwrap();
    refused(
        &[
            "sweep",
            s(&model),
            "--cases",
            s(&cases),
            "--metric",
            "max_abs(body.y)",
            "--out",
            s(&sw),
            "--quiet",
        ],
        "the --cases list",
    );
    assert_eq!(
        std::fs::read_to_string(&cases).unwrap(),
        "options.speed\n528.0\n"
    );
    assert_eq!(std::fs::read(&model).unwrap(), before);
    assert_eq!(std::fs::read(&data).unwrap(), data_before);
}

#[cfg(unix)]
#[test]
fn export_does_not_follow_a_planted_symlink_and_leaves_only_the_fmu() {
    let dir = tmp("planted");
    let model = problem1(&dir, |_| {});
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    let out = dir.join("m.fmu");
    // Where the export of today's main wrote its archive before renaming it.
    std::os::unix::fs::symlink(&victim, dir.join("m.fmu.partial")).unwrap();
    let o = run(&["export", s(&model), "-o", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    let f = std::fs::File::open(&out).unwrap();
    assert!(zip::ZipArchive::new(f).is_ok());
    assert_eq!(
        names_in(&dir),
        ["data", "m.fmu", "m.fmu.partial", "m.json", "victim.txt"]
    );
    // `ssp` the same.
    std::os::unix::fs::symlink(&victim, dir.join("s.ssp.partial")).unwrap();
    let o = run(&["ssp", "--fmu", s(&out), "-o", s(&dir.join("s.ssp"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert_eq!(
        names_in(&dir),
        [
            "data",
            "m.fmu",
            "m.fmu.partial",
            "m.json",
            "s.ssp",
            "s.ssp.partial",
            "victim.txt"
        ]
    );
}

#[test]
fn a_data_file_clashing_with_the_packed_model_is_refused_and_nothing_is_left() {
    let dir = tmp("clash");
    let model = problem1(&dir, |m| {
        m["roughness"][0]["file"] = json!("model.json");
    });
    std::fs::copy(dir.join("data/problem1_wall.csv"), dir.join("model.json")).unwrap();
    let before = names_in(&dir);
    let o = run(&["export", s(&model), "-o", s(&dir.join("m.fmu"))]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("$.roughness[0].file") && e.contains("model.json"),
        "{e}"
    );
    assert!(!e.contains("Duplicate filename"), "{e}");
    assert_eq!(names_in(&dir), before, "a failed export left files behind");
}

#[test]
fn data_files_differing_only_in_case_are_refused_naming_both() {
    let dir = tmp("case");
    let model = problem1(&dir, |m| {
        let mut second = m["roughness"][0].clone();
        second["name"] = json!("wall_ramp_2");
        second["file"] = json!("data/PROBLEM1_WALL.csv");
        m["roughness"].as_array_mut().unwrap().push(second);
    });
    std::fs::copy(
        dir.join("data/problem1_wall.csv"),
        dir.join("data/PROBLEM1_WALL.csv"),
    )
    .unwrap();
    let o = run(&["export", s(&model), "-o", s(&dir.join("m.fmu"))]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("$.roughness[1].file") && e.contains("$.roughness[0].file"),
        "{e}"
    );
    assert!(!dir.join("m.fmu").exists());
}

#[test]
fn one_data_file_named_twice_is_packed_once_and_the_fmu_runs() {
    use fmi::fmi2::import::Fmi2Import;
    use fmi::fmi2::instance::{CoSimulation, Common};
    let dir = tmp("dup");
    let model = problem1(&dir, |m| {
        let mut second = m["roughness"][0].clone();
        second["name"] = json!("wall_ramp_2");
        second["file"] = json!("./data/problem1_wall.csv");
        m["roughness"].as_array_mut().unwrap().push(second);
    });
    let fmu = dir.join("m.fmu");
    let o = run(&["export", s(&model), "-o", s(&fmu)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut z = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    let packed: Vec<String> = z
        .file_names()
        .filter_map(|n| n.ok().map(|n| n.into_owned()))
        .filter(|n| n.contains("problem1_wall"))
        .collect();
    assert_eq!(packed, ["resources/data/problem1_wall.csv"]);
    let mut csv = String::new();
    z.by_name("resources/data/problem1_wall.csv")
        .unwrap()
        .read_to_string(&mut csv)
        .unwrap();
    assert_eq!(
        csv,
        std::fs::read_to_string(dir.join("data/problem1_wall.csv")).unwrap()
    );
    // The packed model finds its data files by the names it uses.
    let import: Fmi2Import = fmi::import::from_path(&fmu).unwrap();
    let mut inst = import.instantiate_cs("dup", false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    for k in 0..20 {
        inst.do_step(k as f64 * 1e-3, 1e-3, true).unwrap();
    }
}

#[cfg(unix)]
#[test]
fn a_data_file_symlinked_out_of_the_model_folder_is_refused() {
    let dir = tmp("symlink");
    let model_dir = dir.join("model");
    let model = problem1(&model_dir, |_| {});
    let secret = dir.join("secret.csv");
    std::fs::rename(model_dir.join("data/problem1_wall.csv"), &secret).unwrap();
    std::os::unix::fs::symlink(&secret, model_dir.join("data/problem1_wall.csv")).unwrap();
    let fmu = model_dir.join("m.fmu");
    let o = run(&["export", s(&model), "-o", s(&fmu)]);
    assert!(!o.status.success(), "a file outside the folder was packed");
    let e = stderr(&o);
    assert!(
        e.contains("$.roughness[0].file") && e.contains("outside"),
        "{e}"
    );
    assert!(!fmu.exists());
}

#[test]
fn identifiers_too_long_for_a_file_name_are_refused() {
    let dir = tmp("longid");
    let model = problem1(&dir, |_| {});
    let id = "a".repeat(300);
    let fmu = dir.join("m.fmu");
    let o = run(&[
        "export",
        s(&model),
        "-o",
        s(&fmu),
        "--model-identifier",
        &id,
    ]);
    assert!(!o.status.success(), "a 300-byte identifier was accepted");
    let e = stderr(&o);
    assert!(e.contains("300 bytes") && e.contains("at most 200"), "{e}");
    assert!(!fmu.exists());
    // The default identifier from a long file name, the same.
    let long = dir.join(format!("{}.json", "b".repeat(240)));
    std::fs::copy(&model, &long).unwrap();
    let o = run(&["export", s(&long), "-o", s(&fmu)]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("at most 200"), "{}", stderr(&o));
    // At the limit it packs.
    let o = run(&[
        "export",
        s(&model),
        "-o",
        s(&fmu),
        "--model-identifier",
        &"c".repeat(200),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

fn temps(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.contains(".tmp") || n.contains(".partial"))
                .collect()
        })
        .unwrap_or_default()
}

#[cfg(unix)]
#[test]
fn sigterm_during_a_long_simulate_leaves_no_temporary_file() {
    let dir = tmp("sigterm");
    // Hours of simulated time, sampled sparsely: minutes of computing, little memory.
    let model = problem1(&dir, |m| {
        m["options"]["end_time"] = json!(1e5);
        m["outputs"]["interval"] = json!(10.0);
    });
    let out = dir.join("out");
    let mut child = gw()
        .args(["simulate", s(&model), "--out", s(&out), "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while temps(&out).is_empty() {
        if t0.elapsed() > Duration::from_secs(30) || child.try_wait().unwrap().is_some() {
            let _ = child.kill();
            let _ = child.wait();
            panic!("no temporary results file appeared while the run went on");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let st = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let t0 = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if t0.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("simulate did not end on SIGTERM");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert_eq!(status.code(), Some(128 + 15), "{err}");
    assert_eq!(temps(&out), Vec::<String>::new());
    assert!(!out.join("results.csv").exists());
}

/// Run `args` with standard output a pipe whose reader is already gone.
fn into_closed_pipe(args: &[&str]) -> (Option<i32>, String) {
    let mut child = gw()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    (child.wait().unwrap().code(), err)
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let (code, err) = into_closed_pipe(&["schema"]);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(code, Some(141), "{err}");
    let dir = tmp("pipe");
    let model = problem1(&dir, |_| {});
    let out = dir.join("out");
    let (code, err) = into_closed_pipe(&["simulate", s(&model), "--out", s(&out), "--quiet"]);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(code, Some(141), "{err}");
    // The files were complete before anything was printed.
    assert!(out.join("summary.txt").is_file());
    // `guideway schema | head -c1`, as a shell runs it.
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "'{}' schema | head -c1 >/dev/null",
            env!("CARGO_BIN_EXE_guideway")
        ))
        .output()
        .unwrap();
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_device_gives_a_clear_message() {
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let o = gw().arg("schema").stdout(full()).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("cannot write to standard output") && e.contains("No space left on device"),
        "{e}"
    );
    assert!(!e.contains("panicked"), "{e}");
    // A state file onto the device itself: refused, the device left alone.
    let dir = tmp("full");
    let model = problem1(&dir, |_| {});
    let o = run(&[
        "simulate",
        s(&model),
        "--out",
        s(&dir.join("out")),
        "--quiet",
        "--save-state",
        "/dev/full",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    assert!(!std::fs::metadata("/dev/full")
        .unwrap()
        .file_type()
        .is_file());
}

#[test]
fn export_of_a_model_named_without_a_folder_packs_its_data_files() {
    // `guideway export m.json` run in the model's folder: the folder the data files are found
    // in is the current one (a bare name's parent is "", which cannot be canonicalized).
    let dir = tmp("export-bare-name");
    problem1(&dir, |_| {});
    let o = gw()
        .current_dir(&dir)
        .args(["export", "m.json", "-o", "m.fmu"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let mut zip = zip::ZipArchive::new(std::fs::File::open(dir.join("m.fmu")).unwrap()).unwrap();
    assert!(zip.by_name("resources/data/problem1_wall.csv").is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}
