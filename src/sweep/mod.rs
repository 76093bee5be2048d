//! Parameter sweeps and Monte Carlo runs on one machine.
//!
//! A sweep is a model, a set of cases (a grid over model values by path, or a list file; each
//! grid point repeated for N seeds) and scalar metrics of output channels. Every case is built
//! from the model's JSON with its values set through `model::path::set_number`, run to the end
//! in parallel (rayon), and appended to a journal the moment it finishes. Rerunning the same
//! sweep into the same directory runs only the cases the journal lacks. At the end DIR gets
//! cases.csv (sorted by case id, written atomically), summary.txt and SVG plots.
//!
//! A case's result depends only on the model, its values and its seed: each case has its own
//! `Simulation`, nothing is shared between threads but the journal.

pub mod error;
pub mod grid;
pub mod journal;
pub mod metric;
pub mod plot;
pub mod report;

use crate::error::{Error, Result};
use crate::sim::Simulation;
pub use error::{CaseError, MetricError, SweepError};
pub use grid::{Case, CaseSource, ParamSpec, Seeds};
pub use journal::Entry;
pub use metric::Metric;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Everything that defines a sweep, and how its plots look.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// The model file's text, directory (for its data files) and label (for messages).
    pub model_text: String,
    pub base_dir: PathBuf,
    pub model_label: String,
    pub cases: CaseSource,
    /// Seeds per grid point: every roughness entry with a `seed` key gets `base + k`.
    pub seeds: Option<Seeds>,
    pub metrics: Vec<Metric>,
    /// Output directory.
    pub out: PathBuf,
    /// Plot decoration (does not change results).
    pub plot: PlotOptions,
}

/// How the plots are drawn.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlotOptions {
    /// Limit lines: (metric index, value), drawn on that metric's plot and counted in the summary.
    pub limits: Vec<(usize, f64)>,
    /// Vertical marks on the x axis (in plotted units): (x, label).
    pub marks: Vec<(f64, String)>,
    /// Plotted x = value * x_scale (e.g. 3.6 for m/s -> km/h). 0 means 1.
    pub x_scale: f64,
    /// x axis label (default: the first parameter's path).
    pub x_label: Option<String>,
}

/// The raw command-line form of a sweep, turned into a [`SweepSpec`] by [`SweepSpec::from_args`].
///
/// One definition for `guideway sweep` (flattened into its subcommand) and the Dask runner
/// (`python/guideway_dask/cli.py`), whose option names and help text
/// `python/tests/test_dask_cli.py` compares with `guideway sweep --help`. The doc comments
/// below are that help text.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SweepArgs {
    pub model: PathBuf,
    /// `<path>=<start>:<stop>:<step>` or `<path>=<v1>,<v2>,...` (repeat for a grid).
    #[arg(long = "param")]
    pub params: Vec<String>,
    /// A CSV list of cases instead: a header of paths (and optionally `seed`), one row each.
    #[arg(long)]
    pub cases: Option<PathBuf>,
    /// Seeds per grid point: every roughness with a `seed` key gets base_seed + k (alone, a
    /// Monte Carlo run of the model as it is). At most 1e6 cases (points x seeds) per sweep.
    #[arg(long)]
    pub seeds: Option<usize>,
    #[arg(long, default_value_t = 1)]
    pub base_seed: u64,
    /// `max_abs(<channel>)`, `max(...)`, `min(...)`, `rms(...)`, `mean(...)`, `final(...)`,
    /// `aw(...)` (ISO 2631-1 weighted rms, m/s2), `wz(...)` (Sperling's ride index).
    #[arg(long = "metric", required = true)]
    pub metrics: Vec<String>,
    /// `<metric>=<value>`: a limit line on that metric's plot, counted in the summary.
    // The metric as written in `metrics`, or its 0-based index.
    #[arg(long = "limit")]
    pub limits: Vec<String>,
    /// `<x>=<label>`: a vertical mark on the plots (in plotted x units).
    #[arg(long = "mark")]
    pub marks: Vec<String>,
    /// Plotted x = first parameter * this (3.6 turns m/s into km/h).
    #[arg(long)]
    pub x_scale: Option<f64>,
    #[arg(long)]
    pub x_label: Option<String>,
    #[arg(long, short, default_value = "sweep")]
    pub out: PathBuf,
}

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    /// Worker threads (default: rayon's, the number of cores).
    pub jobs: Option<usize>,
    /// Draw a progress bar on stderr (when it is a terminal).
    pub progress: bool,
    /// Test hook: start at most this many new cases, then stop (as an interruption would).
    pub stop_after: Option<usize>,
}

