//! Protocol version 1 of external planners: the problem line planfig writes and the result
//! line it reads (JSON Lines, UTF-8), checked field by field. Nothing a planner sends is
//! trusted: [`parse_result`] refuses anything but a well-formed result object, and the path
//! is then verified against the scene by [`super::verify`].

use serde::Deserialize;

use crate::scene::Scene;

/// The protocol version planfig speaks.
pub const PROTOCOL: u32 = 1;

/// Longest line planfig reads from a planner (64 MiB), newline included.
pub const MAX_LINE_BYTES: usize = 64 << 20;

/// Per-problem time limit when the scene sets no `max_time_s`, seconds.
pub const DEFAULT_LIMIT_S: f64 = 60.0;

/// What a scene's problems share: everything but the planner name, run and seed,
/// serialised once.
#[derive(Debug, Clone)]
pub struct ProblemTemplate {
    /// `"scene": …, "limits": …` and, for a grid map, `"grid": …`: the tail of the object.
    tail: String,
}

/// The occupancy grid as sent to a planner (the scene's `map`, stated on its own).
#[derive(serde::Serialize)]
struct GridMessage<'a> {
    origin: [f64; 2],
    resolution: f64,
    width: usize,
    height: usize,
    rows: &'a [String],
}

#[derive(serde::Serialize)]
struct Limits {
    max_iterations: u64,
    max_time_s: Option<f64>,
    budget_iterations: u64,
    budget_time_s: Option<f64>,
}

impl ProblemTemplate {
    /// The shared part of the problems of `scene` (as `results.json` stores it).
    pub fn new(scene: &Scene) -> serde_json::Result<ProblemTemplate> {
        let p = &scene.planner;
        let limits = Limits {
            max_iterations: p.max_iterations,
            max_time_s: p.max_time_s,
            budget_iterations: p.budget_iterations,
            budget_time_s: p.budget_time_s,
        };
        let mut tail = String::from("\"scene\":");
        tail.push_str(&serde_json::to_string(scene)?);
        tail.push_str(",\"limits\":");
        tail.push_str(&serde_json::to_string(&limits)?);
        if let Some(m) = &scene.map {
            let grid = GridMessage {
                origin: m.origin,
                resolution: m.resolution,
                width: m.rows.first().map_or(0, String::len),
                height: m.rows.len(),
                rows: &m.rows,
            };
            tail.push_str(",\"grid\":");
            tail.push_str(&serde_json::to_string(&grid)?);
        }
        Ok(ProblemTemplate { tail })
    }

    /// One problem line (newline included).
    pub fn line(&self, planner: &str, run: u32, seed: u64) -> String {
        let mut s = String::with_capacity(self.tail.len() + 96);
        s.push_str("{\"type\":\"problem\",\"protocol\":");
        s.push_str(&PROTOCOL.to_string());
        s.push_str(",\"planner\":");
        // Planner names match [a-z0-9][a-z0-9-]*: no escaping needed, but be exact.
        s.push_str(&serde_json::Value::from(planner).to_string());
        s.push_str(&format!(",\"run\":{run},\"seed\":{seed},"));
        s.push_str(&self.tail);
        s.push_str("}\n");
        s
    }
}

/// A coordinate as a planner may send it: a JSON number, or one of the tokens `NaN`,
/// `Infinity`, `-Infinity` that many JSON writers emit for non-finite numbers (Python's
/// `json` does), so that such a path is refused as `invalid_path` rather than as not JSON.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coord(pub f64);

impl<'de> Deserialize<'de> for Coord {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Num(f64),
            Token(String),
        }
        match Raw::deserialize(d)? {
            Raw::Num(x) => Ok(Coord(x)),
            Raw::Token(t) => match t.as_str() {
                NAN => Ok(Coord(f64::NAN)),
                INF => Ok(Coord(f64::INFINITY)),
                NEG_INF => Ok(Coord(f64::NEG_INFINITY)),
                _ => Err(serde::de::Error::custom(format!("{t:?} is not a number"))),
            },
        }
    }
}

const NAN: &str = "NaN";
const INF: &str = "Infinity";
const NEG_INF: &str = "-Infinity";

