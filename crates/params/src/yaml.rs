//! A YAML tree that keeps the line of every node, built from yaml-rust2's event parser
//! (its own `Yaml` type forgets positions, and errors must name `file:line`).

use std::collections::HashMap;

use yaml_rust2::parser::{Event, Parser, Tag};
use yaml_rust2::scanner::{Marker, TScalarStyle};

/// One YAML node with the 1-based line where it starts.
#[derive(Debug, Clone)]
pub(crate) struct Node {
    pub line: usize,
    pub kind: Kind,
}

/// The shape of a node.
#[derive(Debug, Clone)]
pub(crate) enum Kind {
    /// A scalar: its text and whether it is a string regardless of content (quoted,
    /// block, or tagged `!!str`).
    Scalar { text: String, quoted: bool },
    /// A sequence.
    Seq(Vec<Node>),
    /// A mapping, in file order; keys are scalars (with the key's line in the node).
    Map(Vec<(Node, Node)>),
}

/// A syntax error: 1-based line and column and the parser's message.
#[derive(Debug)]
pub(crate) struct SyntaxError {
    pub line: usize,
    pub col: usize,
    pub msg: String,
}

/// Deepest nesting of sequences and mappings accepted (parameter files are a few levels
/// deep; the limit keeps the recursive walks over the tree, and dropping it, off the end
/// of the stack).
pub(crate) const MAX_DEPTH: usize = 64;

/// Most nodes a text may expand to, aliases counted at their full size (a few lines of
/// nested aliases, "billion laughs", would otherwise expand to gigabytes).
pub(crate) const MAX_NODES: usize = 100_000;

/// Nodes in the tree of `n` (itself included); recursion is bounded by [`MAX_DEPTH`].
fn size(n: &Node) -> usize {
    match &n.kind {
        Kind::Scalar { .. } => 1,
        Kind::Seq(items) => 1 + items.iter().map(size).sum::<usize>(),
        Kind::Map(items) => 1 + items.iter().map(|(k, v)| size(k) + size(v)).sum::<usize>(),
    }
}

enum Frame {
    Seq(usize, Vec<Node>, usize),
    Map(usize, Vec<(Node, Node)>, Option<Node>, usize),
}

fn syntax(mark: Marker, msg: impl Into<String>) -> SyntaxError {
    SyntaxError {
        line: mark.line(),
        col: mark.col() + 1,
        msg: msg.into(),
    }
}

fn is_str_tag(tag: &Option<Tag>) -> Result<bool, String> {
    match tag {
        None => Ok(false),
        Some(t) if t.suffix == "str" => Ok(true),
        Some(t) => Err(format!("unsupported YAML tag `{}{}`", t.handle, t.suffix)),
    }
}