/// What a call of [`run_sweep`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    pub total: usize,
    /// Case ids run by this call, ascending.
    pub ran: Vec<usize>,
    /// Cases found in the journal from earlier calls.
    pub resumed: usize,
    /// Cases finished ok / with an error, over the whole sweep so far.
    pub ok: usize,
    pub failed: usize,
    /// Every case has a result.
    pub complete: bool,
    /// Wall time of this call and its rate (cases run / wall).
    pub wall_seconds: f64,
    pub cases_per_second: f64,
    pub threads: usize,
    /// Files written.
    pub files: Vec<PathBuf>,
}

impl SweepSpec {
    /// Build a spec from command-line strings: reads the model (and the case list), parses the
    /// parameters, metrics, limits and marks.
    pub fn from_args(a: &SweepArgs) -> Result<SweepSpec> {
        let model_text = std::fs::read_to_string(&a.model).map_err(|e| Error::io(&a.model, e))?;
        let base_dir = a
            .model
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Self::from_args_with_model(a, model_text, base_dir, a.model.display().to_string())
    }

    /// [`SweepSpec::from_args`] with the model given (its text, data-file directory and label)
    /// instead of read from `a.model`: the Python package sweeps models held in memory.
    pub fn from_args_with_model(
        a: &SweepArgs,
        model_text: String,
        base_dir: PathBuf,
        model_label: String,
    ) -> Result<SweepSpec> {
        let cases = case_source(a)?;
        let metrics: Vec<Metric> = a
            .metrics
            .iter()
            .map(|m| Metric::parse(m))
            .collect::<Result<_>>()?;
        if metrics.is_empty() {
            return Err(SweepError::NoMetric.into());
        }
        let limits = a
            .limits
            .iter()
            .map(|l| parse_limit(l, &metrics))
            .collect::<Result<_>>()?;
        let marks = a
            .marks
            .iter()
            .map(|m| parse_mark(m))
            .collect::<Result<_>>()?;
        Ok(SweepSpec {
            model_text,
            base_dir,
            model_label,
            cases,
            seeds: a.seeds.map(|count| Seeds {
                count,
                base: a.base_seed,
            }),
            metrics,
            out: a.out.clone(),
            plot: PlotOptions {
                limits,
                marks,
                x_scale: a.x_scale.unwrap_or(1.0),
                x_label: a.x_label.clone(),
            },
        })
    }

    /// A hash of everything a case's result depends on: the guideway version, the model text
    /// and label (error messages name it), the contents of every data file the model
    /// references, the parameter paths, every case's values and seed, and the metrics. The
    /// journal is keyed by it; `guideway sweep --print-fingerprint` prints it (the Dask runner
    /// uses that, so that both runners have one definition).
    pub fn fingerprint(&self) -> Result<String> {
        let cases = self.cases.cases(self.seeds)?;
        let base = parse_model(self)?;
        let sim = probe_simulation(self, &base, &metric_channels(self))?;
        Ok(self.fingerprint_with(&cases, &sim.data_files()))
    }

