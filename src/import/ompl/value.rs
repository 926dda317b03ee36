//! Property types and values of OMPL logs and databases.

use std::fmt;

/// The type of a property, the last word of its declaration (`time REAL`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PropertyType {
    /// `BOOLEAN`: `0` or `1` (also `true`, `false`).
    Boolean,
    /// `INTEGER`: a whole number.
    Integer,
    /// `REAL`: a number.
    Real,
    /// `ENUM`: the index of a value of an enumeration (the planner `status`).
    Enum,
    /// `TEXT` (also `STRING`, `VARCHAR…`): free text (experiment properties).
    Text,
}

impl PropertyType {
    /// The type named by `word`, or `None` for a type OMPL's tools do not write.
    pub fn parse(word: &str) -> Option<PropertyType> {
        let upper = word.to_ascii_uppercase();
        Some(match upper.as_str() {
            "BOOLEAN" | "BOOL" => PropertyType::Boolean,
            "INTEGER" | "INT" => PropertyType::Integer,
            "REAL" | "DOUBLE" | "FLOAT" => PropertyType::Real,
            "ENUM" => PropertyType::Enum,
            "TEXT" | "STRING" => PropertyType::Text,
            _ if upper.starts_with("VARCHAR") => PropertyType::Text,
            _ => return None,
        })
    }

    /// Its name in a log.
    pub fn name(self) -> &'static str {
        match self {
            PropertyType::Boolean => "BOOLEAN",
            PropertyType::Integer => "INTEGER",
            PropertyType::Real => "REAL",
            PropertyType::Enum => "ENUM",
            PropertyType::Text => "TEXT",
        }
    }

    /// Parses one value as written in a log: empty, `nan`, `inf` and `-inf` are missing
    /// (`None`, the script's `NULL`); anything else must fit the type.
    pub fn value(self, text: &str) -> Result<Option<Value>, String> {
        let t = text.trim();
        if t.is_empty() {
            return Ok(None);
        }
        if self == PropertyType::Text {
            return Ok(Some(Value::Text(t.to_string())));
        }
        let lower = t.to_ascii_lowercase();
        if [
            "nan",
            "-nan",
            "inf",
            "-inf",
            "+inf",
            "infinity",
            "-infinity",
        ]
        .contains(&lower.as_str())
        {
            return Ok(None);
        }
        let bad = |what: &str| format!("{t:?} is not {what}");
        match self {
            PropertyType::Boolean => match lower.as_str() {
                "0" | "false" => Ok(Some(Value::Bool(false))),
                "1" | "true" => Ok(Some(Value::Bool(true))),
                _ => Err(bad("a boolean (0 or 1)")),
            },
            PropertyType::Integer | PropertyType::Enum => t
                .parse::<i64>()
                .map(|v| Some(Value::Int(v)))
                .map_err(|_| bad("an integer")),
            PropertyType::Real => match t.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(Value::Real(v))),
                Ok(_) => Ok(None),
                Err(_) => Err(bad("a number")),
            },
            PropertyType::Text => unreachable!("handled above"),
        }
    }
}

/// A declared property: its name in database form (words joined by `_`) and its type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Property {
    /// `simplified_solution_length`, `time`, `best_cost`, …
    pub name: String,
    /// Its type.
    pub ty: PropertyType,
}

impl Property {
    /// A property declaration as a log writes it, `words… TYPE`: the name is the words
    /// joined by `_`, as `ompl_benchmark_statistics.py` names its columns.
    pub fn parse(line: &str) -> Result<Property, String> {
        let words: Vec<&str> = line.split_whitespace().collect();
        let Some((ty, name)) = words.split_last() else {
            return Err("an empty line where a property (NAME TYPE) was expected".into());
        };
        if name.is_empty() {
            return Err(format!(
                "{line:?} is not a property: NAME TYPE (like \"time REAL\")"
            ));
        }
        let ty = PropertyType::parse(ty).ok_or_else(|| {
            format!(
                "property {:?} has the unknown type {ty:?} (known: BOOLEAN, INTEGER, REAL, \
                 ENUM, TEXT)",
                name.join(" ")
            )
        })?;
        Ok(Property {
            name: name.join("_"),
            ty,
        })
    }
}

/// A property's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A boolean.
    Bool(bool),
    /// An integer or an enumeration's index.
    Int(i64),
    /// A finite number.
    Real(f64),
    /// Text.
    Text(String),
}

impl Value {
    /// The value as a number (booleans as 0 and 1), when it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Bool(b) => Some(f64::from(u8::from(*b))),
            Value::Int(i) => Some(*i as f64),
            Value::Real(x) => Some(*x),
            Value::Text(_) => None,
        }
    }

    /// The value as a boolean: a boolean, or an integer 0 or 1.
    pub fn as_bool(&self) -> Option<bool> {
        match self {
            Value::Bool(b) => Some(*b),
            Value::Int(0) => Some(false),
            Value::Int(1) => Some(true),
            _ => None,
        }
    }

    /// The value as a whole number, when it is one.
    pub fn as_i64(&self) -> Option<i64> {
        match self {
            Value::Bool(b) => Some(i64::from(*b)),
            Value::Int(i) => Some(*i),
            Value::Real(x) if x.fract() == 0.0 && x.abs() < 9.0e15 => Some(*x as i64),
            _ => None,
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{}", u8::from(*b)),
            Value::Int(i) => write!(f, "{i}"),
            Value::Real(x) => write!(f, "{x}"),
            Value::Text(t) => f.write_str(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_fit_their_types() {
        use PropertyType::*;
        assert_eq!(Real.value("0.25"), Ok(Some(Value::Real(0.25))));
        assert_eq!(Real.value(" 1e-3 "), Ok(Some(Value::Real(0.001))));
        for missing in ["", "nan", "inf", "-inf", " "] {
            assert_eq!(Real.value(missing), Ok(None), "{missing:?}");
        }
        assert_eq!(Integer.value("12"), Ok(Some(Value::Int(12))));
        assert_eq!(Boolean.value("1"), Ok(Some(Value::Bool(true))));
        assert_eq!(Enum.value("6"), Ok(Some(Value::Int(6))));
        assert!(
            Real.value("fast")
                .unwrap_err()
                .contains("\"fast\" is not a number")
        );
        assert!(Integer.value("1.5").unwrap_err().contains("not an integer"));
        assert!(Boolean.value("2").unwrap_err().contains("not a boolean"));
        assert_eq!(Text.value("a b"), Ok(Some(Value::Text("a b".into()))));
    }

    #[test]
    fn properties_take_their_type_from_the_last_word() {
        let p = Property::parse("simplified solution length REAL").unwrap();
        assert_eq!(p.name, "simplified_solution_length");
        assert_eq!(p.ty, PropertyType::Real);
        let e = Property::parse("time SECONDS").unwrap_err();
        assert!(e.contains("unknown type \"SECONDS\""), "{e}");
        assert!(Property::parse("REAL").is_err());
        assert!(Property::parse("").is_err());
    }
}
