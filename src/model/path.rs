//! Model values by path: `options.speed`, `elements.front_tire.k` (array items by their
//! `name`), `$.elements[3].k`, `elements.body.inertia[0]`. Parameters, FMU parameters and sweeps
//! all change a model through this one mechanism.

use serde_json::Value;
use thiserror::Error;

/// A path that does not lead to a number of the model. The caller adds the file and where the
/// path was written (`$.fmi.parameters[2].path`, a sweep parameter).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PathError {
    #[error("empty component in path \"{path}\"")]
    EmptyComponent { path: String },
    #[error("unclosed '[' in path \"{path}\"")]
    UnclosedBracket { path: String },
    #[error("unexpected \"{rest}\" in path \"{path}\"")]
    Unexpected { path: String, rest: String },
    #[error("bad index [{index}] in path \"{path}\"")]
    BadIndex { path: String, index: String },
    #[error("\"{path}\": [{index}] applied to a non-array")]
    NotAnArray { path: String, index: usize },
    #[error("\"{path}\": index {index} out of range (length {len})")]
    OutOfRange {
        path: String,
        index: usize,
        len: usize,
    },
    /// `hint`: "; did you mean ..." or empty.
    #[error("\"{path}\": no item named \"{name}\"{hint}")]
    NoItem {
        path: String,
        name: String,
        hint: String,
    },
    #[error("\"{path}\": no key \"{key}\"")]
    NoKey { path: String, key: String },
    #[error("\"{path}\": \"{key}\" applied to a scalar")]
    Scalar { path: String, key: String },
    #[error("\"{path}\" is not a finite number")]
    NotFinite { path: String },
    /// `hint`: "; did you mean ..." or empty.
    #[error("\"{path}\" is not set in the model file{hint}")]
    NotSet { path: String, hint: String },
    #[error("\"{path}\" is not a number: {value}")]
    NotANumber { path: String, value: String },
    #[error("\"{path}\": {value} is not finite")]
    SetNotFinite { path: String, value: f64 },
}

/// Split a path into keys, names and indices (`[3]`).
pub fn tokens(path: &str) -> Result<Vec<String>, PathError> {
    let p = path
        .strip_prefix("$.")
        .or_else(|| path.strip_prefix('$'))
        .unwrap_or(path);
    let mut out = Vec::new();
    for part in p.split('.') {
        if part.is_empty() {
            return Err(PathError::EmptyComponent { path: path.into() });
        }
        let mut rest = part;
        if let Some(b) = rest.find('[') {
            if b > 0 {
                out.push(rest[..b].to_string());
            }
            rest = &rest[b..];
            while let Some(stripped) = rest.strip_prefix('[') {
                let e = stripped
                    .find(']')
                    .ok_or_else(|| PathError::UnclosedBracket { path: path.into() })?;
                out.push(format!("[{}]", &stripped[..e]));
                rest = &stripped[e + 1..];
            }
            if !rest.is_empty() {
                return Err(PathError::Unexpected {
                    path: path.into(),
                    rest: rest.into(),
                });
            }
        } else {
            out.push(rest.to_string());
        }
    }
    Ok(out)
}

/// The value at `path`, mutably.
pub fn get_mut<'a>(root: &'a mut Value, path: &str) -> Result<&'a mut Value, PathError> {
    let mut cur = root;
    for tok in tokens(path)? {
        cur = if let Some(idx) = tok.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
            let i: usize = idx.parse().map_err(|_| PathError::BadIndex {
                path: path.into(),
                index: idx.into(),
            })?;
            let arr = cur.as_array_mut().ok_or_else(|| PathError::NotAnArray {
                path: path.into(),
                index: i,
            })?;
            let len = arr.len();
            arr.get_mut(i).ok_or_else(|| PathError::OutOfRange {
                path: path.into(),
                index: i,
                len,
            })?
        } else {
            match cur {
                Value::Array(arr) => {
                    let Some(i) = arr
                        .iter()
                        .position(|v| v.get("name").and_then(Value::as_str) == Some(tok.as_str()))
                    else {
                        let hint = super::names::hint(
                            &tok,
                            arr.iter()
                                .filter_map(|v| v.get("name").and_then(Value::as_str)),
                        );
                        return Err(PathError::NoItem {
                            path: path.into(),
                            name: tok,
                            hint,
                        });
                    };
                    &mut arr[i]
                }
                Value::Object(map) => {
                    if !map.contains_key(&tok) {
                        // A documented default that the file leaves out: create it.
                        map.insert(tok.clone(), Value::Null);
                    }
                    map.get_mut(&tok).ok_or_else(|| PathError::NoKey {
                        path: path.into(),
                        key: tok.clone(),
                    })?
                }
                _ => {
                    return Err(PathError::Scalar {
                        path: path.into(),
                        key: tok,
                    })
                }
            }
        };
    }
    Ok(cur)
}

/// Read a number at `path`.
pub fn get_number(root: &Value, path: &str) -> Result<f64, PathError> {
    let mut copy = root.clone();
    match get_mut(&mut copy, path)? {
        Value::Number(n) => n
            .as_f64()
            .ok_or_else(|| PathError::NotFinite { path: path.into() }),
        Value::Null => Err(PathError::NotSet {
            path: path.into(),
            hint: key_hint(root, path),
        }),
        other => Err(PathError::NotANumber {
            path: path.into(),
            value: other.to_string(),
        }),
    }
}

