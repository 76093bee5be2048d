//! The span fixture shared by tests/validation_guideway.rs and the crate's hook tests
//! (src/sim/hook_tests.rs): one simply supported span with contacts riding on it.

use serde_json::{json, Value};

pub const L: f64 = 25.0;
pub const EI: f64 = 2.87e9;
pub const MPL: f64 = 2303.0;

#[allow(clippy::too_many_arguments)] // a test fixture: every argument is a knob of the case
pub fn span_model(
    modes: usize,
    speed: f64,
    extra_nodes: Vec<Value>,
    extra_elements: Vec<Value>,
    contacts: Vec<Value>,
    end: f64,
    step: f64,
    method: Value,
) -> Value {
    let mut nodes = vec![json!({"name": "deck", "modes": modes})];
    nodes.extend(extra_nodes);
    let mut elements = vec![
        json!({"type": "span", "name": "deck", "node": "deck", "length": L, "EI": EI, "mass_per_length": MPL}),
    ];
    elements.extend(extra_elements);
    json!({
        "units": "SI",
        "nodes": nodes,
        "elements": elements,
        "guideways": [{"name": "line", "spans": ["deck"]}],
        "constraints": contacts,
        "options": {"integrator": method, "step": step, "end_time": end, "speed": speed},
        "outputs": {"interval": end / 200.0, "channels": ["deck.midspan", "deck.q1", "deck.q2", "deck.q3"]}
    })
}
