//! Free text made safe for the line-based log format, and the log's dates and coordinates.

use super::properties::real;

/// One line of free text: control characters as blanks, blanks collapsed and trimmed.
pub(super) fn one_line(s: &str) -> String {
    let s: String = s
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// One word: [`one_line`] with blanks as `_`, `fallback` when empty.
pub(super) fn one_word(s: &str, fallback: &str) -> String {
    let w = one_line(s).replace(' ', "_");
    if w.is_empty() {
        fallback.to_string()
    } else {
        w
    }
}

/// The text of a `<<<|` … `|>>>` block: no line may start with the terminator.
pub(super) fn block(out: &mut String, lines: &[String]) {
    out.push_str("<<<|\n");
    for l in lines {
        let l = one_line(l);
        if l.starts_with("|>>>") {
            out.push(' ');
        }
        out.push_str(&l);
        out.push('\n');
    }
    out.push_str("|>>>\n");
}

/// An RFC 3339 date as OMPL writes dates, `YYYY-MM-DD HH:MM:SS` (anything else as one word).
pub(super) fn ompl_date(rfc3339: &str) -> String {
    // `YYYY-MM-DDTHH:MM:SS`: digits except at the separators.
    const SHAPE: &[u8; 19] = b"0000-00-00T00:00:00";
    let b = rfc3339.as_bytes();
    let fits = b.len() >= 19
        && SHAPE.iter().zip(b).all(|(&s, &c)| match s {
            b'0' => c.is_ascii_digit(),
            b'T' => matches!(c, b'T' | b't' | b' '),
            _ => c == s,
        });
    if fits {
        format!("{} {}", &rfc3339[..10], &rfc3339[11..19])
    } else {
        one_word(rfc3339, "unknown")
    }
}

/// Coordinates as `[x, y, …]`.
pub(super) fn coords(v: &[f64]) -> String {
    let v: Vec<String> = v.iter().map(|x| real(*x)).collect();
    format!("[{}]", v.join(", "))
}
