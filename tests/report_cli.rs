//! `guideway report` as a user runs it: a folder that is not a run says which file it lacks; a
//! run whose model is gone still gets its page, without the animation, and says why; the page
//! loads nothing from outside (no `src=` or `href=` at all) and names no host.

mod common;
use common::{example, gw, tmp};

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn a_folder_without_results_names_the_file_it_needs() {
    let dir = tmp("report_empty");
    std::fs::create_dir_all(&dir).unwrap();
    let o = gw().arg("report").arg(&dir).output().unwrap();
    assert!(!o.status.success());
    let e = text(&o.stderr);
    assert!(e.contains("results.csv") && e.contains("cases.csv"), "{e}");
    assert!(!dir.join("report.html").exists());
}

#[test]
fn a_run_whose_model_is_gone_gets_a_page_without_animation() {
    let dir = tmp("report_no_model");
    let model = dir.join("m.json");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(example("problem3_flywheel_bump.json"), &model).unwrap();
    let run = dir.join("run");
    let o = gw()
        .arg("simulate")
        .arg(&model)
        .arg("-o")
        .arg(&run)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    std::fs::remove_file(&model).unwrap();
    let o = gw().arg("report").arg(&run).output().unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(
        e.contains("no animation") && e.contains("m.json") && e.contains("--model"),
        "{e}"
    );
    let page = std::fs::read_to_string(run.join("report.html")).unwrap();
    assert!(page.contains("\"animation\":null"));
    // Given back with --model, the animation is there.
    std::fs::copy(example("problem3_flywheel_bump.json"), &model).unwrap();
    let o = gw()
        .arg("report")
        .arg(&run)
        .arg("--model")
        .arg(&model)
        .output()
        .unwrap();
    assert!(o.status.success() && !text(&o.stderr).contains("no animation"));
    let page = std::fs::read_to_string(run.join("report.html")).unwrap();
    assert!(page.contains("\"animation\":{"));
    for needle in ["src=", "href=", "http://", "https://", "<link", "@import"] {
        assert!(!page.contains(needle), "the page holds {needle}");
    }
}
