//! Helpers shared by the integration tests (each test file is its own crate: `mod common;`).
#![allow(dead_code)] // every test crate uses a different subset

use std::path::{Path, PathBuf};
use std::process::Command;

/// The `guideway` program cargo built for these tests.
pub fn gw() -> Command {
    Command::new(env!("CARGO_BIN_EXE_guideway"))
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `examples/<name>`.
pub fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

/// A fresh, empty temporary folder for one test, named after the test binary, the process and
/// `name`, so that test crates and concurrent runs never share one.
pub fn tmp(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let stem = exe.file_stem().unwrap().to_string_lossy();
    let d = std::env::temp_dir().join(format!("guideway-{stem}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The FMU runtime library cargo built next to this test binary's directory (target/<profile>/).
pub fn runtime() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let p = exe
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("libguideway.so");
    assert!(
        p.is_file(),
        "{} missing: run `cargo build --release --lib` first",
        p.display()
    );
    p
}
