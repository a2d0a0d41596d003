//! A lexical pass over the URDF text, before any parser sees it: element nesting and
//! unexpanded xacro, both found in tags only (comments, CDATA, processing instructions and
//! declarations are skipped, so a comment that mentions `<xacro:include>` or `${pi}` is no
//! xacro), each reported with its line.

use super::MAX_DEPTH;
use crate::{ModelError, UrdfReason};

/// Attribute-value fragments that only unexpanded xacro has: a `${…}` expression and the
/// `$(find …)` / `$(arg …)` substitution arguments.
const XACRO_VALUES: [&str; 3] = ["${", "$(find ", "$(arg "];

/// Checks nesting depth and xacro in every tag of `text`; `file` names it in errors.
///
/// Nesting deeper than [`MAX_DEPTH`] is refused before any parser sees the text: the XML and
/// URDF parsers recurse per level, so 30 000 nested elements would overflow the stack. An
/// element in the `xacro:` prefix or an attribute value holding a xacro substitution marks
/// unexpanded input. Expanded xacro output often keeps the `xmlns:xacro` declaration, so the
/// declaration alone does not.
pub(super) fn check(file: &str, text: &str) -> Result<(), ModelError> {
    let b = text.as_bytes();
    let (mut i, mut depth) = (0, 0usize);
    let skip_to = |from: usize, end: &str| -> usize {
        text[from..]
            .find(end)
            .map_or(b.len(), |k| from + k + end.len())
    };
    let line_at = |at: usize| text[..at].matches('\n').count() + 1;
    while let Some(k) = text[i..].find('<') {
        i += k;
        let rest = &text[i..];
        if rest.starts_with("<!--") {
            i = skip_to(i, "-->");
        } else if rest.starts_with("<![CDATA[") {
            i = skip_to(i, "]]>");
        } else if rest.starts_with("<?") {
            i = skip_to(i, "?>");
        } else if rest.starts_with("<!") {
            i = skip_to(i, ">");
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i, ">");
        } else {
            let j = tag_end(b, i);
            xacro_tag(file, &text[i..j.min(b.len())], line_at(i))?;
            if j > i + 1 && b[j.min(b.len()) - 1] != b'/' {
                depth += 1;
                if depth > MAX_DEPTH {
                    let reason = UrdfReason::TooDeep {
                        max: MAX_DEPTH,
                        line: line_at(i),
                    };
                    return Err(ModelError::urdf(file, "XML", reason));
                }
            }
            i = j + 1;
        }
        if i >= b.len() {
            break;
        }
    }
    Ok(())
}

/// The index of the `>` that ends the opening tag starting at `i` (outside quoted attribute
/// values, which may hold `>`), or the text's length.
fn tag_end(b: &[u8], i: usize) -> usize {
    let (mut j, mut quote) = (i + 1, None);
    while j < b.len() {
        match (quote, b[j]) {
            (None, b'"' | b'\'') => quote = Some(b[j]),
            (Some(q), c) if c == q => quote = None,
            (None, b'>') => break,
            _ => {}
        }
        j += 1;
    }
    j
}

/// Refuses an opening tag (`<name attr="…" …`, without its `>`) in the xacro namespace or with
/// a xacro substitution in an attribute value. Outside its quoted values a tag holds only
/// names, `=` and spaces, so searching the whole tag searches its values.
fn xacro_tag(file: &str, tag: &str, line: usize) -> Result<(), ModelError> {
    let name_end = tag[1..]
        .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .map_or(tag.len(), |k| k + 1);
    let name = &tag[1..name_end];
    let found = if name.starts_with("xacro:") {
        Some(format!("<{name}>"))
    } else {
        XACRO_VALUES
            .iter()
            .find(|v| tag.contains(*v))
            .map(|v| format!("`{}` in <{name}>", v.trim_end()))
    };
    match found {
        Some(found) => Err(ModelError::urdf(
            file,
            "robot",
            UrdfReason::XacroContent { line, found },
        )),
        None => Ok(()),
    }
}
