//! SSP 1.0 system archives: several FMUs, their connections and parameter values in one `.ssp`
//! (a zip holding `SystemStructure.ssd` and the FMUs under `resources/`).
//!
//! Connectors are read from each FMU's `modelDescription.xml`; connections and parameter
//! bindings are checked against them, so an archive that is written names only variables that
//! exist, with the right causality. Parameter values are bound inline
//! (`ssd:ParameterBindings` / `ssd:ParameterValues` / `ssv:ParameterSet`).

use super::description::num;
use super::error::SspError;
use super::xml::Element;
use crate::error::{Error, Result};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// One FMU in the system.
#[derive(Debug, Clone, PartialEq)]
pub struct SspComponent {
    /// Component name (no '.'; it is the prefix of `component.variable` endpoints).
    pub name: String,
    pub fmu: PathBuf,
}

/// A connection from an output of one component to an input of another.
#[derive(Debug, Clone, PartialEq)]
pub struct SspConnection {
    pub from_component: String,
    pub from_variable: String,
    pub to_component: String,
    pub to_variable: String,
}

/// A parameter (or input start) value bound to a component.
#[derive(Debug, Clone, PartialEq)]
pub struct SspParameter {
    pub component: String,
    pub variable: String,
    pub value: f64,
}

/// The whole system.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SspSystem {
    pub name: String,
    pub components: Vec<SspComponent>,
    pub connections: Vec<SspConnection>,
    pub parameters: Vec<SspParameter>,
    /// `ssd:DefaultExperiment` (start, stop), if given.
    pub experiment: Option<(f64, Option<f64>)>,
    /// Communication step, written as the OSP annotation libcosim reads
    /// (`osp:FixedStepAlgorithm baseStepSize`): without it `from_ssp_file` needs an explicit
    /// step, and libcosimpy 0.0.6 crashes when none is given.
    pub step_size: Option<f64>,
}

/// A variable of an FMU as SSP needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuVariable {
    pub name: String,
    /// FMI 2 causality: input, output, parameter, calculatedParameter, local, independent.
    pub causality: String,
    /// Real, Integer, Boolean, String or Enumeration.
    pub ty: String,
}

/// Split `component.variable` at the first '.' (variable names may contain dots).
pub fn parse_endpoint(s: &str) -> Result<(String, String)> {
    match s.split_once('.') {
        Some((c, v)) if !c.is_empty() && !v.is_empty() => Ok((c.to_string(), v.to_string())),
        _ => Err(SspError::Endpoint { text: s.into() }.into()),
    }
}

/// Read the variables of an FMU's modelDescription.xml.
pub fn fmu_variables(fmu: &Path) -> Result<Vec<FmuVariable>> {
    let file = std::fs::File::open(fmu).map_err(|e| Error::io(fmu, e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| Error::io(fmu, e))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| Error::io(fmu, format!("modelDescription.xml: {e}")))?
        .read_to_string(&mut xml)
        .map_err(|e| Error::io(fmu, e))?;
    Ok(scan_variables(&xml))
}

/// The ScalarVariables of a modelDescription: a tolerant scan of start tags (name, causality,
/// and the type element that follows), not a validating parse; the FMU's own importer validates.
pub fn scan_variables(xml: &str) -> Vec<FmuVariable> {
    let mut out = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find("<ScalarVariable") {
        rest = &rest[i + "<ScalarVariable".len()..];
        let Some(end) = rest.find('>') else { break };
        let attrs = attributes(&rest[..end]);
        let body = &rest[end + 1..];
        let ty = body
            .trim_start()
            .strip_prefix('<')
            .map(|s| {
                s.chars()
                    .take_while(|c| c.is_ascii_alphanumeric())
                    .collect::<String>()
            })
            .unwrap_or_default();
        let get = |k: &str| attrs.iter().find(|(a, _)| a == k).map(|(_, v)| v.clone());
        if let Some(name) = get("name") {
            out.push(FmuVariable {
                name,
                causality: get("causality").unwrap_or_else(|| "local".into()),
                ty,
            });
        }
    }
    out
}

