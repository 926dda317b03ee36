//! The YAML of a ROS `map_server` map: one mapping of keys to scalars or lists of scalars,
//! read with a real YAML parser (`yaml-rust2`'s event API) in block or flow style, quoted or
//! plain. Refused, with the file, the key and the problem: a syntax error (bad indentation
//! included), a key given twice, a nested mapping, an alias (`*a`: it could expand without
//! bound), more than one document, or a document that is not a mapping.

use std::path::Path;

use yaml_rust2::parser::{Event, Parser};
use yaml_rust2::scanner::Marker;

use super::invalid;
use crate::scene::SceneError;

/// A value of the map file: a scalar's text, or a list of scalars' texts.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Value {
    /// A scalar, quoted or plain, as written (quotes removed, escapes decoded).
    Scalar(String),
    /// A list of scalars (`[0.0, 0.0, 0.0]` or a block list).
    List(Vec<String>),
}

/// One `key: value` of the file, with the line of its key.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Entry {
    /// The key.
    pub key: String,
    /// Its value.
    pub value: Value,
    /// Line of the key, from 1.
    pub line: usize,
}

fn syntax(file: &Path, m: Marker, problem: &str) -> SceneError {
    invalid(
        file,
        "yaml",
        format!("line {}, column {}: {problem}", m.line(), m.col() + 1),
    )
}

/// Reads the file's single top-level mapping, in order.
pub(super) fn entries(text: &str, file: &Path) -> Result<Vec<Entry>, SceneError> {
    let mut parser = Parser::new_from_str(text);
    let mut next = || -> Result<(Event, Marker), SceneError> {
        parser
            .next_token()
            .map_err(|e| syntax(file, *e.marker(), e.info()))
    };
    let mut out: Vec<Entry> = Vec::new();
    let mut documents = 0;
    loop {
        let (event, mark) = next()?;
        match event {
            Event::StreamStart | Event::DocumentEnd | Event::Nothing => {}
            Event::StreamEnd => break,
            Event::DocumentStart => {
                documents += 1;
                if documents > 1 {
                    return Err(syntax(file, mark, "a map file holds one YAML document"));
                }
            }
            Event::MappingStart(..) if out.is_empty() => read_mapping(&mut next, file, &mut out)?,
            Event::Alias(_) => return Err(alias(file, mark)),
            _ => {
                return Err(syntax(
                    file,
                    mark,
                    "a map file is a mapping of `key: value` (image, resolution, origin, ...)",
                ));
            }
        }
    }
    if out.is_empty() {
        return Err(invalid(
            file,
            "yaml",
            "holds no `key: value` (image, resolution, origin, ...)".into(),
        ));
    }
    Ok(out)
}

fn alias(file: &Path, m: Marker) -> SceneError {
    syntax(file, m, "aliases (*name) are not supported in a map file")
}

/// The entries of the top-level mapping, up to its end.
fn read_mapping(
    next: &mut impl FnMut() -> Result<(Event, Marker), SceneError>,
    file: &Path,
    out: &mut Vec<Entry>,
) -> Result<(), SceneError> {
    loop {
        let (event, mark) = next()?;
        let key = match event {
            Event::MappingEnd => return Ok(()),
            Event::Scalar(k, ..) => k,
            Event::Alias(_) => return Err(alias(file, mark)),
            _ => return Err(syntax(file, mark, "a key must be a plain word")),
        };
        let line = mark.line();
        if let Some(first) = out.iter().find(|e| e.key == key) {
            return Err(invalid(
                file,
                &key,
                format!("is given twice (lines {} and {line})", first.line),
            ));
        }
        let (event, mark) = next()?;
        let value = match event {
            Event::Scalar(v, ..) => Value::Scalar(v),
            Event::SequenceStart(..) => {
                let mut items = Vec::new();
                loop {
                    match next()? {
                        (Event::SequenceEnd, _) => break,
                        (Event::Scalar(v, ..), _) => items.push(v),
                        (Event::Alias(_), m) => return Err(alias(file, m)),
                        _ => {
                            return Err(invalid(
                                file,
                                &key,
                                format!("line {line}: a list here holds plain values only"),
                            ));
                        }
                    }
                }
                Value::List(items)
            }
            Event::Alias(_) => return Err(alias(file, mark)),
            _ => {
                return Err(invalid(
                    file,
                    &key,
                    format!("line {line}: must be a value or a list, not a mapping"),
                ));
            }
        };
        out.push(Entry { key, value, line });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Vec<Entry>, String> {
        entries(text, Path::new("m.yaml")).map_err(|e| e.to_string())
    }

    fn scalar(e: &[Entry], key: &str) -> Option<String> {
        e.iter()
            .find(|e| e.key == key)
            .and_then(|e| match &e.value {
                Value::Scalar(s) => Some(s.clone()),
                Value::List(_) => None,
            })
    }

    #[test]
    fn block_flow_quoted_and_commented() {
        let block =
            read("# a map\nimage: \"m#1.pgm\"  # quoted\nresolution: 0.05\norigin: [1, 2, 0]\n")
                .unwrap();
        assert_eq!(scalar(&block, "image").as_deref(), Some("m#1.pgm"));
        assert_eq!(scalar(&block, "resolution").as_deref(), Some("0.05"));
        assert_eq!(
            block[2].value,
            Value::List(vec!["1".into(), "2".into(), "0".into()])
        );
        assert_eq!(block[1].line, 3);
        let flow = read("{image: 'a b.pgm', resolution: 0.05, origin: [0.0, 0.0, 0.0]}").unwrap();
        assert_eq!(scalar(&flow, "image").as_deref(), Some("a b.pgm"));
        assert_eq!(scalar(&flow, "resolution").as_deref(), Some("0.05"));
        let list = read("---\nimage: m.pgm\norigin:\n  - 0.5\n  - 1.5\n  - 0\n").unwrap();
        assert_eq!(
            list[1].value,
            Value::List(vec!["0.5".into(), "1.5".into(), "0".into()])
        );
    }

    #[test]
    fn bad_files_name_the_key_and_the_problem() {
        for (text, says) in [
            (
                "image: a.pgm\nimage: b.pgm\n",
                "m.yaml: image: is given twice (lines 1 and 2)",
            ),
            ("image: m.pgm\n  resolution: 0.05\n", "m.yaml: yaml: line 2"),
            (
                "image: m.pgm\nresolution: {a: 1}\n",
                "m.yaml: resolution: line 2: must be a value",
            ),
            (
                "a: &x [1, 2]\norigin: *x\n",
                "aliases (*name) are not supported",
            ),
            ("image: a\n---\nimage: b\n", "one YAML document"),
            ("- a\n- b\n", "a map file is a mapping"),
            ("", "holds no `key: value`"),
            ("image: [a\n", "m.yaml: yaml: line"),
        ] {
            let e = read(text).unwrap_err();
            assert!(e.contains(says), "{text:?}: {e}");
        }
    }
}
