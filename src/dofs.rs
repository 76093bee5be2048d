//! The DOF map: nodes, their components, and the index of each full DOF in Y.

use crate::error::ModelError;
use crate::model::Node;
use std::collections::HashMap;

/// A node and the position of its first component in Y.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeInfo {
    pub name: String,
    pub components: Vec<String>,
    pub first: usize,
}

/// Full-DOF numbering: node components in file order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DofMap {
    nodes: Vec<NodeInfo>,
    by_name: HashMap<String, usize>,
    names: Vec<String>,
}

/// More modes per span than anyone needs (and a bound on memory for a mistyped value).
pub const MAX_MODES: usize = 1000;

/// Is `c` a rotation component? (Defined with the model's quantities, which need it too.)
pub use crate::model::quantities::is_rotation;

/// Is `c` a translation component?
pub fn is_translation(c: &str) -> bool {
    matches!(c, "x" | "y" | "z")
}

impl DofMap {
    /// Number the nodes' components; names must be unique and well formed.
    pub fn new(nodes: &[Node], file: &str) -> Result<DofMap, ModelError> {
        let mut map = DofMap::default();
        for (k, n) in nodes.iter().enumerate() {
            let path = format!("$.nodes[{k}]");
            crate::model::names::check_name(file, &format!("{path}.name"), "node", &n.name)?;
            if map.by_name.contains_key(&n.name) {
                return Err(ModelError::new(
                    file,
                    format!("{path}.name"),
                    format!("duplicate node name \"{}\"", n.name),
                ));
            }
            let mut comps = n.components.clone();
            if let Some(m) = n.modes {
                if m == 0 || m > MAX_MODES {
                    return Err(ModelError::new(
                        file,
                        format!("{path}.modes"),
                        format!("must be in 1..={MAX_MODES}, got {m}"),
                    ));
                }
                comps.extend((1..=m).map(|i| format!("q{i}")));
            }
            if comps.is_empty() {
                return Err(ModelError::new(
                    file,
                    format!("{path}.components"),
                    "a node needs at least one component",
                ));
            }
            let mut seen = std::collections::HashSet::new();
            for (j, c) in comps.iter().enumerate() {
                crate::model::names::check_name(
                    file,
                    &format!("{path}.components[{j}]"),
                    "component",
                    c,
                )?;
                if ["vel", "acc", "jerk"].contains(&c.as_str()) {
                    return Err(ModelError::new(
                        file,
                        format!("{path}.components[{j}]"),
                        format!("\"{c}\" is reserved for channel suffixes"),
                    ));
                }
                if !seen.insert(c.as_str()) {
                    return Err(ModelError::new(
                        file,
                        format!("{path}.components[{j}]"),
                        format!("duplicate component \"{c}\""),
                    ));
                }
            }
            let first = map.names.len();
            for c in &comps {
                map.names.push(format!("{}.{}", n.name, c));
            }
            map.by_name.insert(n.name.clone(), map.nodes.len());
            map.nodes.push(NodeInfo {
                name: n.name.clone(),
                components: comps,
                first,
            });
        }
        Ok(map)
    }

    /// Number of full DOFs.
    pub fn len(&self) -> usize {
        self.names.len()
    }
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
    pub fn nodes(&self) -> &[NodeInfo] {
        &self.nodes
    }
    pub fn node(&self, name: &str) -> Option<&NodeInfo> {
        self.by_name.get(name).map(|&i| &self.nodes[i])
    }
    /// Index of component `comp` of node `node`.
    pub fn index(&self, node: &str, comp: &str) -> Option<usize> {
        let n = self.node(node)?;
        n.components
            .iter()
            .position(|c| c == comp)
            .map(|k| n.first + k)
    }
    /// Index of a dotted DOF reference `node.comp`.
    pub fn lookup(&self, dotted: &str) -> Option<usize> {
        let (n, c) = dotted.split_once('.')?;
        self.index(n, c)
    }
    /// Resolve `node.comp` or give an error naming what is wrong.
    pub fn resolve(&self, dotted: &str, file: &str, path: &str) -> Result<usize, ModelError> {
        let Some((n, c)) = dotted.split_once('.') else {
            return Err(ModelError::new(
                file,
                path,
                format!("a DOF is written node.component, got \"{dotted}\""),
            ));
        };
        let Some(node) = self.node(n) else {
            return Err(ModelError::new(
                file,
                path,
                format!("unknown node \"{n}\" in \"{dotted}\""),
            ));
        };
        self.index(n, c).ok_or_else(|| {
            ModelError::new(
                file,
                path,
                format!(
                    "\"{dotted}\": node \"{n}\" has no component \"{c}\" (it has {})",
                    node.components.join(", ")
                ),
            )
        })
    }
    /// Dotted name of full DOF `i`.
    pub fn name(&self, i: usize) -> &str {
        &self.names[i]
    }
    /// Component name of full DOF `i`.
    pub fn component(&self, i: usize) -> &str {
        self.names[i].split_once('.').map(|(_, c)| c).unwrap_or("")
    }
}

/// The one name rule ([`crate::model::names::is_name`]).
pub fn valid_name(s: &str) -> bool {
    crate::model::names::is_name(s)
}

/// An independent (reduced) DOF: an index into Yc, the integrator's state. Full DOFs (indices
/// into Y, the [`DofMap`]'s numbering) stay `usize` where the elements use them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ReducedDof(usize);

impl ReducedDof {
    pub fn new(j: usize) -> ReducedDof {
        ReducedDof(j)
    }
    pub fn index(self) -> usize {
        self.0
    }
}