/// `line` with every bare `NaN`, `Infinity` and `-Infinity` outside strings quoted, and
/// every number beyond a double's range written as a quoted infinity, or `None` when it has
/// none.
fn quote_non_finite(line: &[u8]) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(line.len() + 16);
    let (mut in_str, mut escaped, mut changed) = (false, false, false);
    let mut i = 0;
    while i < line.len() {
        let b = line[i];
        if in_str {
            out.push(b);
            match (escaped, b) {
                (true, _) => escaped = false,
                (false, b'\\') => escaped = true,
                (false, b'"') => in_str = false,
                _ => {}
            }
            i += 1;
            continue;
        }
        let token = [NEG_INF, INF, NAN]
            .into_iter()
            .find(|t| line[i..].starts_with(t.as_bytes()));
        match (b, token) {
            (b'"', _) => {
                in_str = true;
                out.push(b);
                i += 1;
            }
            (_, Some(t)) => {
                out.push(b'"');
                out.extend_from_slice(t.as_bytes());
                out.push(b'"');
                i += t.len();
                changed = true;
            }
            // A number too large for a double (`1e400`) is an infinity, as a JSON reader
            // that does not refuse it would read it.
            (b'-' | b'0'..=b'9', None) => {
                let n = line[i..]
                    .iter()
                    .take_while(|c| matches!(c, b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E'))
                    .count();
                let text = &line[i..i + n];
                let value = std::str::from_utf8(text)
                    .ok()
                    .and_then(|t| t.parse::<f64>().ok());
                match value {
                    Some(v) if v.is_infinite() => {
                        let t = if v < 0.0 { NEG_INF } else { INF };
                        out.push(b'"');
                        out.extend_from_slice(t.as_bytes());
                        out.push(b'"');
                        changed = true;
                    }
                    _ => out.extend_from_slice(text),
                }
                i += n;
            }
            _ => {
                out.push(b);
                i += 1;
            }
        }
    }
    changed.then_some(out)
}

/// A tree as a planner may send it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TreeMessage {
    /// Node states.
    pub nodes: Vec<Vec<Coord>>,
    /// Parent of each node (the root is its own parent).
    pub parents: Vec<u64>,
}

/// A result line, as parsed (before any check against the scene).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResultMessage {
    /// Must be `"result"`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Whether the planner claims a path.
    pub success: bool,
    /// The path, start to goal.
    pub path: Option<Vec<Vec<Coord>>>,
    /// Iterations the planner made.
    #[serde(default)]
    pub iterations: Option<u64>,
    /// Collision checks the planner made.
    #[serde(default)]
    pub collision_checks: Option<u64>,
    /// The planner's own planning time, seconds.
    #[serde(default)]
    pub plan_time_s: Option<f64>,
    /// One search tree.
    #[serde(default)]
    pub tree: Option<TreeMessage>,
    /// Several search trees.
    #[serde(default)]
    pub trees: Option<Vec<TreeMessage>>,
    /// `[time_s, iteration, best_length]` entries.
    #[serde(default)]
    pub cost_trace: Option<Vec<(Coord, u64, Option<Coord>)>>,
}

/// Why a line is not an acceptable result (for `status: "bad_answer"` or `"not_json"`).
#[derive(Debug, Clone, PartialEq)]
pub enum LineError {
    /// Not JSON at all.
    NotJson(String),
    /// JSON, but not a result object of protocol 1.
    BadAnswer(String),
}

