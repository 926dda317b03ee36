//! Scene names: the pattern, the length, and the output file names derived from them.

use std::path::Path;

use super::limits::{MAX_FILE_NAME_BYTES, MAX_NAME_CHARS, longest_file_name};
use super::validate::Ctx;
use super::{SceneError, valid_name};
use crate::planner::PlannerId;

pub(super) fn validate_name(cx: &Ctx, name: &str) -> Result<(), SceneError> {
    let n = name.chars().count();
    if n > MAX_NAME_CHARS {
        return Err(cx.err(
            "name",
            format!(
                "is {n} characters long; at most {MAX_NAME_CHARS} are allowed (it is part of \
                 every output file name)"
            ),
        ));
    }
    if !valid_name(name) {
        return Err(cx.err(
            "name",
            format!("{name:?} must match [a-z0-9][a-z0-9-]* (lowercase letters, digits, '-')"),
        ));
    }
    Ok(())
}

/// Checks that every output file name derived from the scene name `name` (a variant's name
/// included) fits in [`MAX_FILE_NAME_BYTES`], counting every registered planner and every
/// one `planners` names: what `check` passes, `figures` can write.
pub(super) fn check_file_names(
    path: &Path,
    name: &str,
    planners: &[String],
) -> Result<(), SceneError> {
    let stem = super::sweep::file_stem(name);
    let builtins = PlannerId::builtins();
    let names = builtins
        .iter()
        .map(|p| p.name())
        .chain(planners.iter().map(String::as_str));
    let longest = longest_file_name(&stem, names);
    if longest.len() <= MAX_FILE_NAME_BYTES {
        return Ok(());
    }
    Err(SceneError::Invalid {
        path: path.to_path_buf(),
        item: "name".into(),
        problem: format!(
            "{name:?} is {} characters long, so its longest output file name, {longest:?}, \
             would be {} bytes: file systems allow {MAX_FILE_NAME_BYTES}; shorten the name{}",
            name.len(),
            longest.len(),
            if name.contains('@') {
                " or the swept values"
            } else {
                ""
            }
        ),
    })
}