fn attributes(tag: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut s = tag;
    while let Some(eq) = s.find('=') {
        let key = s[..eq].trim().to_string();
        let after = s[eq + 1..].trim_start();
        let Some(q) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            break;
        };
        let Some(close) = after[1..].find(q) else {
            break;
        };
        out.push((key, unescape(&after[1..1 + close])));
        s = &after[close + 2..];
    }
    out
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&#10;", "\n")
        .replace("&#13;", "\r")
        .replace("&#9;", "\t")
        .replace("&amp;", "&")
}

fn ssd_kind(causality: &str) -> Option<&'static str> {
    match causality {
        "input" => Some("input"),
        "output" => Some("output"),
        "parameter" => Some("parameter"),
        "calculatedParameter" => Some("calculatedParameter"),
        _ => None,
    }
}

fn type_element(prefix_ssc: bool, ty: &str) -> Option<&'static str> {
    Some(match (prefix_ssc, ty) {
        (true, "Real") => "ssc:Real",
        (true, "Integer") => "ssc:Integer",
        (true, "Boolean") => "ssc:Boolean",
        (true, "String") => "ssc:String",
        (false, "Real") => "ssv:Real",
        (false, "Integer") => "ssv:Integer",
        (false, "Boolean") => "ssv:Boolean",
        _ => return None,
    })
}

/// What [`write_ssp`] wrote.
#[derive(Debug, Clone)]
pub struct SspReport {
    pub path: PathBuf,
    pub components: usize,
    pub connectors: usize,
    pub connections: usize,
    pub parameters: usize,
}

/// What can be refused before any FMU is read: component names, non-finite numbers.
fn check_system(system: &SspSystem) -> Result<(), SspError> {
    let mut names = std::collections::BTreeSet::new();
    for c in &system.components {
        // The model's one name rule: the name is also the `source` entry `resources/NAME.fmu`
        // (a URI reference and a zip path) and an XML attribute.
        if !crate::model::names::is_name(&c.name) {
            return Err(SspError::ComponentName {
                name: c.name.clone(),
                fmu: c.fmu.clone(),
            });
        }
        if !names.insert(&c.name) {
            return Err(SspError::ComponentTwice {
                name: c.name.clone(),
            });
        }
    }
    for p in &system.parameters {
        if !p.value.is_finite() {
            return Err(SspError::ParameterNotFinite {
                component: p.component.clone(),
                variable: p.variable.clone(),
                value: p.value,
            });
        }
    }
    if let Some((start, stop)) = system.experiment {
        if !start.is_finite() || stop.is_some_and(|t| !t.is_finite() || t <= start) {
            return Err(SspError::StopTime { start, stop });
        }
    }
    if let Some(h) = system.step_size {
        if !(h.is_finite() && h > 0.0) {
            return Err(SspError::StepSize { step: h });
        }
    }
    Ok(())
}

/// The components of a system with their variables (same order), looked up by name.
struct Lookup<'a> {
    system: &'a SspSystem,
    vars: &'a [Vec<FmuVariable>],
}

