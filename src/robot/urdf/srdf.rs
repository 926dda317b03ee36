//! MoveIt SRDF files: the link pairs of `<disable_collisions link1=... link2=...>`.

use std::collections::HashSet;
use std::path::Path;

use super::UrdfError;

/// The unordered link pairs (lower name first) an SRDF disables. Each named link must be one
/// of `links` (the URDF's).
pub fn disabled_pairs(
    path: &Path,
    links: &HashSet<&str>,
) -> Result<HashSet<(String, String)>, UrdfError> {
    let invalid = |element: String, problem: String| UrdfError::Invalid {
        path: path.to_path_buf(),
        element,
        problem,
    };
    let bytes = super::load::read(path)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        invalid(
            "robot".into(),
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    let doc = roxmltree::Document::parse(&text)
        .map_err(|e| invalid("robot".into(), format!("not readable XML: {e}")))?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(invalid(
            format!("<{}>", root.tag_name().name()),
            "an SRDF's root element is <robot>".into(),
        ));
    }
    let mut out = HashSet::new();
    for (i, e) in root
        .children()
        .filter(|n| n.has_tag_name("disable_collisions"))
        .enumerate()
    {
        let element = format!("disable_collisions[{i}]");
        let get = |attr: &str| -> Result<String, UrdfError> {
            let v = e
                .attribute(attr)
                .ok_or_else(|| invalid(element.clone(), format!("has no {attr} attribute")))?;
            if !links.contains(v) {
                return Err(invalid(
                    element.clone(),
                    format!("{attr} {v:?} is not a link of the URDF"),
                ));
            }
            Ok(v.to_string())
        };
        let (a, b) = (get("link1")?, get("link2")?);
        out.insert(if a <= b { (a, b) } else { (b, a) });
    }
    Ok(out)
}