/// Read a number at `path` of the model file's JSON or, where the file leaves it out, the
/// documented default from the typed `model`. A failure reports the typed model's error: it has
/// every key, so a typo gets its "did you mean".
pub fn get_number_or_default(
    source: &Value,
    model: &crate::model::Model,
    path: &str,
) -> Result<f64, PathError> {
    get_number(source, path).or_else(|e| {
        let typed = serde_json::to_value(model).map_err(|_| e)?;
        get_number(&typed, path)
    })
}

/// For a path that ends in a key the file does not have: "; did you mean ..." with the closest
/// key present at that level, or nothing.
fn key_hint(root: &Value, path: &str) -> String {
    let Ok(toks) = tokens(path) else {
        return String::new();
    };
    let mut cur = root;
    for (i, tok) in toks.iter().enumerate() {
        let next = match cur {
            Value::Object(map) => match map.get(tok) {
                Some(v) => v,
                None => {
                    let Some(key) = super::names::did_you_mean(tok, map.keys().map(String::as_str))
                    else {
                        return String::new();
                    };
                    let mut fixed = toks.clone();
                    fixed[i] = key.to_string();
                    let mut p = String::new();
                    for t in &fixed {
                        if !p.is_empty() && !t.starts_with('[') {
                            p.push('.');
                        }
                        p.push_str(t);
                    }
                    return format!("; did you mean \"{p}\"?");
                }
            },
            Value::Array(arr) => {
                let by_index = tok
                    .strip_prefix('[')
                    .and_then(|t| t.strip_suffix(']'))
                    .and_then(|t| t.parse::<usize>().ok())
                    .and_then(|i| arr.get(i));
                match by_index.or_else(|| {
                    arr.iter()
                        .find(|v| v.get("name").and_then(Value::as_str) == Some(tok.as_str()))
                }) {
                    Some(v) => v,
                    None => return String::new(),
                }
            }
            _ => return String::new(),
        };
        cur = next;
    }
    String::new()
}

/// Set a number at `path` (the key must exist or be a documented default).
pub fn set_number(root: &mut Value, path: &str, value: f64) -> Result<(), PathError> {
    let slot = get_mut(root, path)?;
    match slot {
        Value::Number(_) | Value::Null => {
            // Whole numbers are written as integers: integer fields (a seed, a number of
            // harmonics) accept only those, and float fields accept them too.
            *slot = if value.fract() == 0.0 && value.abs() < 9.0e15 {
                Value::Number(serde_json::Number::from(value as i64))
            } else {
                serde_json::Number::from_f64(value)
                    .map(Value::Number)
                    .ok_or_else(|| PathError::SetNotFinite {
                        path: path.into(),
                        value,
                    })?
            };
            Ok(())
        }
        other => Err(PathError::NotANumber {
            path: path.into(),
            value: other.to_string(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn paths_by_name_index_and_key() {
        let mut v = serde_json::json!({"options": {"speed": 3.0}, "elements": [{"name": "a", "k": 1.0, "i": [1.0, 2.0]}]});
        set_number(&mut v, "elements.a.k", 5.0).unwrap();
        set_number(&mut v, "$.elements[0].i[1]", 7.0).unwrap();
        set_number(&mut v, "options.speed", 4.0).unwrap();
        assert_eq!(get_number(&v, "elements[0].k").unwrap(), 5.0);
        assert_eq!(get_number(&v, "elements.a.i[1]").unwrap(), 7.0);
        assert_eq!(get_number(&v, "options.speed").unwrap(), 4.0);
        // Integers stay integers (serde refuses 1.0 for a u64 seed); 2.5 makes a float.
        let mut r = serde_json::json!({"seed": 1, "n": -3});
        set_number(&mut r, "seed", 7.0).unwrap();
        set_number(&mut r, "n", -4.0).unwrap();
        assert_eq!(r, serde_json::json!({"seed": 7, "n": -4}));
        set_number(&mut r, "seed", 2.5).unwrap();
        assert_eq!(r["seed"], serde_json::json!(2.5));
        assert!(set_number(&mut v, "elements.b.k", 1.0)
            .unwrap_err()
            .to_string()
            .contains("no item named"));
    }

    #[test]
    fn typos_get_a_suggestion() {
        let v = serde_json::json!({"options": {"speed": 3.0},
            "elements": [{"name": "front_tire", "k": 1.0}]});
        let e = get_number(&v, "options.sped").unwrap_err().to_string();
        assert!(e.contains("did you mean \"options.speed\"?"), "{e}");
        let e = get_number(&v, "elements.front_tyre.k")
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean \"front_tire\"?"), "{e}");
        let e = get_number(&v, "elements.front_tire.kk")
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean \"elements.front_tire.k\"?"), "{e}");
        // Nothing close: no suggestion.
        let e = get_number(&v, "options.gravity_constant")
            .unwrap_err()
            .to_string();
        assert!(!e.contains("did you mean"), "{e}");
    }

    #[test]
    fn errors_are_typed_and_name_the_path() {
        let mut v = serde_json::json!({"options": {"speed": 3.0}, "title": "x"});
        assert_eq!(
            get_number(&v, "options.speed[0]"),
            Err(PathError::NotAnArray {
                path: "options.speed[0]".into(),
                index: 0
            })
        );
        assert_eq!(
            set_number(&mut v, "title", 1.0),
            Err(PathError::NotANumber {
                path: "title".into(),
                value: "\"x\"".into()
            })
        );
        assert_eq!(
            get_number(&v, "options..speed"),
            Err(PathError::EmptyComponent {
                path: "options..speed".into()
            })
        );
    }
}