    /// [`SweepSpec::fingerprint`] given the cases and the model's data files (relative to
    /// `base_dir`). A file that cannot be read is hashed as such (its cases will fail, and
    /// rerun once it is there).
    fn fingerprint_with(&self, cases: &[Case], data_files: &[PathBuf]) -> String {
        use sha2::{Digest, Sha256};
        let mut h = Sha256::new();
        h.update(b"guideway-sweep-2\0");
        h.update(env!("CARGO_PKG_VERSION").as_bytes());
        h.update([0]);
        h.update(self.model_label.as_bytes());
        h.update([0]);
        h.update(self.model_text.as_bytes());
        h.update([0]);
        for f in data_files {
            h.update(f.to_string_lossy().as_bytes());
            h.update([0]);
            match std::fs::read(self.base_dir.join(f)) {
                Ok(bytes) => {
                    h.update((bytes.len() as u64).to_le_bytes());
                    h.update(Sha256::digest(&bytes));
                }
                Err(e) => {
                    h.update(u64::MAX.to_le_bytes());
                    h.update(format!("{:?}", e.kind()).as_bytes());
                }
            }
        }
        h.update([1]);
        for p in self.cases.paths() {
            h.update(p.as_bytes());
            h.update([0]);
        }
        for c in cases {
            for v in &c.values {
                h.update(v.to_bits().to_le_bytes());
            }
            h.update(c.seed.map_or(u64::MAX, |s| s).to_le_bytes());
        }
        for m in &self.metrics {
            h.update(m.text.as_bytes());
            h.update([0]);
        }
        h.finalize()
            .iter()
            .take(16)
            .map(|b| format!("{b:02x}"))
            .collect()
    }
}

fn parse_model(spec: &SweepSpec) -> Result<Value> {
    Ok(serde_json::from_str(&spec.model_text).map_err(|e| {
        crate::ModelError::new(
            &spec.model_label,
            format!("line {}, column {}", e.line(), e.column()),
            format!("not valid JSON: {e}"),
        )
    })?)
}

/// The cases of `--param` ranges, a `--cases` list or `--seeds` alone (one of them).
fn case_source(a: &SweepArgs) -> Result<CaseSource> {
    Ok(match (&a.cases, a.params.is_empty()) {
        (Some(_), false) => return Err(SweepError::ParamsAndCases.into()),
        // Seeds alone are a Monte Carlo sweep: one grid point (no parameters), N seeds.
        (None, true) if a.seeds.is_some() => CaseSource::Grid(Vec::new()),
        (None, true) => return Err(SweepError::NothingToSweep.into()),
        (Some(p), true) => {
            let text = std::fs::read_to_string(p).map_err(|e| Error::io(p, e))?;
            CaseSource::read_list(&text, &p.display().to_string())?
        }
        (None, false) => CaseSource::Grid(
            a.params
                .iter()
                .map(|p| ParamSpec::parse(p))
                .collect::<Result<_>>()?,
        ),
    })
}

/// `--limit <metric>=<value>`: (index of the metric, value); the metric as written in a
/// `--metric` (or its 0-based index).
fn parse_limit(l: &str, metrics: &[Metric]) -> Result<(usize, f64)> {
    let bad = |message: String| SweepError::Option {
        option: "--limit",
        text: l.to_string(),
        message,
    };
    let (m, v) = l
        .rsplit_once('=')
        .ok_or_else(|| bad("expected <metric>=<value>".into()))?;
    let v: f64 = v
        .trim()
        .parse()
        .map_err(|_| bad(format!("\"{v}\" is not a number")))?;
    let wanted = Metric::parse(m)
        .map(|x| x.text)
        .unwrap_or_else(|_| m.trim().to_string());
    let k = metrics
        .iter()
        .position(|x| x.text == wanted)
        .or_else(|| {
            m.trim()
                .parse::<usize>()
                .ok()
                .filter(|&k| k < metrics.len())
        })
        .ok_or_else(|| bad(format!("\"{m}\" is not one of the --metric expressions")))?;
    Ok((k, v))
}

/// `--mark <x>=<label>` (or `<x>`): a vertical mark at x.
fn parse_mark(m: &str) -> Result<(f64, String)> {
    let (x, label) = m.split_once('=').unwrap_or((m, ""));
    let x: f64 = x.trim().parse().map_err(|_| SweepError::Option {
        option: "--mark",
        text: m.to_string(),
        message: format!("\"{x}\" is not a number"),
    })?;
    Ok((x, label.to_string()))
}

