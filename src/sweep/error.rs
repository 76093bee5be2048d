//! The sweep layer's errors: its command-line arguments, case lists, journal and lock.

use crate::error::Error;
use crate::model::path::PathError;
use std::path::PathBuf;
use thiserror::Error;

/// Everything a sweep can refuse before or while it runs (a case's own failure is recorded in
/// the journal instead, as its error text).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SweepError {
    /// A malformed option value: `--param "speed=1:x:2": "x" is not a number`.
    #[error("{option} \"{text}\": {message}")]
    Option {
        option: &'static str,
        text: String,
        message: String,
    },
    /// A bad line of a `--cases` list.
    #[error("{file}: line {line}: {message}")]
    ListLine {
        file: String,
        line: usize,
        message: String,
    },
    #[error("{file}: empty case list")]
    EmptyList { file: String },
    #[error("{file}: no cases")]
    NoCases { file: String },
    #[error("give either --param ranges or a --cases list, not both")]
    ParamsAndCases,
    #[error("nothing to sweep: give --param <path>=<start>:<stop>:<step>, --cases <list.csv> or --seeds <N>")]
    NothingToSweep,
    #[error("give at least one --metric, e.g. max_abs(deck.midspan_acc)")]
    NoMetric,
    #[error("--seeds must be >= 1")]
    NoSeeds,
    #[error("the case list has a seed column: --seeds cannot be used with it")]
    SeedColumnAndSeeds,
    #[error("parameter {path} is given twice: each model value can be swept once")]
    ParamTwice { path: String },
    #[error("--base-seed {base} + --seeds {per}: the last seed overflows a 64-bit integer")]
    SeedOverflow { base: u64, per: usize },
    /// Counts as shown (in full when short, else in `{:e}` form).
    #[error(
        "the sweep has {points} grid points x {per} seeds = {total} cases: more \
         than the limit of {max:e} cases per sweep (every case is held in \
         memory and in the journal); split it into several sweeps, each with its \
         own --out (e.g. sub-ranges of a --param, or --base-seed ranges)"
    )]
    TooManyCases {
        points: String,
        per: String,
        total: String,
        max: usize,
    },
    #[error("{model}: seeds were asked for, but no roughness entry has a \"seed\" key")]
    NoSeedKey { model: String },
    /// A swept path that is not a numeric model value.
    #[error("parameter {path}: {message}")]
    Parameter { path: String, message: String },
    /// The model with the sweep's settings (outputs cut to the metric channels) cannot be made.
    #[error("{0}")]
    CaseModel(Box<CaseError>),
    #[error("cannot start worker threads: {0}")]
    Threads(String),
    #[error("journal lock poisoned")]
    JournalPoisoned,
    #[error("{0}: cannot serialize a journal line")]
    JournalLine(String),
    #[error("{} belongs to a different sweep (the model, parameters, seeds or metrics changed): use another --out directory, or delete the journal to start afresh", .journal.display())]
    ForeignJournal { journal: PathBuf },
    #[error(
        "{}: another sweep is running into this directory (it holds {}): wait for it to \
         finish, or give another --out",
        .out.display(),
        .lock.display()
    )]
    Busy { out: PathBuf, lock: PathBuf },
}

/// Why one case failed. Its text is the case's error in the journal and in cases.csv: the
/// journal stores the text only (an old journal resumes unchanged).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CaseError {
    #[error("parameter {path} = {value}: {source}")]
    Parameter {
        path: String,
        value: f64,
        source: PathError,
    },
    #[error("seed {path} = {seed}: {source}")]
    Seed {
        path: String,
        seed: u64,
        source: PathError,
    },
    #[error("the model is not a JSON object")]
    NotAnObject,
    /// The case's model does not load, or its run fails.
    #[error("{0}")]
    Model(Box<Error>),
    #[error("{metric}: channel \"{channel}\" was not recorded")]
    NotRecorded { metric: String, channel: String },
    #[error("{0}")]
    Metric(#[from] MetricError),
    /// A panic inside the case, caught so that the other cases go on.
    #[error("internal error (panic): {0}")]
    Panic(String),
}

impl From<Error> for CaseError {
    fn from(e: Error) -> Self {
        CaseError::Model(Box::new(e))
    }
}

