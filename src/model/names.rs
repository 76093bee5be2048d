//! The one name rule, the free-text rule, and "did you mean" suggestions.
//!
//! Names (nodes, components, elements, guideways, roughness functions, forces, probes, comfort
//! meters, trains, FMU parameters and inputs) become CSV column headers, FMU variable names and
//! XML attribute values, and are joined with '.' into channel names: they are C identifiers,
//! `[A-Za-z_][A-Za-z0-9_]*`, which are safe in all three and make every FMU variable name legal
//! under FMI 2.0's structured naming convention. Free text (titles, descriptions) is escaped on
//! output but may not hold characters XML 1.0 cannot carry at all.

use crate::error::ModelError;

/// The rule as written in messages, the README and the JSON Schema.
pub const NAME_PATTERN: &str = "^[A-Za-z_][A-Za-z0-9_]*$";

/// Is `s` a name: `[A-Za-z_][A-Za-z0-9_]*`?
pub fn is_name(s: &str) -> bool {
    let mut cs = s.chars();
    matches!(cs.next(), Some(c) if c == '_' || c.is_ascii_alphabetic())
        && cs.all(|c| c == '_' || c.is_ascii_alphanumeric())
}

/// Check a name at `path`; `what` says what it names ("node", "element").
pub fn check_name(file: &str, path: &str, what: &str, name: &str) -> Result<(), ModelError> {
    if is_name(name) {
        Ok(())
    } else {
        Err(ModelError::new(
            file,
            path,
            format!(
                "{what} names are letters, digits and '_', not starting with a digit ([A-Za-z_][A-Za-z0-9_]*), got {name:?}"
            ),
        ))
    }
}

/// Is `c` a character XML 1.0 allows in a document (section 2.2, production [2] `Char`)?
pub fn is_xml_char(c: char) -> bool {
    matches!(c as u32, 0x9 | 0xA | 0xD | 0x20..=0xD7FF | 0xE000..=0xFFFD | 0x10000..=0x10FFFF)
}

/// Check free text (a title, a description): any character XML 1.0 can carry.
pub fn check_text(file: &str, path: &str, text: &str) -> Result<(), ModelError> {
    match text.char_indices().find(|(_, c)| !is_xml_char(*c)) {
        None => Ok(()),
        Some((i, c)) => Err(ModelError::new(
            file,
            path,
            format!(
                "character U+{:04X} at byte {i} cannot be written to XML 1.0 (modelDescription.xml, SVG); got {text:?}",
                c as u32
            ),
        )),
    }
}

/// Levenshtein distance in characters (two rows).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The candidate closest to `word`, if it is close enough to be a typo: at most a third of the
/// word's length in edits (at least 1, at most 3). Ties go to the first candidate.
pub fn did_you_mean<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let n = word.chars().count();
    // Long inputs (a pasted file) would make the search quadratic for nothing.
    if n > 200 {
        return None;
    }
    let limit = (n / 3).clamp(1, 3);
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        if c == word || c.chars().count() > n + limit {
            continue;
        }
        let d = edit_distance(word, c);
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// `; did you mean "x"?` or nothing: the tail of an "unknown ..." message.
pub fn hint<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    did_you_mean(word, candidates)
        .map(|c| format!("; did you mean \"{c}\"?"))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        for ok in ["body", "_x", "front_tire", "q1", "A9_b"] {
            assert!(is_name(ok), "{ok}");
        }
        for bad in [
            "",
            "1x",
            "a-b",
            "a,b",
            "a\nb",
            "a\tb",
            "a.b",
            "a b",
            "é",
            "x\u{FFFF}",
            "a\"b",
        ] {
            assert!(!is_name(bad), "{bad:?}");
        }
    }

    #[test]
    fn xml_chars() {
        assert!(check_text("f", "$.title", "tab\tLF\nCR\r & <é> €  𝄞").is_ok());
        for bad in ["\u{FFFF}", "\u{FFFE}", "\u{0}", "\u{1}", "\u{B}", "\u{1F}"] {
            let e = check_text("f", "$.title", &format!("a{bad}")).unwrap_err();
            assert!(e.to_string().contains("$.title"), "{e}");
        }
    }

    #[test]
    fn suggestions() {
        // Levenshtein distances from the textbook examples.
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("flaw", "lawn"), 2);
        let types = ["mass", "spring", "damper", "nonlinear_spring"];
        assert_eq!(did_you_mean("sprnig", types), Some("spring"));
        assert_eq!(did_you_mean("damper", types), None); // an exact match is no typo
        assert_eq!(did_you_mean("beam", types), None); // too far from all
        assert_eq!(
            did_you_mean("body.z.ac", ["body.z", "body.z.acc", "body.z.vel"]),
            Some("body.z.acc")
        );
        assert_eq!(hint("mas", types), "; did you mean \"mass\"?");
    }
}