/// Parse a YAML text into its documents (each a [`Node`]); an empty text has none.
pub(crate) fn parse(text: &str) -> Result<Vec<Node>, SyntaxError> {
    let mut parser = Parser::new_from_str(text);
    let mut docs = Vec::new();
    let mut stack: Vec<Frame> = Vec::new();
    let mut anchors: HashMap<usize, (Node, usize)> = HashMap::new();
    let mut nodes = 0usize;
    loop {
        let (event, mark) = parser
            .next_token()
            .map_err(|e| syntax(*e.marker(), e.info().to_owned()))?;
        let line = mark.line();
        let finished: Option<(Node, usize)> = match event {
            Event::StreamEnd => break,
            Event::Nothing | Event::StreamStart | Event::DocumentStart | Event::DocumentEnd => None,
            Event::Alias(id) => match anchors.get(&id) {
                Some((n, n_size)) => {
                    // The alias stands for a copy; count it fully (the node itself is
                    // counted once more below).
                    nodes = nodes.saturating_add(n_size - 1);
                    if nodes > MAX_NODES {
                        return Err(syntax(
                            mark,
                            format!("aliases expand to more than {MAX_NODES} nodes"),
                        ));
                    }
                    Some((n.clone(), 0))
                }
                None => return Err(syntax(mark, "alias to an unknown anchor")),
            },
            Event::Scalar(text, style, anchor, tag) => {
                let tagged = is_str_tag(&tag).map_err(|m| syntax(mark, m))?;
                let quoted = tagged || !matches!(style, TScalarStyle::Plain);
                Some((
                    Node {
                        line,
                        kind: Kind::Scalar { text, quoted },
                    },
                    anchor,
                ))
            }
            Event::SequenceStart(anchor, tag) => {
                is_str_tag(&tag).map_err(|m| syntax(mark, m))?;
                if stack.len() >= MAX_DEPTH {
                    return Err(syntax(
                        mark,
                        format!("nesting deeper than {MAX_DEPTH} levels"),
                    ));
                }
                stack.push(Frame::Seq(line, Vec::new(), anchor));
                None
            }
            Event::MappingStart(anchor, tag) => {
                is_str_tag(&tag).map_err(|m| syntax(mark, m))?;
                if stack.len() >= MAX_DEPTH {
                    return Err(syntax(
                        mark,
                        format!("nesting deeper than {MAX_DEPTH} levels"),
                    ));
                }
                stack.push(Frame::Map(line, Vec::new(), None, anchor));
                None
            }
            Event::SequenceEnd => match stack.pop() {
                Some(Frame::Seq(l, items, anchor)) => Some((
                    Node {
                        line: l,
                        kind: Kind::Seq(items),
                    },
                    anchor,
                )),
                _ => return Err(syntax(mark, "unbalanced sequence end")),
            },
            Event::MappingEnd => match stack.pop() {
                Some(Frame::Map(l, items, None, anchor)) => Some((
                    Node {
                        line: l,
                        kind: Kind::Map(items),
                    },
                    anchor,
                )),
                _ => return Err(syntax(mark, "unbalanced mapping end")),
            },
        };
        if let Some((node, anchor)) = finished {
            nodes += 1;
            if nodes > MAX_NODES {
                return Err(syntax(mark, format!("more than {MAX_NODES} nodes")));
            }
            if anchor != 0 {
                let n_size = size(&node);
                anchors.insert(anchor, (node.clone(), n_size));
            }
            match stack.last_mut() {
                None => docs.push(node),
                Some(Frame::Seq(_, items, _)) => items.push(node),
                Some(Frame::Map(_, items, pending, _)) => match pending.take() {
                    None => *pending = Some(node),
                    Some(key) => items.push((key, node)),
                },
            }
        }
    }
    Ok(docs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_kept() {
        let docs = parse("a:\n  b: 1\n  c: [1, 2]\n").expect("valid YAML");
        let Kind::Map(top) = &docs[0].kind else {
            panic!("map")
        };
        let Kind::Map(inner) = &top[0].1.kind else {
            panic!("map")
        };
        assert_eq!(inner[0].0.line, 2);
        assert_eq!(inner[1].0.line, 3);
        assert!(matches!(&inner[1].1.kind, Kind::Seq(v) if v.len() == 2));
    }

    #[test]
    fn syntax_errors_have_a_line() {
        let e = parse("a:\n  b: 1\n c: [1, 2\n").expect_err("invalid YAML");
        assert!(e.line >= 3, "{e:?}");
    }

    #[test]
    fn quoting_and_tags() {
        let docs = parse("a: '1'\nb: !!str 2\nc: 3\n").expect("valid YAML");
        let Kind::Map(m) = &docs[0].kind else {
            panic!("map")
        };
        let quoted: Vec<bool> = m
            .iter()
            .map(|(_, v)| matches!(v.kind, Kind::Scalar { quoted: true, .. }))
            .collect();
        assert_eq!(quoted, [true, true, false]);
        assert!(parse("a: !!python/object 1\n").is_err());
    }

    #[test]
    fn nested_aliases_cannot_expand_without_bound() {
        // "Billion laughs": 9 levels of 10 aliases each would be 10^9 scalars.
        let mut text = String::from("l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n");
        for i in 1..10 {
            let refs = vec![format!("*l{}", i - 1); 10].join(", ");
            text.push_str(&format!("l{i}: &l{i} [{refs}]\n"));
        }
        let e = parse(&text).expect_err("must not expand");
        assert!(e.msg.contains("more than 100000 nodes"), "{e:?}");
        // The 4th level expands to 11111 nodes (10^4 scalars + 1111 sequences), which is fine.
        let small: String = text.lines().take(4).map(|l| format!("{l}\n")).collect();
        assert!(parse(&small).is_ok());
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        // yaml-rust2 stops at its own recursion limit (256 levels); ours is lower.
        for depth in [100, 100_000] {
            let deep = format!("a: {}{}\n", "[".repeat(depth), "]".repeat(depth));
            let e = parse(&deep).expect_err("too deep");
            assert_eq!(e.line, 1, "{e:?}");
        }
        let e = parse(&format!("a: {}{}\n", "[".repeat(100), "]".repeat(100))).unwrap_err();
        assert!(e.msg.contains("nesting deeper than 64 levels"), "{e:?}");
        let ok = format!("a: {}1{}\n", "[".repeat(62), "]".repeat(62));
        assert!(parse(&ok).is_ok());
    }

    #[test]
    fn anchors_and_aliases() {
        let docs = parse("a: &x 1.5\nb: *x\n").expect("valid YAML");
        let Kind::Map(m) = &docs[0].kind else {
            panic!("map")
        };
        assert!(matches!(&m[1].1.kind, Kind::Scalar { text, .. } if text == "1.5"));
    }
}