impl<'a> Lookup<'a> {
    fn component(&self, name: &str) -> Result<usize, SspError> {
        self.system
            .components
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| SspError::UnknownComponent { name: name.into() })
    }

    fn variable(&self, k: usize, name: &str) -> Result<&'a FmuVariable, SspError> {
        self.vars[k]
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| SspError::NoVariable {
                component: self.system.components[k].name.clone(),
                fmu: self.system.components[k].fmu.clone(),
                variable: name.into(),
            })
    }

    /// The ssd:Connection of each connection, refused unless output to input of one type.
    fn connections(&self) -> Result<Vec<Element>, SspError> {
        let mut connections = Vec::new();
        for c in &self.system.connections {
            let (a, b) = (
                self.component(&c.from_component)?,
                self.component(&c.to_component)?,
            );
            let (va, vb) = (
                self.variable(a, &c.from_variable)?,
                self.variable(b, &c.to_variable)?,
            );
            if va.causality != "output" && va.causality != "calculatedParameter" {
                return Err(SspError::NotAnOutput {
                    component: c.from_component.clone(),
                    variable: c.from_variable.clone(),
                    causality: va.causality.clone(),
                });
            }
            if vb.causality != "input" {
                return Err(SspError::NotAnInput {
                    component: c.to_component.clone(),
                    variable: c.to_variable.clone(),
                    causality: vb.causality.clone(),
                });
            }
            if va.ty != vb.ty {
                return Err(SspError::Types {
                    from: format!("{}.{}", c.from_component, c.from_variable),
                    from_type: va.ty.clone(),
                    to: format!("{}.{}", c.to_component, c.to_variable),
                    to_type: vb.ty.clone(),
                });
            }
            connections.push(
                Element::new("ssd:Connection")
                    .attr("startElement", &c.from_component)
                    .attr("startConnector", &c.from_variable)
                    .attr("endElement", &c.to_component)
                    .attr("endConnector", &c.to_variable),
            );
        }
        Ok(connections)
    }

    /// The ssv:Parameter elements of each component (same order as the components).
    fn bindings(&self) -> Result<Vec<Vec<Element>>, SspError> {
        let mut bound: Vec<Vec<Element>> = vec![Vec::new(); self.system.components.len()];
        for p in &self.system.parameters {
            let k = self.component(&p.component)?;
            let v = self.variable(k, &p.variable)?;
            if v.causality != "parameter" && v.causality != "input" {
                return Err(SspError::NotSettable {
                    component: p.component.clone(),
                    variable: p.variable.clone(),
                    causality: v.causality.clone(),
                });
            }
            let (tag, value) = match v.ty.as_str() {
                "Real" => ("ssv:Real", num(p.value)),
                "Integer" if p.value.fract() == 0.0 => {
                    ("ssv:Integer", format!("{}", p.value as i64))
                }
                "Boolean" if p.value == 0.0 || p.value == 1.0 => (
                    "ssv:Boolean",
                    (if p.value == 1.0 { "true" } else { "false" }).to_string(),
                ),
                other => {
                    return Err(SspError::BadValue {
                        component: p.component.clone(),
                        variable: p.variable.clone(),
                        ty: other.into(),
                        value: p.value,
                    })
                }
            };
            bound[k].push(
                Element::new("ssv:Parameter")
                    .attr("name", &p.variable)
                    .child(Element::new(tag).attr("value", value)),
            );
        }
        Ok(bound)
    }
}

/// The SystemStructure.ssd of `system`, given each component's variables (same order).
pub fn system_structure(system: &SspSystem, vars: &[Vec<FmuVariable>]) -> Result<String> {
    check_system(system)?;
    let lookup = Lookup { system, vars };
    let connections = lookup.connections()?;
    let bound = lookup.bindings()?;
    let elements = system.components.iter().enumerate().map(|(k, c)| {
        let connectors: Vec<Element> = vars[k]
            .iter()
            .filter_map(|v| {
                let kind = ssd_kind(&v.causality)?;
                let ty = type_element(true, &v.ty)?;
                Some(
                    Element::new("ssd:Connector")
                        .attr("name", &v.name)
                        .attr("kind", kind)
                        .child(Element::new(ty)),
                )
            })
            .collect();
        let mut e = Element::new("ssd:Component")
            .attr("name", &c.name)
            .attr("type", "application/x-fmu-sharedlibrary")
            .attr("source", format!("resources/{}.fmu", c.name))
            .child(Element::new("ssd:Connectors").children(connectors));
        if !bound[k].is_empty() {
            e = e.child(
                Element::new("ssd:ParameterBindings").child(
                    Element::new("ssd:ParameterBinding").child(
                        Element::new("ssd:ParameterValues").child(
                            Element::new("ssv:ParameterSet")
                                .attr("version", "1.0")
                                .attr("name", format!("{}_parameters", c.name))
                                .child(Element::new("ssv:Parameters").children(bound[k].clone())),
                        ),
                    ),
                ),
            );
        }
        e
    });
    let elements: Vec<Element> = elements.collect();
    let mut sys = Element::new("ssd:System")
        .attr("name", &system.name)
        .child(Element::new("ssd:Elements").children(elements));
    // The schema allows no empty ssd:Connections (one Connection at least): omit it.
    if !connections.is_empty() {
        sys = sys.child(Element::new("ssd:Connections").children(connections));
    }
    let mut root = Element::new("ssd:SystemStructureDescription")
        .attr("xmlns:ssd", NS_SSD)
        .attr("xmlns:ssc", NS_SSC)
        .attr("xmlns:ssv", NS_SSV)
        .attr("xmlns:osp", NS_OSP)
        .attr("version", "1.0")
        .attr("name", &system.name)
        .attr(
            "generationTool",
            concat!("guideway ", env!("CARGO_PKG_VERSION")),
        )
        .child(sys);
    if system.experiment.is_some() || system.step_size.is_some() {
        let (start, stop) = system.experiment.unwrap_or((0.0, None));
        let mut e = Element::new("ssd:DefaultExperiment")
            .attr("startTime", num(start))
            .opt_attr("stopTime", stop.map(num));
        if let Some(h) = system.step_size {
            e = e.child(
                Element::new("ssd:Annotations").child(
                    Element::new("ssc:Annotation")
                        .attr("type", "com.opensimulationplatform")
                        .child(Element::new("osp:Algorithm").child(
                            Element::new("osp:FixedStepAlgorithm").attr("baseStepSize", num(h)),
                        )),
                ),
            );
        }
        root = root.child(e);
    }
    Ok(root.to_document())
}

