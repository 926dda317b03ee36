use std::process::ExitCode;

fn main() -> ExitCode {
    match planfig::cli::run() {
        Ok(code) => code,
        Err(err) => {
            eprintln!("planfig: error: {err:#}");
            ExitCode::from(2)
        }
    }
}