/// Parses one result line (without its newline).
pub fn parse_result(line: &[u8]) -> Result<ResultMessage, LineError> {
    let value: serde_json::Value = match serde_json::from_slice(line) {
        Ok(v) => v,
        Err(e) => quote_non_finite(line)
            .and_then(|l| serde_json::from_slice(&l).ok())
            .ok_or_else(|| LineError::NotJson(format!("not JSON ({e})")))?,
    };
    if !value.is_object() {
        return Err(LineError::BadAnswer("not a JSON object".into()));
    }
    let msg: ResultMessage = serde_json::from_value(value)
        .map_err(|e| LineError::BadAnswer(format!("not a result object: {e}")))?;
    if msg.kind != "result" {
        return Err(LineError::BadAnswer(format!(
            "\"type\" is {:?}, expected \"result\"",
            msg.kind
        )));
    }
    if msg.tree.is_some() && msg.trees.is_some() {
        return Err(LineError::BadAnswer(
            "has both \"tree\" and \"trees\"; send one".into(),
        ));
    }
    if let Some(t) = msg.plan_time_s
        && !(t.is_finite() && t >= 0.0)
    {
        return Err(LineError::BadAnswer(format!(
            "\"plan_time_s\" must be a finite number ≥ 0, got {t}"
        )));
    }
    Ok(msg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path_of(line: &str) -> Vec<Vec<f64>> {
        let m = parse_result(line.as_bytes()).expect("a result");
        m.path
            .expect("a path")
            .into_iter()
            .map(|p| p.into_iter().map(|c| c.0).collect())
            .collect()
    }

    #[test]
    fn numbers_beyond_a_double_are_infinities_not_errors() {
        let p = path_of(r#"{"type":"result","success":true,"path":[[1e400,-1E+999],[0.5,2]]}"#);
        assert_eq!(p[0], [f64::INFINITY, f64::NEG_INFINITY]);
        assert_eq!(p[1], [0.5, 2.0]);
        let p = path_of(r#"{"type":"result","success":true,"path":[[NaN,-Infinity],[1,2]]}"#);
        assert!(p[0][0].is_nan() && p[0][1] == f64::NEG_INFINITY);
    }

    #[test]
    fn finite_numbers_and_strings_are_left_alone() {
        // Negative control: nothing to rewrite, and a string that reads like a number stays.
        assert_eq!(quote_non_finite(br#"{"a":[1e300,-2.5e-400,7]}"#), None);
        let line = br#"{"type":"1e400","success":true,"path":null,"x":1e400}"#;
        let fixed = quote_non_finite(line).expect("the bare 1e400 is rewritten");
        assert_eq!(
            std::str::from_utf8(&fixed).unwrap(),
            r#"{"type":"1e400","success":true,"path":null,"x":"Infinity"}"#
        );
        assert!(matches!(
            parse_result(br#"{"type":"result","success":true,"path":[[1e4x]]}"#),
            Err(LineError::NotJson(_))
        ));
    }

    #[test]
    fn bare_non_finite_tokens_are_numbers_but_not_inside_strings() {
        let m = parse_result(
            br#"{"type":"result","success":true,"path":[[NaN,-Infinity],[1,Infinity]]}"#,
        )
        .expect("a result");
        let p = m.path.expect("a path");
        assert!(p[0][0].0.is_nan());
        assert_eq!(p[0][1].0, f64::NEG_INFINITY);
        assert_eq!(p[1][1].0, f64::INFINITY);
        // A string holding the token stays a string (and is refused as a coordinate).
        assert!(matches!(
            parse_result(br#"{"type":"result","success":true,"path":[["NaN x"]]}"#),
            Err(LineError::BadAnswer(_))
        ));
        assert_eq!(quote_non_finite(br#"{"a":"NaN \" NaN"}"#), None);
    }

    #[test]
    fn what_is_not_a_result_is_classified() {
        assert!(matches!(parse_result(b"hello"), Err(LineError::NotJson(_))));
        assert!(matches!(
            parse_result(b"[1, 2]"),
            Err(LineError::BadAnswer(_))
        ));
        for bad in [
            r#"{"type":"problem","success":true,"path":null}"#,
            r#"{"type":"result","success":true,"path":null,"paths":[]}"#,
            r#"{"type":"result","path":null}"#,
            r#"{"type":"result","success":false,"path":null,"plan_time_s":-1}"#,
            r#"{"type":"result","success":false,"path":null,"tree":{"nodes":[],"parents":[]},"trees":[]}"#,
        ] {
            assert!(
                matches!(parse_result(bad.as_bytes()), Err(LineError::BadAnswer(_))),
                "{bad}"
            );
        }
        // Control: the smallest result is accepted.
        assert!(parse_result(br#"{"type":"result","success":false,"path":null}"#).is_ok());
    }
}