/// A metric that cannot be evaluated on a case's samples (recorded as the case's error).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MetricError {
    #[error("no samples")]
    NoSamples,
    #[error("fewer than two samples")]
    TooFewSamples,
    #[error("cannot tell the axis of \"{0}\" (want an x, y or z acceleration)")]
    UnknownAxis(String),
    #[error("unknown function {0}")]
    UnknownFunction(String),
    /// The ride-comfort computation refused the signal.
    #[error("{0}")]
    Comfort(String),
    /// Which metric failed: `max_abs(deck.midspan_acc): no samples`.
    #[error("{metric}: {source}")]
    In {
        metric: String,
        source: Box<MetricError>,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{CaseSource, Metric, ParamSpec, Seeds};

    #[test]
    fn sweep_refusals_are_typed_and_read_as_before() {
        // The variant is what a caller matches; the text is what users saw before the types.
        let e = ParamSpec::parse("options.speed=10:5:1").unwrap_err();
        assert!(
            matches!(
                &e,
                Error::Sweep(SweepError::Option {
                    option: "--param",
                    ..
                })
            ),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "--param \"options.speed=10:5:1\": stop 5 is below start 10"
        );
        let e = Metric::parse("peak(x)").unwrap_err();
        assert!(matches!(
            &e,
            Error::Sweep(SweepError::Option {
                option: "--metric",
                ..
            })
        ));
        let e = CaseSource::read_list("# only a comment\n", "list.csv").unwrap_err();
        assert_eq!(
            e,
            Error::Sweep(SweepError::EmptyList {
                file: "list.csv".into()
            })
        );
        assert_eq!(e.to_string(), "list.csv: empty case list");
        let e = CaseSource::read_list("a,b\n1,x\n", "list.csv").unwrap_err();
        assert!(
            matches!(&e, Error::Sweep(SweepError::ListLine { line: 2, .. })),
            "{e:?}"
        );
        let grid = CaseSource::Grid(vec![ParamSpec::parse("a=1,2").unwrap()]);
        let e = grid.count(Some(Seeds { count: 0, base: 1 })).unwrap_err();
        assert_eq!(e, Error::Sweep(SweepError::NoSeeds));
        assert_eq!(e.to_string(), "--seeds must be >= 1");
        let e = grid
            .cases(Some(Seeds {
                count: 2,
                base: u64::MAX,
            }))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "--base-seed {} + --seeds 2: the last seed overflows a 64-bit integer",
                u64::MAX
            )
        );
    }

    #[test]
    fn case_failures_are_typed_and_journaled_as_before() {
        // The journal keeps a case's error as text: the text is what journals held before.
        let base = serde_json::json!({"elements": [{"k": 1.0}]});
        let case = |values: Vec<f64>, seed| crate::sweep::Case {
            id: 0,
            point: 0,
            values,
            seed,
        };
        let paths = ["elements.x.k".to_string()];
        let e =
            crate::sweep::case_model(&base, &paths, &case(vec![2.0], None), &[], &[]).unwrap_err();
        assert!(
            matches!(&e, CaseError::Parameter { value, .. } if *value == 2.0),
            "{e:?}"
        );
        assert!(
            e.to_string().starts_with("parameter elements.x.k = 2: "),
            "{e}"
        );
        let e =
            crate::sweep::case_model(&base, &[], &case(vec![], Some(7)), &paths, &[]).unwrap_err();
        assert!(matches!(&e, CaseError::Seed { seed: 7, .. }), "{e:?}");
        assert!(e.to_string().starts_with("seed elements.x.k = 7: "), "{e}");
        let e =
            crate::sweep::case_model(&serde_json::json!([1]), &[], &case(vec![], None), &[], &[])
                .unwrap_err();
        assert_eq!(e.to_string(), "the model is not a JSON object");
        assert_eq!(
            CaseError::Panic("boom".into()).to_string(),
            "internal error (panic): boom"
        );
    }

    #[test]
    fn metric_failures_are_typed_and_name_the_metric() {
        let m = Metric::parse("aw(deck.q1)").unwrap();
        let e = m.eval(&[0.0, 1.0], &[0.0, 1.0]).unwrap_err();
        assert!(
            matches!(&e, MetricError::In { source, .. } if matches!(**source, MetricError::UnknownAxis(_))),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "aw(deck.q1): cannot tell the axis of \"deck.q1\" (want an x, y or z acceleration)"
        );
        let e = Metric::parse("max(x)").unwrap().eval(&[], &[]).unwrap_err();
        assert_eq!(e.to_string(), "max(x): no samples");
    }
}