/// The metric channels, each once, in first-use order.
fn metric_channels(spec: &SweepSpec) -> Vec<String> {
    let mut channels: Vec<String> = Vec::new();
    for m in &spec.metrics {
        if !channels.contains(&m.channel) {
            channels.push(m.channel.clone());
        }
    }
    channels
}

/// The model as every case builds it, without the case's values: what fails here would fail
/// every case.
fn probe_simulation(spec: &SweepSpec, base: &Value, channels: &[String]) -> Result<Simulation> {
    let probe = Case {
        id: 0,
        point: 0,
        values: Vec::new(),
        seed: None,
    };
    let v = case_model(base, &[], &probe, &[], channels)
        .map_err(|e| SweepError::CaseModel(Box::new(e)))?;
    Simulation::from_json_str(&v.to_string(), &spec.base_dir, &spec.model_label)
}

/// The model value with the case's values and seed set, outputs cut to the metric channels.
fn case_model(
    base: &Value,
    paths: &[String],
    case: &Case,
    seed_paths: &[String],
    channels: &[String],
) -> std::result::Result<Value, CaseError> {
    let mut v = base.clone();
    for (p, &x) in paths.iter().zip(&case.values) {
        crate::model::path::set_number(&mut v, p, x).map_err(|source| CaseError::Parameter {
            path: p.clone(),
            value: x,
            source,
        })?;
    }
    if let Some(s) = case.seed {
        for p in seed_paths {
            crate::model::path::set_number(&mut v, p, s as f64).map_err(|source| {
                CaseError::Seed {
                    path: p.clone(),
                    seed: s,
                    source,
                }
            })?;
        }
    }
    // Only the metric channels are recorded: the sweep keeps no time histories.
    let outputs = v
        .as_object_mut()
        .ok_or(CaseError::NotAnObject)?
        .entry("outputs")
        .or_insert_with(|| serde_json::json!({}));
    if let Some(o) = outputs.as_object_mut() {
        o.insert("channels".into(), serde_json::json!(channels));
        o.remove("plots");
    }
    Ok(v)
}

/// Run one case to completion; never panics outward (a panic is recorded as the case's error).
fn run_case(
    spec: &SweepSpec,
    base: &Value,
    paths: &[String],
    seed_paths: &[String],
    channels: &[String],
    case: &Case,
) -> Entry {
    let started = std::time::Instant::now();
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        case_metrics(spec, base, paths, seed_paths, channels, case)
    }))
    .unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        Err(CaseError::Panic(msg))
    });
    let (metrics, error) = match result {
        Ok(m) => (m, None),
        // The journal boundary: a case's error is stored as its text.
        Err(e) => (vec![None; spec.metrics.len()], Some(e.to_string())),
    };
    Entry {
        case: case.id,
        params: case.values.clone(),
        seed: case.seed,
        metrics,
        error,
        seconds: started.elapsed().as_secs_f64(),
    }
}

/// One case's metrics (`None` where not finite).
fn case_metrics(
    spec: &SweepSpec,
    base: &Value,
    paths: &[String],
    seed_paths: &[String],
    channels: &[String],
    case: &Case,
) -> std::result::Result<Vec<Option<f64>>, CaseError> {
    let v = case_model(base, paths, case, seed_paths, channels)?;
    let mut sim = Simulation::from_json_str(&v.to_string(), &spec.base_dir, &spec.model_label)?;
    let rec = sim.run(|_| {})?;
    let to_m = crate::units::unit_of(sim.units(), crate::units::Quantity::Length).factor;
    spec.metrics
        .iter()
        .map(|m| {
            let col = rec
                .column(&m.channel)
                .ok_or_else(|| CaseError::NotRecorded {
                    metric: m.text.clone(),
                    channel: m.channel.clone(),
                })?;
            let x = m.eval_in(&rec.time, &col, to_m)?;
            Ok(x.is_finite().then_some(x))
        })
        .collect()
}

