//! Names and free text (issue 11's "silent wrong results"): one name rule for every named thing,
//! checked at load; channel names unique across nodes, elements, probes and meters; titles and
//! descriptions that XML 1.0 cannot carry refused, everything else escaped so that every
//! modelDescription.xml parses; "did you mean" for typos; `guideway metrics` refuses NaN.

use guideway::fmu::description::ModelDescription;
use guideway::Simulation;
use proptest::prelude::*;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples")
}

fn example(rel: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(examples().join(rel)).unwrap()).unwrap()
}

/// Load a model value as if it were the file `examples/<rel>` (data files found beside it).
fn load(v: &Value, rel: &str) -> Result<Simulation, String> {
    let p = examples().join(rel);
    Simulation::from_json_str(&v.to_string(), p.parent().unwrap(), "model.json")
        .map_err(|e| e.to_string())
}

fn set(v: &mut Value, pointer: &str, x: Value) {
    *v.pointer_mut(pointer)
        .unwrap_or_else(|| panic!("{pointer} not in the example")) = x;
}

/// A mass on a spring: small enough to load thousands of times.
fn tiny(title: &str, element: &str, param: &str, description: &str) -> Value {
    json!({"title": title, "units": "SI", "nodes": [{"name": "body", "components": ["z"]}],
      "elements": [{"type": "mass", "name": "m", "node": "body", "mass": 2.0},
                   {"type": "spring", "name": element, "b": {"node": "body"}, "direction": "z", "k": 200.0}],
      "options": {"integrator": {"method": "rk4"}, "step": 0.001, "end_time": 0.1},
      "outputs": {"channels": ["all"]},
      "fmi": {"parameters": [{"name": param, "path": "elements.m.mass", "description": description}]}})
}

fn description_of(sim: &Simulation) -> String {
    ModelDescription::new(
        sim.title(),
        "{guid}",
        "id",
        sim.units(),
        sim.variables(),
        sim.experiment(),
    )
    .unwrap()
    .to_xml()
}

#[test]
fn a_channel_given_twice_is_refused_naming_both_paths() {
    // Node `tire` with a component `force` beside the spring `tire`: `tire.force` was the node's
    // DOF (constrained to the road, never the spring force), silently.
    let rel = "quarter_car_iso8608.json";
    let mut m = example(rel);
    m["nodes"]
        .as_array_mut()
        .unwrap()
        .push(json!({"name": "tire", "components": ["force"]}));
    m["constraints"].as_array_mut().unwrap().push(
        json!({"type": "linear", "dof": "tire.force", "terms": [{"dof": "road.z", "coef": 1.0}]}),
    );
    let e = load(&m, rel).unwrap_err();
    assert!(e.contains("\"tire.force\""), "{e}");
    assert!(
        e.contains("$.nodes[3].name") && e.contains("$.elements[3].name"),
        "{e}"
    );

    // A node named like a comfort meter, with a component named like one of its channels.
    let mut m = example(rel);
    m["nodes"]
        .as_array_mut()
        .unwrap()
        .push(json!({"name": "seat", "components": ["aw"]}));
    m["constraints"].as_array_mut().unwrap().push(
        json!({"type": "linear", "dof": "seat.aw", "terms": [{"dof": "road.z", "coef": 1.0}]}),
    );
    let e = load(&m, rel).unwrap_err();
    assert!(e.contains("\"seat.aw\""), "{e}");
    assert!(
        e.contains("$.nodes[3].name") && e.contains("$.outputs.comfort[0].name"),
        "{e}"
    );

    // A probe named like a node with a z component: both give `body.z`.
    let rel = "problem2_elevated_guideway.json";
    let mut m = example(rel);
    let line = m["guideways"][0]["name"].clone();
    m["outputs"]["probes"] = json!([{"name": "body", "guideway": line, "x": 100.0}]);
    let e = load(&m, rel).unwrap_err();
    assert!(e.contains("\"body.z\""), "{e}");
    assert!(
        e.contains("$.nodes[0].name") && e.contains("$.outputs.probes[0].name"),
        "{e}"
    );
    // The example itself is fine.
    assert!(load(&example(rel), rel).is_ok());
}

