//! Long fuzzing runs of the model-file reader (issue 5): `fuzz_model [N] [SEED]`.
//!
//! Generates N cases (default 1,000,000) from SEED (default 1), prints progress, cases per
//! second and the counts of ok / error / panic, minimizes one reproducer per violation and writes
//! it to `target/fuzz-findings/`. Exit status: 0 when no panic and no other violation was seen,
//! 1 otherwise (known panics included; `--allow-known` tolerates those), 2 on bad arguments,
//! 3 when a case hangs (the watchdog prints the input). Use `scripts/fuzz-model`.
//!
//! The repository (its `examples/` are the seeds, its `target/fuzz-findings/` takes the
//! findings) is `--repo DIR`, else the current directory: nothing of the build machine is baked in.

use guideway_fuzz as harness;
use std::path::PathBuf;
use std::time::Duration;

fn main() {
    std::process::exit(real_main());
}

fn real_main() -> i32 {
    let mut pos = Vec::new();
    let mut allow_known = false;
    let mut repo = PathBuf::from(".");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--allow-known" => allow_known = true,
            "--case" => match args.next() {
                Some(f) => return one_case(&PathBuf::from(f)),
                None => return usage("--case needs a file"),
            },
            "--repo" => match args.next() {
                Some(r) => repo = PathBuf::from(r),
                None => return usage("--repo needs a directory"),
            },
            "-h" | "--help" => {
                println!("usage: fuzz_model [N] [SEED] [--allow-known] [--repo DIR] | fuzz_model --case FILE");
                return 0;
            }
            _ => pos.push(a),
        }
    }
    let n: u64 = match pos.first().map(|s| s.replace('_', "").parse()) {
        None => 1_000_000,
        Some(Ok(n)) => n,
        Some(Err(_)) => return usage("N must be a whole number"),
    };
    let seed: u64 = match pos.get(1).map(|s| s.parse()) {
        None => 1,
        Some(Ok(s)) => s,
        Some(Err(_)) => return usage("SEED must be a whole number"),
    };
    if !repo.join("examples").is_dir() {
        return usage(&format!(
            "{} has no examples/ (run it in the repository or give --repo DIR)",
            repo.display()
        ));
    }
    let (seeds, invalid) = harness::load_seeds(&repo);
    println!(
        "fuzz_model: {} seed models from {} ({} of them invalid as given: {:?})",
        seeds.len(),
        repo.display(),
        invalid.len(),
        invalid
    );
    let findings_dir = fresh_findings_dir(&repo);
    let hb = harness::Heartbeat::default();
    harness::watchdog(
        &hb,
        Duration::from_secs(20),
        Some(findings_dir.join("hang.json")),
    );
    let slot = harness::install_hook();
    let worker = std::thread::Builder::new()
        .name(harness::WORKER.into())
        .spawn(move || {
            let rep = harness::run(n, seed, &repo, &seeds, &slot, &hb, |r| {
                eprintln!(
                    "  {} cases, {:.0}/s, ok {}, error {}, panic {}, other violations {}",
                    r.cases,
                    r.cases_per_second(),
                    r.ok,
                    r.error,
                    r.panics,
                    r.other_violations
                );
            });
            // Shrink each finding's smallest input before reporting it.
            let mut out = Vec::new();
            for (k, f) in rep.findings.values().enumerate() {
                let small = harness::minimize(
                    &f.smallest,
                    &f.base_dir,
                    f.run,
                    harness::Limits::default(),
                    &slot,
                    3000,
                );
                let file = findings_dir.join(format!("finding-{k}.json"));
                let _ = std::fs::write(&file, &small);
                out.push((f.clone(), small, file));
            }
            (rep, out)
        });
    let (rep, out) = match worker.map(|h| h.join()) {
        Ok(Ok(r)) => r,
        _ => {
            eprintln!("fuzz_model: the worker thread failed");
            return 1;
        }
    };
    for (f, small, file) in &out {
        println!(
            "\nVIOLATION x{} {}{}\n  {}\n  made by: {}\n  integrated: {}\n  minimized reproducer ({}):\n  {}",
            f.count,
            f.signature,
            f.known.map(|k| format!(" [known: {k}]")).unwrap_or_default(),
            f.message.chars().take(400).collect::<String>(),
            f.how,
            f.run,
            file.display(),
            small.chars().take(2000).collect::<String>()
        );
    }
    println!("{}", rep.summary(seed));
    let bad = if allow_known {
        rep.new_violations()
    } else {
        rep.panics + rep.other_violations
    };
    i32::from(bad > 0)
}

/// `REPO/target/fuzz-findings/`, created, without the findings of an earlier run (they would be
/// mistaken for this one's).
fn fresh_findings_dir(repo: &std::path::Path) -> PathBuf {
    let findings_dir = repo.join("target").join("fuzz-findings");
    let _ = std::fs::create_dir_all(&findings_dir);
    if let Ok(rd) = std::fs::read_dir(&findings_dir) {
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with("finding-") || name == "hang.json" {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    findings_dir
}

/// Check one file as the harness does (integrator included) and print the outcome.
fn one_case(file: &std::path::Path) -> i32 {
    let text = match std::fs::read(file) {
        Ok(b) => String::from_utf8_lossy(&b).into_owned(),
        Err(e) => return usage(&format!("cannot read {}: {e}", file.display())),
    };
    let base = file
        .parent()
        .map(std::path::Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let slot = harness::install_hook();
    let r = std::thread::Builder::new()
        .name(harness::WORKER.into())
        .spawn(move || harness::check_case(&text, &base, true, harness::Limits::default(), &slot))
        .map(|h| h.join());
    match r {
        Ok(Ok(o)) => {
            println!("{o:?}");
            i32::from(matches!(
                o,
                harness::Outcome::Panic { .. }
                    | harness::Outcome::BadError { .. }
                    | harness::Outcome::NaN { .. }
                    | harness::Outcome::Hang { .. }
                    | harness::Outcome::Unsafe { .. }
            ))
        }
        _ => 1,
    }
}

fn usage(msg: &str) -> i32 {
    eprintln!("fuzz_model: {msg}\nusage: fuzz_model [N] [SEED] [--allow-known] [--repo DIR] | fuzz_model --case FILE");
    2
}