/// Paths `roughness.<name>.seed` of every roughness entry that has a `seed` key.
pub fn seed_paths(model: &Value) -> Vec<String> {
    model
        .get("roughness")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter(|r| r.get("seed").is_some())
                .filter_map(|r| r.get("name").and_then(Value::as_str))
                .map(|n| format!("roughness.{n}.seed"))
                .collect()
        })
        .unwrap_or_default()
}

/// Run (or resume) a sweep; see the module documentation.
pub fn run_sweep(spec: &SweepSpec, opts: &SweepOptions) -> Result<SweepReport> {
    let started = std::time::Instant::now();
    let cases = spec.cases.cases(spec.seeds)?;
    let paths = spec.cases.paths();
    let base = parse_model(spec)?;
    let seed_paths = swept_seed_paths(spec, &base, &cases)?;
    let channels = metric_channels(spec);
    // Fail fast on what would fail every case: a broken model, an unknown channel, a path that
    // is not a numeric model value.
    let sim = probe_simulation(spec, &base, &channels)?;
    check_paths(&sim, &base, &paths)?;
    std::fs::create_dir_all(&spec.out).map_err(|e| {
        Error::io(
            &spec.out,
            format!("cannot create the output directory: {e}"),
        )
    })?;
    // Held until this function returns (dropped with the file): a second sweep into the same
    // directory would run every case again and interleave its journal with this one's.
    let _lock = lock_dir(&spec.out)?;
    let fingerprint = spec.fingerprint_with(&cases, &sim.data_files());
    let (journal, done) =
        journal::Journal::open(&spec.out.join("journal.jsonl"), &fingerprint, cases.len())?;
    check_resumed(spec, &cases, &done)?;
    let resumed = done.len();
    let todo: Vec<&Case> = cases.iter().filter(|c| !done.contains_key(&c.id)).collect();
    let job = CaseJob {
        spec,
        base: &base,
        paths: &paths,
        seed_paths: &seed_paths,
        channels: &channels,
    };
    let (new, threads) = run_cases(&job, opts, &todo, journal, (cases.len(), resumed))?;
    let mut ran: Vec<usize> = new.iter().map(|e| e.case).collect();
    ran.sort_unstable();
    let mut all = done;
    for e in new {
        all.insert(e.case, e);
    }
    let wall = started.elapsed().as_secs_f64();
    let ok = all.values().filter(|e| e.error.is_none()).count();
    let mut rep = SweepReport {
        total: cases.len(),
        ran,
        resumed,
        ok,
        failed: all.len() - ok,
        complete: all.len() == cases.len(),
        wall_seconds: wall,
        cases_per_second: 0.0,
        threads,
        files: Vec::new(),
    };
    rep.cases_per_second = if wall > 0.0 {
        rep.ran.len() as f64 / wall
    } else {
        0.0
    };
    let entries: Vec<&Entry> = all.values().collect();
    rep.files = report::write_all(spec, &cases, &entries, &rep)?;
    Ok(rep)
}

/// The model's seed keys when the sweep sets seeds (refused when it has none), else none.
fn swept_seed_paths(spec: &SweepSpec, base: &Value, cases: &[Case]) -> Result<Vec<String>> {
    if spec.seeds.is_none() && !cases.iter().any(|c| c.seed.is_some()) {
        return Ok(Vec::new());
    }
    let s = seed_paths(base);
    if s.is_empty() {
        return Err(SweepError::NoSeedKey {
            model: spec.model_label.clone(),
        }
        .into());
    }
    Ok(s)
}

/// Every swept path is a numeric value of the model as written or as loaded (defaults filled).
fn check_paths(sim: &Simulation, base: &Value, paths: &[String]) -> Result<()> {
    for p in paths {
        crate::model::path::get_number_or_default(base, sim.model(), p).map_err(|e| {
            SweepError::Parameter {
                path: p.clone(),
                message: e.to_string(),
            }
        })?;
    }
    Ok(())
}

