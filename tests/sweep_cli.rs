//! `guideway sweep` as a user runs it: the one bound on the number of cases, seeds alone as a
//! Monte Carlo sweep, a journal keyed by the data files' contents too, the output folder's lock,
//! and case lists that name a column twice.

use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::{Child, Output, Stdio};

mod common;
use common::gw;

fn run(args: &[&str]) -> Output {
    gw().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A unit mass on a spring (k = 4e4 N/m, f0 = 31.8 Hz) loaded by a force table read from
/// `load.csv`: milliseconds per case.
fn spring_model(dir: &Path, load: &str) -> PathBuf {
    std::fs::write(dir.join("load.csv"), load).unwrap();
    let m = serde_json::json!({
        "units": "SI",
        "nodes": [{"name": "m", "components": ["z"]}],
        "elements": [
            {"type": "mass", "name": "mass", "node": "m", "mass": 1.0},
            {"type": "spring", "name": "k", "b": {"node": "m"}, "direction": "z", "k": 4.0e4}
        ],
        "forces": [{"node": "m", "direction": "z", "history": {"type": "table", "file": "load.csv"}}],
        "options": {"integrator": {"method": "rk4"}, "step": 1e-4, "end_time": 0.2},
        "outputs": {"channels": ["m.z"]}
    });
    let p = dir.join("spring.json");
    std::fs::write(&p, m.to_string()).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Seeds and grid points share one bound (1e6 cases), checked before anything is allocated
/// or written: 1e9 seeds once asked for a 56 GB vector, 2^64 - 1 overflowed its capacity.
#[test]
fn seeds_and_grids_share_one_bound_on_the_number_of_cases() {
    let d = tempfile::tempdir().unwrap();
    let m = spring_model(d.path(), "t,f\n0,0\n1,1\n");
    let out = d.path().join("out");
    let base = [
        "sweep",
        s(&m),
        "--metric",
        "max(m.z)",
        "--out",
        s(&out),
        "--quiet",
    ];
    let cases: [(&[&str], &str); 4] = [
        (
            &["--param", "elements.k.k=1,2", "--seeds", "1000000000"],
            "2 grid points x 1e9 seeds = 2e9 cases",
        ),
        (
            &[
                "--param",
                "elements.k.k=1",
                "--seeds",
                "18446744073709551615",
            ],
            "= 1.8446744073709552e19 cases",
        ),
        (
            &[
                "--param",
                "elements.k.k=1:1000:1",
                "--param",
                "options.step=1:1001:1",
            ],
            "1.001e6 grid points x 1 seeds = 1.001e6 cases",
        ),
        (
            &[
                "--param",
                "elements.k.k=1:1000:1",
                "--param",
                "options.step=1:1000:1",
                "--seeds",
                "2",
            ],
            "1e6 grid points x 2 seeds = 2e6 cases",
        ),
    ];
    for (extra, want) in cases {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        let t = std::time::Instant::now();
        let o = run(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {e}");
        assert!(e.contains(want), "{extra:?}: {e}");
        assert!(
            e.contains("limit of 1e6 cases") && e.contains("split it"),
            "{e}"
        );
        assert!(t.elapsed().as_secs_f64() < 10.0, "{extra:?}: refused late");
        assert!(!out.exists(), "{extra:?}: wrote {}", out.display());
    }
    // --print-cases (the Dask runner's expansion) is bounded the same way.
    let o = run(&[
        "sweep",
        s(&m),
        "--metric",
        "max(m.z)",
        "--seeds",
        "18446744073709551615",
        "--param",
        "elements.k.k=1",
        "--print-cases",
    ]);
    assert!(stderr(&o).contains("limit of 1e6 cases"), "{}", stderr(&o));
}

/// `--seeds` alone sweeps the model as it is over the seeds: the rows equal those of the same
/// seeds at a one-value grid point that is the model's own speed.
#[test]
fn seeds_alone_are_a_monte_carlo_sweep() {
    let d = tempfile::tempdir().unwrap();
    let ex = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/quarter_car_iso8608.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(ex).unwrap()).unwrap();
    v["options"]["end_time"] = serde_json::json!(1.0);
    let speed = v["options"]["speed"].as_f64().unwrap();
    let m = d.path().join("qc.json");
    std::fs::write(&m, v.to_string()).unwrap();
    let (a, b) = (d.path().join("a"), d.path().join("b"));
    let metric = "aw(body.z.acc)";
    let o = run(&[
        "sweep",
        s(&m),
        "--seeds",
        "3",
        "--metric",
        metric,
        "--out",
        s(&a),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let p = format!("options.speed={speed:?}");
    let o = run(&[
        "sweep",
        s(&m),
        "--param",
        &p,
        "--seeds",
        "3",
        "--metric",
        metric,
        "--out",
        s(&b),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = |dir: &Path| -> Vec<(String, String)> {
        let t = std::fs::read_to_string(dir.join("cases.csv")).unwrap();
        t.lines()
            .skip(1)
            .map(|l| {
                let c: Vec<&str> = l.split(',').collect();
                // seed and metric: the columns after the parameters.
                let n = c.len();
                (c[n - 4].to_string(), c[n - 3].to_string())
            })
            .collect()
    };
    let (ra, rb) = (rows(&a), rows(&b));
    assert_eq!(ra.len(), 3);
    assert_eq!(ra, rb);
    assert_eq!(
        ra.iter().map(|r| r.0.as_str()).collect::<Vec<_>>(),
        ["1", "2", "3"]
    );
    assert!(
        ra[0].1 != ra[1].1,
        "two seeds gave the same {metric}: {ra:?}"
    );
    let head = std::fs::read_to_string(a.join("cases.csv")).unwrap();
    assert!(
        head.starts_with("case,seed,aw(body.z.acc),status,error\n"),
        "{head}"
    );
}

/// The journal's fingerprint covers the contents of the data files: after load.csv changed a
/// rerun is refused instead of reporting the old results, and `--print-fingerprint` (what the
/// Dask runner keys its journal by) is the journal's and changes with the file.
#[test]
fn a_changed_data_file_is_a_different_sweep() {
    let d = tempfile::tempdir().unwrap();
    let m = spring_model(d.path(), "t,f\n0,100\n1,100\n");
    let out = d.path().join("out");
    let args = |extra: &[&'static str]| -> Vec<String> {
        let mut a: Vec<String> = [
            "sweep",
            s(&m),
            "--param",
            "elements.k.k=4e4,1e5",
            "--metric",
            "max(m.z)",
            "--out",
            s(&out),
            "--quiet",
        ]
        .iter()
        .map(|x| x.to_string())
        .collect();
        a.extend(extra.iter().map(|x| x.to_string()));
        a
    };
    let go = |a: Vec<String>| gw().args(a).output().unwrap();
    let fp = |o: Output| String::from_utf8(o.stdout).unwrap().trim().to_string();
    let o = go(args(&[]));
    assert!(o.status.success(), "{}", stderr(&o));
    let first = std::fs::read_to_string(out.join("cases.csv")).unwrap();
    // max z under a 100 N step load: twice the static deflection 100 / k.
    let z0: f64 = first
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(3)
        .unwrap()
        .parse()
        .unwrap();
    assert!((z0 / (2.0 * 100.0 / 4e4) - 1.0).abs() < 1e-3, "{first}");
    let journal = std::fs::read_to_string(out.join("journal.jsonl")).unwrap();
    let fp1 = fp(go(args(&["--print-fingerprint"])));
    assert_eq!(fp1.len(), 32);
    assert!(journal.lines().next().unwrap().contains(&fp1), "{journal}");
    // Unchanged: the rerun resumes (nothing to run).
    let o = go(args(&[]));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("2 taken from the journal"));
    // Same model text, another load in the file.
    std::fs::write(d.path().join("load.csv"), "t,f\n0,200\n1,200\n").unwrap();
    let fp2 = fp(go(args(&["--print-fingerprint"])));
    assert_ne!(fp1, fp2);
    let o = go(args(&[]));
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("belongs to a different sweep"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(out.join("cases.csv")).unwrap(),
        first
    );
}

/// A sweep into a folder another sweep is using (its lock is held, here by the test) is
/// refused with a clear message and touches nothing; once the lock is free the same command
/// runs to completion.
/// Holds a sweep lock in a child process (this test binary running `hold_sweep_lock`). A lock
/// taken in the test process itself is not released by dropping it while a parallel test is
/// between fork and exec: the forked child shares the locked descriptor until its exec closes it,
/// and a sweep started in that moment was refused as busy.
struct LockHolder(Child);

impl LockHolder {
    fn new(lock: &Path) -> LockHolder {
        let mut c = std::process::Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "hold_sweep_lock", "--ignored", "--nocapture"])
            .env(HOLD_LOCK, lock)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let out = std::io::BufReader::new(c.stdout.take().unwrap());
        let held = out.lines().map_while(|l| l.ok()).any(|l| l == "locked");
        assert!(held, "the lock holder did not take {}", lock.display());
        LockHolder(c)
    }

    /// Release the lock: the holder is gone (and its descriptor with it) when this returns.
    fn release(self) {}
}

impl Drop for LockHolder {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// The lock file `hold_sweep_lock` locks.
const HOLD_LOCK: &str = "GUIDEWAY_TEST_HOLD_LOCK";

/// Not a test: the process behind [`LockHolder`]; holds the lock until killed or stdin closes.
#[test]
#[ignore = "the helper process of LockHolder"]
fn hold_sweep_lock() {
    let Some(path) = std::env::var_os(HOLD_LOCK) else {
        return;
    };
    let f = std::fs::File::create(path).unwrap();
    f.try_lock().unwrap();
    println!("locked");
    let _ = std::io::read_to_string(std::io::stdin());
}

#[test]
fn a_second_sweep_into_a_busy_folder_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let m = spring_model(d.path(), "t,f\n0,0\n1,1\n");
    let out = d.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    let lock = LockHolder::new(&out.join("sweep.lock"));
    let args = [
        "sweep",
        s(&m),
        "--param",
        "elements.k.k=4e4,1e5",
        "--metric",
        "max(m.z)",
        "--out",
        s(&out),
        "--quiet",
    ];
    let o = run(&args);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("another sweep is running into this directory"),
        "{e}"
    );
    assert!(!out.join("journal.jsonl").exists());
    lock.release();
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("cases.csv").exists());

    // Two at once, for real: whichever starts second is refused, the other completes.
    let out2 = d.path().join("out2");
    let argv: Vec<String> = args
        .iter()
        .map(|a| {
            if *a == s(&out) {
                s(&out2).to_string()
            } else {
                a.to_string()
            }
        })
        .chain(["--param".into(), "options.end_time=0.5:5:0.5".into()])
        .collect();
    let kids: Vec<_> = (0..2)
        .map(|_| {
            gw().args(&argv)
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let outs: Vec<Output> = kids
        .into_iter()
        .map(|k| k.wait_with_output().unwrap())
        .collect();
    let refused = outs
        .iter()
        .filter(|o| stderr(o).contains("another sweep is running"))
        .count();
    let ok = outs.iter().filter(|o| o.status.success()).count();
    // Both may succeed only if one finished before the other started (then it resumed all).
    assert!(
        (refused, ok) == (1, 1)
            || (ok == 2
                && outs
                    .iter()
                    .any(|o| String::from_utf8_lossy(&o.stdout).contains("20 taken from"))),
        "{:?}",
        outs.iter().map(stderr).collect::<Vec<_>>()
    );
    let csv = std::fs::read_to_string(out2.join("cases.csv")).unwrap();
    assert_eq!(csv.lines().count(), 21, "{csv}");
}

/// A case list naming a column twice (and a grid naming a path twice) is refused: the last
/// column silently won.
#[test]
fn a_parameter_named_twice_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let m = spring_model(d.path(), "t,f\n0,0\n1,1\n");
    let list = d.path().join("list.csv");
    std::fs::write(&list, "elements.k.k, seed_x ,elements.k.k\n1e4,1,2e4\n").unwrap();
    let o = run(&[
        "sweep",
        s(&m),
        "--cases",
        s(&list),
        "--metric",
        "max(m.z)",
        "--print-cases",
    ]);
    let e = stderr(&o);
    assert!(!o.status.success());
    assert!(
        e.contains("list.csv: line 1: column \"elements.k.k\" appears twice (columns 1 and 3)"),
        "{e}"
    );
    std::fs::write(&list, "seed,elements.k.k,seed\n1,1e4,2\n").unwrap();
    let o = run(&[
        "sweep",
        s(&m),
        "--cases",
        s(&list),
        "--metric",
        "max(m.z)",
        "--print-cases",
    ]);
    assert!(
        stderr(&o).contains("column \"seed\" appears twice"),
        "{}",
        stderr(&o)
    );
    let o = run(&[
        "sweep",
        s(&m),
        "--param",
        "elements.k.k=1e4",
        "--param",
        "elements.k.k=2e4",
        "--metric",
        "max(m.z)",
        "--print-cases",
    ]);
    assert!(
        stderr(&o).contains("parameter elements.k.k is given twice"),
        "{}",
        stderr(&o)
    );
}
