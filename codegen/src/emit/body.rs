//! Straight-line function bodies written as text, past syn and prettyplease.
//!
//! Why: the `let` bindings of the generated functions are nearly all of a robot module's tokens
//! (a 12-joint chain: about a million), and turning them into tokens, parsing those into a
//! syntax tree and printing it back took most of the generation time, to print each binding on
//! a line of its own exactly as it is written here. So a body's statements are written as the
//! text prettyplease prints for them ([`Body`]), carried through syn and prettyplease as one
//! raw string in a placeholder statement `__symdyn_body!(r#"…"#);`, and spliced back in place
//! of that statement, at its indentation, after formatting ([`splice`]).
//!
//! The text equals prettyplease's output as long as every statement fits on its line (then
//! prettyplease breaks none of them). [`splice`] checks that with each placeholder's
//! indentation and refuses otherwise; [`crate::generate`] then formats the module the long
//! way, from the statements as tokens ([`expand_bodies`]).

use proc_macro2::{Group, TokenStream, TokenTree};

/// The macro of the placeholder statement.
const MACRO: &str = "__symdyn_body";

/// The placeholder statement's start, as prettyplease prints it.
const MARK: &str = "__symdyn_body!(";

/// Width within which prettyplease prints a statement on one line (its margin, 89, with room
/// to spare).
const WIDTH: usize = 84;

/// A body's statements, one a line, each written as prettyplease prints it.
#[derive(Debug, Default)]
pub(super) struct Body {
    text: String,
    longest: usize,
}

impl Body {
    /// Appends one statement (without a line break).
    #[cfg(test)]
    pub(super) fn push(&mut self, statement: &str) {
        self.push_with(|t| t.push_str(statement));
    }

    /// Appends the statement that `write` writes (ASCII, without a line break) straight into
    /// the body's text.
    pub(super) fn push_with(&mut self, write: impl FnOnce(&mut String)) {
        if !self.text.is_empty() {
            self.text.push('\n');
        }
        let start = self.text.len();
        write(&mut self.text);
        // Bytes, at least the characters: a conservative width.
        self.longest = self.longest.max(self.text.len() - start);
    }

    /// The statements as tokens: the placeholder statement, or (with `placeholder` off, and
    /// for text that a raw string cannot carry) the statements themselves; nothing for an
    /// empty body.
    pub(super) fn tokens(&self, placeholder: bool) -> TokenStream {
        if self.text.is_empty() {
            return TokenStream::new();
        }
        let text = if placeholder && !self.text.contains("\"#") && self.longest < WIDTH {
            format!("{MARK}r#\"{}|{}\"#);", self.longest, self.text)
        } else {
            self.text.clone()
        };
        text.parse()
            .expect("a generated statement is valid Rust (a bug in symdyn otherwise)")
    }
}

/// `formatted` (prettyplease's output) with every placeholder statement replaced by its
/// statements, one a line at the placeholder's indentation; `None` if some statement would not
/// fit on its line there (prettyplease would have broken it).
pub fn splice_bodies(formatted: &str) -> Option<String> {
    let mut out = String::with_capacity(formatted.len() * 4);
    let mut rest = formatted;
    while let Some(at) = rest.find(MARK) {
        let line = rest[..at].rfind('\n').map_or(0, |i| i + 1);
        let indent = &rest[line..at];
        let open = at + rest[at..].find("r#\"")? + 3;
        let close = open + rest[open..].find("\"#")?;
        let (longest, text) = rest[open..close].split_once('|')?;
        let longest: usize = longest.parse().ok()?;
        if !indent.bytes().all(|b| b == b' ') || indent.len() + longest > WIDTH {
            return None;
        }
        out.push_str(&rest[..line]);
        for statement in text.split('\n') {
            out.push_str(indent);
            out.push_str(statement);
            out.push('\n');
        }
        // The rest of the placeholder: `);` and its line break, wherever prettyplease put them.
        let end = close + rest[close..].find(");")? + 2;
        let end = rest[end..].find('\n').map_or(rest.len(), |i| end + i + 1);
        rest = &rest[end..];
    }
    out.push_str(rest);
    Some(out)
}

/// `tokens` with every placeholder statement replaced by the statements it carries: what
/// formats the long way when [`splice_bodies`] refuses.
pub fn expand_bodies(tokens: TokenStream) -> TokenStream {
    let mut out = TokenStream::new();
    let mut iter = tokens.into_iter();
    while let Some(tt) = iter.next() {
        match tt {
            TokenTree::Ident(ref i) if *i == MACRO => {
                // `!`, then `(r#"…"#)`, then `;`.
                let (_bang, group, _semi) = (iter.next(), iter.next(), iter.next());
                let Some(TokenTree::Group(group)) = group else {
                    unreachable!("a placeholder is `{MACRO}!(r#\"…\"#);`");
                };
                let raw = group.stream().to_string();
                let statements = raw
                    .strip_prefix("r#\"")
                    .and_then(|r| r.strip_suffix("\"#"))
                    .and_then(|r| r.split_once('|'))
                    .map(|(_, text)| text)
                    .expect("a placeholder carries `longest|statements`");
                out.extend(
                    statements
                        .parse::<TokenStream>()
                        .expect("a generated statement is valid Rust"),
                );
            }
            TokenTree::Group(g) => {
                let mut inner = Group::new(g.delimiter(), expand_bodies(g.stream()));
                inner.set_span(g.span());
                out.extend([TokenTree::Group(inner)]);
            }
            other => out.extend([other]),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A body spliced into formatted code reads as prettyplease prints the statements.
    #[test]
    fn splicing_a_placeholder_equals_formatting_the_statements() {
        let mut body = Body::default();
        body.push("let x1 = q[0] * 0.5;");
        body.push("let (s1, c1) = ::symdyn_runtime::math::sin_cos(q[1]);");
        body.push("t[3] = x1;");
        let wrap = |b: TokenStream| {
            let f: syn::File = syn::parse2(quote::quote!(
                pub mod m { pub fn f(q: &[f64; 2], t: &mut [f64; 4]) { let _ = q; #b } }
            ))
            .unwrap();
            prettyplease::unparse(&f)
        };
        let direct = wrap(body.tokens(false));
        assert_eq!(wrap(expand_bodies(body.tokens(true))), direct);
        let spliced = splice_bodies(&wrap(body.tokens(true))).unwrap();
        assert_eq!(spliced, direct);
        assert!(!spliced.contains(MARK));
    }

    /// A statement that would not fit at its indentation refuses the splice.
    #[test]
    fn a_statement_too_long_for_its_line_refuses() {
        let long = format!("let x1 = {};", vec!["q[0]"; 16].join(" + "));
        let text = format!("        {MARK}r#\"{}|{long}\"#);\n", long.len());
        assert_eq!(splice_bodies(&text), None);
    }
}