/// The journal's cases are this sweep's: same values (to the bit) and seed under each id.
fn check_resumed(
    spec: &SweepSpec,
    cases: &[Case],
    done: &std::collections::BTreeMap<usize, Entry>,
) -> Result<()> {
    for (id, e) in done {
        let c = &cases[*id];
        let same = e.params.len() == c.values.len()
            && e.params
                .iter()
                .zip(&c.values)
                .all(|(a, b)| a.to_bits() == b.to_bits())
            && e.seed == c.seed;
        if !same {
            return Err(Error::io(
                spec.out.join("journal.jsonl"),
                format!(
                    "case {id} in the journal has other parameters than this sweep's case {id}"
                ),
            ));
        }
    }
    Ok(())
}

/// What every case of one sweep is built from.
struct CaseJob<'a> {
    spec: &'a SweepSpec,
    base: &'a Value,
    paths: &'a [String],
    seed_paths: &'a [String],
    channels: &'a [String],
}

/// Run `todo` on the thread pool, appending each entry to the journal as it finishes; the
/// first journal failure stops new cases and is returned. `(total, resumed)` sizes the
/// progress bar. Returns the new entries and the number of threads.
fn run_cases(
    job: &CaseJob,
    opts: &SweepOptions,
    todo: &[&Case],
    journal: journal::Journal,
    (total, resumed): (usize, usize),
) -> Result<(Vec<Entry>, usize)> {
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(j) = opts.jobs {
            b = b.num_threads(j.max(1));
        }
        b.build().map_err(|e| SweepError::Threads(e.to_string()))?
    };
    let threads = pool.current_num_threads();
    let bar = progress_bar(opts.progress, total as u64, resumed as u64);
    let journal = Mutex::new(journal);
    let results = Mutex::new(Vec::<Entry>::new());
    let first_error = Mutex::new(None::<Error>);
    let started_cases = AtomicUsize::new(0);
    pool.install(|| {
        use rayon::prelude::*;
        todo.par_iter().for_each(|c| {
            if opts
                .stop_after
                .is_some_and(|k| started_cases.fetch_add(1, Ordering::SeqCst) >= k)
            {
                return;
            }
            if first_error.lock().map(|e| e.is_some()).unwrap_or(true) {
                return; // the journal cannot be written: stop starting cases
            }
            let e = run_case(
                job.spec,
                job.base,
                job.paths,
                job.seed_paths,
                job.channels,
                c,
            );
            let appended = journal
                .lock()
                .map_err(|_| Error::from(SweepError::JournalPoisoned))
                .and_then(|mut j| j.append(&e));
            match appended {
                Ok(()) => {
                    if let Ok(mut r) = results.lock() {
                        r.push(e);
                    }
                    bar.inc(1);
                }
                Err(err) => {
                    if let Ok(mut f) = first_error.lock() {
                        f.get_or_insert(err);
                    }
                }
            }
        });
    });
    bar.finish_and_clear();
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    Ok((results.into_inner().unwrap_or_default(), threads))
}

/// The lock file of an output directory; the Dask runner takes the same one.
pub const LOCK_FILE: &str = "sweep.lock";

/// Take the exclusive lock of the output directory `out`, or refuse: another sweep holds it.
/// The OS releases it when the process ends, however it ends.
fn lock_dir(out: &Path) -> Result<std::fs::File> {
    let path = out.join(LOCK_FILE);
    let f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| Error::io(&path, e))?;
    match f.try_lock() {
        Ok(()) => Ok(f),
        Err(std::fs::TryLockError::WouldBlock) => Err(SweepError::Busy {
            out: out.to_path_buf(),
            lock: path,
        }
        .into()),
        Err(std::fs::TryLockError::Error(e)) => Err(Error::io(&path, format!("cannot lock: {e}"))),
    }
}

fn progress_bar(show: bool, total: u64, done: u64) -> indicatif::ProgressBar {
    if !show || !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} cases  [{elapsed} elapsed, {eta} left]",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_position(done);
    bar.reset_eta();
    bar
}
