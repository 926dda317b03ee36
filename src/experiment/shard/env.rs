//! The shard a scheduler assigns through the environment: Slurm job arrays and Kubernetes
//! Indexed Jobs.

use super::{Shard, ShardError};

impl Shard {
    /// The shard a scheduler assigns through the environment (`var` reads a variable):
    /// Slurm job arrays, or a Kubernetes Indexed Job with `count` from `--shard-count`.
    ///
    /// A Slurm array must be contiguous (`--array=A-B`): the ID must lie in
    /// [SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_MAX], and every count given
    /// (`--shard-count`, SLURM_ARRAY_TASK_COUNT, MAX − MIN + 1) must agree; anything else is
    /// an error that shows the variables, never a silent `0/1` or a repeated shard.
    pub fn from_env(
        var: impl Fn(&str) -> Option<String>,
        count: Option<u32>,
    ) -> Result<Shard, ShardError> {
        const SLURM: [&str; 4] = [
            "SLURM_ARRAY_TASK_ID",
            "SLURM_ARRAY_TASK_MIN",
            "SLURM_ARRAY_TASK_MAX",
            "SLURM_ARRAY_TASK_COUNT",
        ];
        let num = |name: &str| -> Result<Option<u32>, ShardError> {
            let Some(v) = var(name) else { return Ok(None) };
            match whole(v.trim()) {
                Some(n) => u32::try_from(n).map(Some).map_err(|_| {
                    ShardError::BadEnvironment(format!(
                        "{name}={v:?} is out of range: at most {}",
                        u32::MAX
                    ))
                }),
                None => Err(ShardError::BadEnvironment(format!(
                    "{name}={v:?} is not a whole number"
                ))),
            }
        };
        let check = |index: u32, count: u32, from: &str| {
            if count == 0 || index >= count {
                Err(ShardError::BadEnvironment(format!(
                    "{from} gives shard {index} of {count}"
                )))
            } else {
                Ok(Shard { index, count })
            }
        };
        if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
            let mut shown: Vec<String> = SLURM
                .iter()
                .filter_map(|k| Some(format!("{k}={}", var(k)?.trim())))
                .collect();
            if let Some(n) = count {
                shown.push(format!("--shard-count {n}"));
            }
            let bad = |problem: String| {
                ShardError::BadEnvironment(format!("{problem} ({})", shown.join(", ")))
            };
            let (min, max) = (num("SLURM_ARRAY_TASK_MIN")?, num("SLURM_ARRAY_TASK_MAX")?);
            let span = match (min, max) {
                (Some(lo), Some(hi)) if lo > hi => {
                    return Err(bad(format!(
                        "SLURM_ARRAY_TASK_MIN {lo} is greater than SLURM_ARRAY_TASK_MAX {hi}"
                    )));
                }
                (Some(lo), Some(hi)) if id < lo || id > hi => {
                    return Err(bad(format!(
                        "SLURM_ARRAY_TASK_ID {id} is outside the array's range {lo} to {hi}"
                    )));
                }
                (Some(lo), Some(hi)) => Some(("SLURM_ARRAY_TASK_MIN/MAX", hi - lo + 1)),
                (Some(lo), None) if id < lo => {
                    return Err(bad(format!(
                        "SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {lo}"
                    )));
                }
                _ => None,
            };
            let counts: Vec<(&str, u32)> = [
                count.map(|n| ("--shard-count", n)),
                num("SLURM_ARRAY_TASK_COUNT")?.map(|n| ("SLURM_ARRAY_TASK_COUNT", n)),
                span,
            ]
            .into_iter()
            .flatten()
            .collect();
            let Some(&(_, n)) = counts.first() else {
                return Err(ShardError::BadEnvironment(
                    "SLURM_ARRAY_TASK_ID is set but neither SLURM_ARRAY_TASK_COUNT nor \
                     SLURM_ARRAY_TASK_MIN/MAX (nor --shard-count)"
                        .into(),
                ));
            };
            if let Some(&(other, m)) = counts.iter().find(|c| c.1 != n) {
                return Err(bad(format!(
                    "{} gives {n} shards but {other} gives {m}; planfig needs one contiguous \
                     array (--array=A-B, no step or list) of exactly the shard count",
                    counts[0].0
                )));
            }
            return check(id - min.unwrap_or(0), n, "SLURM_ARRAY_TASK_ID")
                .map_err(|e| bad(e.to_string()));
        }
        if let Some(id) = num("JOB_COMPLETION_INDEX")? {
            let n = count.ok_or_else(|| {
                ShardError::BadEnvironment(
                    "JOB_COMPLETION_INDEX is set: give the Job's completions as --shard-count N"
                        .into(),
                )
            })?;
            return check(id, n, "JOB_COMPLETION_INDEX");
        }
        Err(ShardError::NoEnvironment)
    }
}

/// A whole number written in decimal digits only (any size), or `None`.
pub(super) fn whole(s: &str) -> Option<u128> {
    if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some(s.parse::<u128>().unwrap_or(u128::MAX))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_the_environment() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| pairs.iter().find(|p| p.0 == k).map(|p| p.1.to_string())
        };
        let s = Shard::from_env(
            env(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ]),
            None,
        );
        assert_eq!(s, Ok(Shard { index: 3, count: 4 }));
        // An array 1-8: index from the minimum, count from min and max.
        let s = Shard::from_env(
            env(&[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_MAX", "8"),
            ]),
            None,
        );
        assert_eq!(s, Ok(Shard { index: 0, count: 8 }));
        let s = Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "2")]), Some(5));
        assert_eq!(s, Ok(Shard { index: 2, count: 5 }));
        assert!(matches!(
            Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "2")]), None),
            Err(ShardError::BadEnvironment(_))
        ));
        assert!(matches!(
            Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "5")]), Some(5)),
            Err(ShardError::BadEnvironment(_))
        ));
        assert_eq!(
            Shard::from_env(env(&[]), Some(3)),
            Err(ShardError::NoEnvironment)
        );
        assert!(matches!(
            Shard::from_env(env(&[("SLURM_ARRAY_TASK_ID", "x")]), None),
            Err(ShardError::BadEnvironment(_))
        ));
        // Inconsistent arrays are errors that show the variables, never 0/1 or a repeat.
        const ID: &str = "SLURM_ARRAY_TASK_ID";
        const INVERTED: &[(&str, &str)] = &[
            (ID, "3"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_MAX", "2"),
        ];
        const OUTSIDE: &[(&str, &str)] = &[
            (ID, "0"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "8"),
        ];
        const COUNTS: &[(&str, &str)] = &[(ID, "1"), ("SLURM_ARRAY_TASK_COUNT", "2")];
        for (vars, count, says) in [
            (INVERTED, None, "is greater than"),
            (OUTSIDE, None, "outside"),
            (COUNTS, Some(3), "gives 3 shards but"),
        ] {
            match Shard::from_env(env(vars), count) {
                Err(ShardError::BadEnvironment(m)) => {
                    assert!(
                        m.contains(says) && m.contains("SLURM_ARRAY_TASK_ID="),
                        "{m}"
                    )
                }
                other => panic!("{vars:?}: {other:?}"),
            }
        }
        // Agreeing counts are fine.
        let s = Shard::from_env(env(&[(ID, "2"), ("SLURM_ARRAY_TASK_COUNT", "3")]), Some(3));
        assert_eq!(s, Ok(Shard { index: 2, count: 3 }));
    }
}
