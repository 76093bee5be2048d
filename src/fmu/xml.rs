//! A tiny XML tree and writer: elements with ordered attributes and children, text escaped in
//! exactly one place ([`escape`]). The typed model description ([`super::description`]) lowers
//! itself to this tree; nothing else writes XML.

use std::fmt::Write as _;

/// One XML element.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Element {
    pub name: &'static str,
    pub attrs: Vec<(&'static str, String)>,
    pub children: Vec<Element>,
    /// Character content (escaped on output); used by the HTML documentation.
    pub text: Option<String>,
}

impl Element {
    /// An empty element.
    pub fn new(name: &'static str) -> Element {
        Element {
            name,
            ..Default::default()
        }
    }
    /// Add an attribute.
    pub fn attr(mut self, key: &'static str, value: impl ToString) -> Element {
        self.attrs.push((key, value.to_string()));
        self
    }
    /// Add an attribute if `value` is `Some`.
    pub fn opt_attr<T: ToString>(self, key: &'static str, value: Option<T>) -> Element {
        match value {
            Some(v) => self.attr(key, v),
            None => self,
        }
    }
    /// Add a child.
    pub fn child(mut self, c: Element) -> Element {
        self.children.push(c);
        self
    }
    /// Add children.
    pub fn children(mut self, cs: impl IntoIterator<Item = Element>) -> Element {
        self.children.extend(cs);
        self
    }
    /// Set the text content.
    pub fn text(mut self, t: impl Into<String>) -> Element {
        self.text = Some(t.into());
        self
    }

    /// The document: XML declaration and this element, indented by two spaces.
    pub fn to_document(&self) -> String {
        let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        self.write(&mut s, 0);
        s
    }

    /// This element alone (no declaration).
    pub fn to_fragment(&self) -> String {
        let mut s = String::new();
        self.write(&mut s, 0);
        s
    }

    fn write(&self, out: &mut String, depth: usize) {
        let pad = "  ".repeat(depth);
        let _ = write!(out, "{pad}<{}", self.name);
        for (k, v) in &self.attrs {
            let _ = write!(out, " {k}=\"{}\"", escape(v));
        }
        match (&self.text, self.children.is_empty()) {
            (None, true) => out.push_str("/>\n"),
            (Some(t), true) => {
                let _ = writeln!(out, ">{}</{}>", escape(t), self.name);
            }
            (t, false) => {
                out.push_str(">\n");
                if let Some(t) = t {
                    let _ = writeln!(out, "{pad}  {}", escape(t));
                }
                for c in &self.children {
                    c.write(out, depth + 1);
                }
                let _ = writeln!(out, "{pad}</{}>", self.name);
            }
        }
    }
}

/// Escape text for attribute values and character data: the five XML specials, and the
/// whitespace control characters that attribute-value normalization would otherwise turn into
/// spaces (XML 1.0 section 3.3.3). Characters XML 1.0 does not allow at all (other C0 controls,
/// U+FFFE, U+FFFF; section 2.2), not even as references, are replaced by U+FFFD, so that no
/// input gives a file that is not well-formed (the model loader refuses them in free text).
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c if !crate::model::names::is_xml_char(c) => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_the_specials() {
        // The five predefined entities of XML 1.0 section 4.6.
        assert_eq!(
            escape(r#"a<b & c>"d" 'e'"#),
            "a&lt;b &amp; c&gt;&quot;d&quot; &apos;e&apos;"
        );
        // Already-escaped text is escaped again (no double-decoding on read).
        assert_eq!(escape("&amp;"), "&amp;amp;");
        // Line breaks survive attribute normalization only as character references.
        assert_eq!(escape("x\ny\tz"), "x&#10;y&#9;z");
        assert_eq!(escape("bell\u{7}"), "bell\u{FFFD}");
        // Not characters in XML 1.0 at all (section 2.2): replaced, never written.
        assert_eq!(escape("a\u{FFFF}b\u{FFFE}"), "a\u{FFFD}b\u{FFFD}");
        assert_eq!(escape("\u{10FFFF}\u{E000}"), "\u{10FFFF}\u{E000}");
        assert_eq!(escape("Müller €"), "Müller €");
    }

    #[test]
    fn writes_nested_elements() {
        let e = Element::new("a")
            .attr("k", "1 < 2")
            .child(Element::new("b"))
            .child(Element::new("c").text("x&y"));
        assert_eq!(
            e.to_fragment(),
            "<a k=\"1 &lt; 2\">\n  <b/>\n  <c>x&amp;y</c>\n</a>\n"
        );
    }
}