#[test]
fn every_named_thing_follows_the_one_name_rule() {
    // (example, JSON pointer of a name). Each bad name must be refused at exactly that path.
    let sites = [
        ("quarter_car_iso8608.json", "/nodes/0/name"),
        ("quarter_car_iso8608.json", "/nodes/0/components/0"),
        ("quarter_car_iso8608.json", "/elements/3/name"),
        ("quarter_car_iso8608.json", "/roughness/0/name"),
        ("quarter_car_iso8608.json", "/outputs/comfort/0/name"),
        ("quarter_car_iso8608.json", "/fmi/parameters/0/name"),
        ("problem2_elevated_guideway.json", "/guideways/0/name"),
        ("cosim/quarter_car_active.json", "/fmi/inputs/0/name"),
        ("studies/hslm_span15.json", "/trains/0/name"),
    ];
    // A comma or a newline broke results.csv (guideway's own `metrics` and `plot` misread
    // it); the others are not XML-, CSV- or FMI-safe or not identifiers.
    for bad in [
        "a,b",
        "a\nb",
        "a\tb",
        "a b",
        "1st",
        "a-b",
        "a.b",
        "é",
        "x\u{FFFF}",
        "",
    ] {
        for (rel, site) in sites {
            let mut m = example(rel);
            set(&mut m, site, json!(bad));
            let e = load(&m, rel).expect_err(&format!("{rel} {site} = {bad:?} accepted"));
            let path = format!("${}", site.replace('/', "."))
                .replace(".0", "[0]")
                .replace(".3", "[3]");
            assert!(e.contains(&path), "{rel} {site} = {bad:?}: {e}");
        }
    }
    // Names outside those examples: forces and probes.
    let rel = "problem2_elevated_guideway.json";
    let mut m = example(rel);
    let line = m["guideways"][0]["name"].clone();
    m["outputs"]["probes"] = json!([{"name": "mid,span", "guideway": line, "x": 100.0}]);
    assert!(load(&m, rel)
        .unwrap_err()
        .contains("$.outputs.probes[0].name"));
    let mut m = example(rel);
    m["forces"] = json!([{"name": "push\n", "node": "body", "direction": "z",
                          "history": {"type": "constant", "value": 1.0}}]);
    assert!(load(&m, rel).unwrap_err().contains("$.forces[0].name"));
    // Two guideway lines of one name: probes and contacts took the last one, silently.
    let mut m = example(rel);
    let mut second = m["guideways"][0].clone();
    second["start"] = json!(1.0e5);
    m["guideways"].as_array_mut().unwrap().push(second);
    let e = load(&m, rel).unwrap_err();
    assert!(e.contains("duplicate guideway name"), "{e}");
}

#[test]
fn titles_and_descriptions_xml_cannot_carry_are_refused_at_load() {
    for bad in ["\u{FFFF}", "\u{FFFE}", "\u{1}", "\u{0}", "\u{1B}[31m"] {
        let e = load(&tiny(&format!("t{bad}"), "s", "p", "d"), "x.json").unwrap_err();
        assert!(e.contains("$.title"), "{bad:?}: {e}");
        let e = load(&tiny("t", "s", "p", &format!("d{bad}")), "x.json").unwrap_err();
        assert!(
            e.contains("$.fmi.parameters[0].description"),
            "{bad:?}: {e}"
        );
    }
    let rel = "quarter_car_iso8608.json";
    let mut m = example(rel);
    set(&mut m, "/outputs/plots/0/title", json!("plot \u{FFFF}"));
    assert!(load(&m, rel)
        .unwrap_err()
        .contains("$.outputs.plots[0].title"));
}

#[test]
fn nasty_free_text_round_trips_through_the_description() {
    let nasty = [
        "a & b < c > d \" e ' f",
        "line\nbreak\ttab\rreturn\r\n",
        "]]> <!-- --> <![CDATA[x]]> <?pi?>",
        "&amp; &#10; &lt;",
        "é € 𝄞 \u{FFFD} \u{10FFFF} \u{E000} \u{D7FF}",
        "  leading and trailing  ",
        "",
    ];
    for text in nasty {
        let sim = load(&tiny(text, "s", "p", text), "x.json").unwrap();
        let xml = description_of(&sim);
        let md: fmi_schema::fmi2::Fmi2ModelDescription =
            fmi_schema::deserialize(&xml).unwrap_or_else(|e| panic!("{text:?}: {e}\n{xml}"));
        if !text.is_empty() {
            assert_eq!(md.model_name, text);
            assert_eq!(md.description.as_deref(), Some(text));
        }
        let p = &md.model_variables.variables[0];
        assert_eq!(p.name, "p");
        assert_eq!(p.description.as_deref(), (!text.is_empty()).then_some(text));
    }
}

/// XML 1.0's Char production, written out here from the standard (section 2.2).
fn xml_char(c: char) -> bool {
    let u = c as u32;
    u == 0x9
        || u == 0xA
        || u == 0xD
        || (0x20..=0xD7FF).contains(&u)
        || (0xE000..=0xFFFD).contains(&u)
        || u >= 0x10000
}

fn tricky_char() -> impl Strategy<Value = char> {
    prop_oneof![
        prop::sample::select(vec![
            'a',
            'Z',
            '_',
            '0',
            '9',
            '-',
            '.',
            ',',
            ' ',
            '\n',
            '\t',
            '\r',
            '"',
            '<',
            '&',
            'é',
            '\u{0}',
            '\u{1}',
            '\u{FFFE}',
            '\u{FFFF}',
            '\u{FFFD}',
            '\u{10FFFF}',
        ]),
        any::<char>(),
    ]
}

