use std::process::ExitCode;

fn main() -> ExitCode {
    match planfig::cli::run() {
        Ok(code) => code,
        Err(err) => {
            // Best effort: a closed standard error must not turn an error into a panic.
            planfig::cli::output::error_line(format_args!("planfig: error: {err:#}"));
            ExitCode::from(2)
        }
    }
}