/// Write `system` as an SSP archive at `out` (written aside, then renamed into place).
pub fn write_ssp(system: &SspSystem, out: &Path) -> Result<SspReport> {
    check_system(system)?;
    let vars = system
        .components
        .iter()
        .map(|c| fmu_variables(&c.fmu))
        .collect::<Result<Vec<_>>>()?;
    let ssd = system_structure(system, &vars)?;
    let connectors = vars
        .iter()
        .flatten()
        .filter(|v| ssd_kind(&v.causality).is_some())
        .count();
    // Created exclusively (a planted symlink is not followed), removed on error.
    let tmp = crate::output::write::TempFile::new(out)?;
    let io = |e: &dyn std::fmt::Display| Error::io(out, e.to_string());
    let mut zip = zip::ZipWriter::new(tmp.file());
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    // FMUs are zips already: store them.
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    zip.start_file("SystemStructure.ssd", deflated)
        .map_err(|e| io(&e))?;
    zip.write_all(ssd.as_bytes()).map_err(|e| io(&e))?;
    for c in &system.components {
        let bytes = std::fs::read(&c.fmu).map_err(|e| Error::io(&c.fmu, e))?;
        zip.start_file(format!("resources/{}.fmu", c.name), stored)
            .map_err(|e| io(&e))?;
        zip.write_all(&bytes).map_err(|e| io(&e))?;
    }
    zip.finish().map_err(|e| io(&e))?;
    tmp.persist()?;
    Ok(SspReport {
        path: out.to_path_buf(),
        components: system.components.len(),
        connectors,
        connections: system.connections.len(),
        parameters: system.parameters.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MD: &str = r#"<?xml version="1.0"?><fmiModelDescription><ModelVariables>
      <ScalarVariable name="c_sky" valueReference="0" causality="parameter" variability="tunable">
        <Real start="4000"/></ScalarVariable>
      <ScalarVariable name="v_body" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
      <ScalarVariable name="force" valueReference="2" causality="output" initial="exact"><Real start="0"/></ScalarVariable>
      <ScalarVariable name="a&amp;b" valueReference="3" causality="local"><Integer/></ScalarVariable>
    </ModelVariables></fmiModelDescription>"#;

    fn system() -> (SspSystem, Vec<Vec<FmuVariable>>) {
        let v = scan_variables(MD);
        let s = SspSystem {
            name: "loop".into(),
            components: vec![
                SspComponent {
                    name: "A".into(),
                    fmu: "a.fmu".into(),
                },
                SspComponent {
                    name: "B".into(),
                    fmu: "b.fmu".into(),
                },
            ],
            connections: vec![SspConnection {
                from_component: "A".into(),
                from_variable: "force".into(),
                to_component: "B".into(),
                to_variable: "v_body".into(),
            }],
            parameters: vec![SspParameter {
                component: "B".into(),
                variable: "c_sky".into(),
                value: 2500.0,
            }],
            experiment: Some((0.0, Some(5.0))),
            step_size: None,
        };
        (s, vec![v.clone(), v])
    }

    #[test]
    fn scans_names_causalities_types_and_entities() {
        let v = scan_variables(MD);
        let got: Vec<_> = v
            .iter()
            .map(|v| (v.name.as_str(), v.causality.as_str(), v.ty.as_str()))
            .collect();
        assert_eq!(
            got,
            [
                ("c_sky", "parameter", "Real"),
                ("v_body", "input", "Real"),
                ("force", "output", "Real"),
                ("a&b", "local", "Integer")
            ]
        );
    }

    #[test]
    fn ssd_has_components_connectors_connection_and_binding() {
        let (s, v) = system();
        let ssd = system_structure(&s, &v).unwrap();
        assert!(ssd.contains(r#"<ssd:Connection startElement="A" startConnector="force" endElement="B" endConnector="v_body"/>"#));
        assert!(ssd.contains(r#"<ssd:Connector name="force" kind="output">"#));
        // Three connectors per component (the local variable is not one).
        assert_eq!(ssd.matches("<ssd:Connector ").count(), 6);
        assert!(ssd.contains(r#"<ssv:Parameter name="c_sky">"#));
        assert!(ssd.contains(r#"<ssv:Real value="2500.0"/>"#));
        assert!(ssd.contains(r#"<ssd:DefaultExperiment startTime="0.0" stopTime="5.0"/>"#));
    }

    #[test]
    fn refuses_wrong_direction_unknown_names_and_bad_values() {
        let (mut s, v) = system();
        s.connections[0].from_variable = "v_body".into();
        assert!(system_structure(&s, &v)
            .unwrap_err()
            .to_string()
            .contains("not an output"));
        let (mut s, v) = system();
        s.connections[0].to_variable = "nope".into();
        assert!(system_structure(&s, &v)
            .unwrap_err()
            .to_string()
            .contains("no variable"));
        let (mut s, v) = system();
        s.parameters[0].variable = "force".into();
        assert!(system_structure(&s, &v).is_err());
        assert!(parse_endpoint("A").is_err());
        assert_eq!(
            parse_endpoint("A.body.z.vel").unwrap(),
            ("A".into(), "body.z.vel".into())
        );
    }

    #[test]
    fn no_connections_means_no_connections_element() {
        // The SSP 1.0 schema requires at least one ssd:Connection inside ssd:Connections.
        let (mut s, v) = system();
        s.connections.clear();
        let ssd = system_structure(&s, &v).unwrap();
        assert!(!ssd.contains("Connections"), "{ssd}");
        let (s, v) = system();
        assert_eq!(
            system_structure(&s, &v)
                .unwrap()
                .matches("<ssd:Connections>")
                .count(),
            1
        );
    }

    #[test]
    fn refuses_names_that_are_not_the_archive_entry_and_non_finite_values() {
        for bad in [
            "a\u{1}b",
            "",
            "a b",
            "a.b",
            "a/b",
            "1a",
            "a%20",
            "plant-b",
            "\u{e9}t\u{e9}",
        ] {
            let (mut s, v) = system();
            s.components[0].name = bad.into();
            s.connections[0].from_component = bad.into();
            let e = system_structure(&s, &v).unwrap_err().to_string();
            assert!(e.contains("component name"), "{bad:?}: {e}");
        }
        let (mut s, v) = system();
        s.components[1].name = "A".into();
        assert!(system_structure(&s, &v)
            .unwrap_err()
            .to_string()
            .contains("given twice"));
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (mut s, v) = system();
            s.parameters[0].value = x;
            let e = system_structure(&s, &v).unwrap_err().to_string();
            assert!(e.contains("B.c_sky") && e.contains("must be finite"), "{e}");
            let (mut s, v) = system();
            s.experiment = Some((0.0, Some(x)));
            assert!(system_structure(&s, &v).is_err());
            let (mut s, v) = system();
            s.step_size = Some(x);
            assert!(system_structure(&s, &v).is_err());
        }
        let (mut s, v) = system();
        s.components[0].name = "plant_2b".into();
        s.connections[0].from_component = "plant_2b".into();
        assert!(system_structure(&s, &v).is_ok());
    }
}