/// Names: half identifiers (to reach the description), half anything.
fn name_like() -> impl Strategy<Value = String> {
    prop_oneof![
        "[A-Za-z_][A-Za-z0-9_]{0,5}",
        prop::collection::vec(tricky_char(), 0..6).prop_map(|v| v.into_iter().collect()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    /// Any title, description and names: refused at load, or a description that parses and
    /// carries them unchanged. Names are accepted exactly when they are C identifiers, titles
    /// exactly when every character is an XML 1.0 Char.
    #[test]
    fn whatever_loads_gives_a_description_that_parses(
        title in prop::collection::vec(tricky_char(), 0..12),
        element in name_like(),
        param in name_like(),
    ) {
        let title: String = title.into_iter().collect();
        let ident = |s: &str| {
            let mut cs = s.chars();
            matches!(cs.next(), Some(c) if c == '_' || c.is_ascii_alphabetic())
                && cs.all(|c| c == '_' || c.is_ascii_alphanumeric())
        };
        let ok = title.chars().all(xml_char)
            && ident(&element)
            && ident(&param)
            && element != "m";
        match load(&tiny(&title, &element, &param, &title), "x.json") {
            Err(e) => prop_assert!(!ok, "refused: {e}"),
            Ok(sim) => {
                prop_assert!(ok, "accepted {title:?} {element:?} {param:?}");
                let xml = description_of(&sim);
                let md: fmi_schema::fmi2::Fmi2ModelDescription = fmi_schema::deserialize(&xml)
                    .map_err(|e| TestCaseError::fail(format!("{e}\n{xml}")))?;
                if !title.is_empty() {
                    prop_assert_eq!(&md.model_name, &title);
                }
                let names: Vec<&str> =
                    md.model_variables.variables.iter().map(|v| v.name.as_str()).collect();
                prop_assert!(names.contains(&param.as_str()));
                let force = format!("{element}.force");
                prop_assert!(names.contains(&force.as_str()), "{names:?}");
            }
        }
    }
}

#[test]
fn typos_get_did_you_mean() {
    let rel = "quarter_car_iso8608.json";
    let mut m = example(rel);
    set(&mut m, "/outputs/channels", json!(["body.z.ac"]));
    let e = load(&m, rel).unwrap_err();
    assert!(e.contains("did you mean \"body.z.acc\"?"), "{e}");

    let mut m = example(rel);
    set(&mut m, "/elements/2/type", json!("sprnig"));
    let e = load(&m, rel).unwrap_err();
    assert!(e.contains("did you mean \"spring\"?"), "{e}");

    let mut m = example(rel);
    set(
        &mut m,
        "/fmi/parameters/2/path",
        json!("elements.suspensoin.c"),
    );
    let e = load(&m, rel).unwrap_err();
    assert!(e.contains("did you mean \"suspension\"?"), "{e}");

    let mut m = example(rel);
    set(&mut m, "/fmi/parameters/0/path", json!("options.sped"));
    let e = load(&m, rel).unwrap_err();
    assert!(e.contains("did you mean \"options.speed\"?"), "{e}");
}

#[test]
fn metrics_refuses_nan_naming_column_and_row() {
    let dir = tempfile::tempdir().unwrap();
    let run = |csv: &str| {
        let p = dir.path().join("results.csv");
        std::fs::write(&p, csv).unwrap();
        std::process::Command::new(env!("CARGO_BIN_EXE_guideway"))
            .args(["metrics", p.to_str().unwrap(), "--units", "SI"])
            .output()
            .unwrap()
    };
    let mut csv = String::from("time,body.z.acc,other.z.acc\n");
    for k in 0..400 {
        let t = k as f64 * 0.01;
        let a = if k == 123 {
            "NaN".to_string()
        } else {
            format!("{}", (7.0 * t).sin())
        };
        csv.push_str(&format!("{t},{a},{}\n", (3.0 * t).cos()));
    }
    let o = run(&csv);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    // Data row 124 is line 125 of the file (the header is line 1).
    assert!(
        err.contains("body.z.acc") && err.contains("row 125"),
        "{err}"
    );
    // Finite samples whose figures overflow are refused too (the squares of 1e300).
    let rep = guideway::metrics::metrics_report(
        "time,a.z.acc\n0,1e300\n0.01,-1e300\n0.02,1e300\n0.03,0\n",
        None,
        None,
        None,
        1.0,
    );
    let e = rep.unwrap_err().to_string();
    assert!(e.contains("a.z.acc") && e.contains("inf"), "{e}");
}
