//! The report's account of a URDF robot's collision model: which links' shapes were replaced
//! by enclosing capsules (issue 20 §3), with both volumes, so a reader sees how conservative
//! the check is where.

use std::fmt::Write;

use super::format::escape;
use crate::scene::robot::urdf::UrdfModel;

/// Litres per cubic metre (URDF lengths are metres).
const LITRES_PER_M3: f64 = 1000.0;

/// A volume in litres, with enough significant digits to tell small finger boxes apart.
fn litres(m3: f64) -> String {
    let l = m3 * LITRES_PER_M3;
    if l == 0.0 {
        "0".to_string()
    } else if l.abs() >= 0.1 {
        format!("{l:.2}")
    } else {
        format!("{l:.2e}")
    }
}

/// How much larger the capsule is than the shape (`—` for a shape without volume, such as
/// an open mesh).
fn ratio(shape: f64, capsule: f64) -> String {
    if shape > 0.0 && shape.is_finite() && capsule.is_finite() {
        format!("{:.1}×", capsule / shape)
    } else {
        "—".to_string()
    }
}

/// Writes the model's approximations as a collapsed table (nothing when it has none).
pub fn approximations(out: &mut String, model: &UrdfModel) {
    let list = &model.approximations;
    if list.is_empty() {
        return;
    }
    let _ = write!(
        out,
        "<details class=\"robot-model\"><summary>Robot model: {} collision shape(s) of the URDF \
         replaced by enclosing capsules (a conservative check)</summary><table><thead><tr>\
         <th>link</th><th>shape</th><th>shape volume (L)</th><th>capsule volume (L)</th>\
         <th>capsule / shape</th></tr></thead><tbody>",
        list.len()
    );
    for a in list {
        let _ = write!(
            out,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&a.link),
            escape(&a.shape),
            litres(a.shape_volume),
            litres(a.capsule_volume),
            ratio(a.shape_volume, a.capsule_volume)
        );
    }
    out.push_str("</tbody></table></details>");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::robot::urdf::{ModelApproximation, TransformSpec};

    fn identity() -> TransformSpec {
        TransformSpec {
            xyz: [0.0; 3],
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        }
    }

    fn model(approximations: Vec<ModelApproximation>) -> UrdfModel {
        UrdfModel {
            root: identity(),
            joints: Vec::new(),
            bodies: Vec::new(),
            tool: identity(),
            disabled: Vec::new(),
            approximations,
        }
    }

    #[test]
    fn lists_every_approximated_shape_escaped_with_its_volumes() {
        let m = model(vec![
            ModelApproximation {
                link: "fore<arm>".into(),
                shape: "collision[0] mesh".into(),
                shape_volume: 0.002,
                capsule_volume: 0.005,
            },
            ModelApproximation {
                link: "finger".into(),
                shape: "collision[1] box".into(),
                shape_volume: 1e-6,
                capsule_volume: 3e-6,
            },
        ]);
        let mut out = String::new();
        approximations(&mut out, &m);
        assert!(out.contains("2 collision shape(s)"), "{out}");
        assert!(out.contains("<code>fore&lt;arm&gt;</code>"), "{out}");
        assert!(
            out.contains("<td>2.00</td><td>5.00</td><td>2.5×</td>"),
            "{out}"
        );
        assert!(
            out.contains("<td>1.00e-3</td><td>3.00e-3</td><td>3.0×</td>"),
            "{out}"
        );
        // Control: a model with nothing approximated writes nothing.
        let mut none = String::new();
        approximations(&mut none, &model(Vec::new()));
        assert!(none.is_empty());
    }
}
