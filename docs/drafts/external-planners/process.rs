//! One external planner process: started in a process group of its own, fed problems on
//! its standard input, its standard output read line by line (each line at most
//! [`MAX_LINE_BYTES`]) by a reader thread, the last lines of its standard error kept for
//! messages. Killing it kills its whole group, so a planner's own children go too.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read, Write};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use super::protocol::MAX_LINE_BYTES;
pub use crate::scene::Launch;

/// Lines of standard error kept for messages.
pub const STDERR_LINES: usize = 5;

/// Longest standard-error line kept, in bytes (longer ones are cut).
const STDERR_LINE_BYTES: usize = 300;

/// What reading one answer line gave.
#[derive(Debug)]
pub enum Read1 {
    /// A line (without its newline).
    Line(Vec<u8>),
    /// A line longer than [`MAX_LINE_BYTES`] (not kept).
    Oversize,
    /// Standard output ended.
    Eof,
    /// Reading failed.
    Error(String),
}

/// A running planner process.
pub struct Process {
    child: Child,
    /// Set once the child is reaped: its pid (and so its group id) may then be reused, so
    /// the group is never signalled after.
    exited: Option<ExitStatus>,
    stdin: Option<ChildStdin>,
    lines: Receiver<Read1>,
    stderr: Arc<Mutex<VecDeque<String>>>,
}

fn read_lines(out: impl Read, tx: std::sync::mpsc::SyncSender<Read1>) {
    let mut reader = BufReader::with_capacity(1 << 16, out);
    loop {
        let mut line = Vec::new();
        let cap = MAX_LINE_BYTES as u64 + 1;
        let got = (&mut reader).take(cap).read_until(b'\n', &mut line);
        let msg = match got {
            Err(e) => Read1::Error(e.to_string()),
            Ok(0) => Read1::Eof,
            Ok(_) if line.last() == Some(&b'\n') => {
                line.pop();
                if line.last() == Some(&b'\r') {
                    line.pop();
                }
                Read1::Line(line)
            }
            // No newline: the line is over the cap, or the output ended mid-line.
            Ok(n) if n as u64 >= cap => {
                drop(line);
                // Skip the rest of the line, in bounded chunks.
                let mut rest = Vec::new();
                loop {
                    rest.clear();
                    match (&mut reader).take(1 << 20).read_until(b'\n', &mut rest) {
                        Ok(0) | Err(_) => break,
                        Ok(_) if rest.last() == Some(&b'\n') => break,
                        Ok(_) => {}
                    }
                }
                Read1::Oversize
            }
            Ok(_) => Read1::Line(line),
        };
        let end = matches!(msg, Read1::Eof | Read1::Error(_));
        if tx.send(msg).is_err() || end {
            return;
        }
    }
}

fn keep_stderr(err: impl Read, tail: Arc<Mutex<VecDeque<String>>>) {
    let mut reader = BufReader::with_capacity(1 << 14, err);
    let mut line = Vec::new();
    loop {
        line.clear();
        match (&mut reader).take(1 << 16).read_until(b'\n', &mut line) {
            Ok(0) | Err(_) => return,
            Ok(_) => {}
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end();
        if text.is_empty() {
            continue;
        }
        let mut cut: String = text.chars().take(STDERR_LINE_BYTES).collect();
        if cut.len() < text.len() {
            cut.push('…');
        }
        let mut t = tail.lock().unwrap_or_else(|e| e.into_inner());
        if t.len() == STDERR_LINES {
            t.pop_front();
        }
        t.push_back(cut);
    }
}

impl Process {
    /// Starts the planner.
    pub fn start(launch: &Launch) -> std::io::Result<Process> {
        let mut child = Command::new(launch.program())
            .args(&launch.command[1..])
            .current_dir(&launch.dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .process_group(0)
            .spawn()?;
        let (stdin, stdout, stderr) = (child.stdin.take(), child.stdout.take(), child.stderr.take());
        let (tx, lines) = sync_channel(1);
        let tail = Arc::new(Mutex::new(VecDeque::new()));
        // The reader threads end when the pipes close (they are not joined: a grandchild
        // that escaped the group could hold a pipe open).
        if let Some(out) = stdout {
            std::thread::spawn(move || read_lines(out, tx));
        }
        if let Some(err) = stderr {
            let t = Arc::clone(&tail);
            std::thread::spawn(move || keep_stderr(err, t));
        }
        Ok(Process {
            child,
            exited: None,
            stdin,
            lines,
            stderr: tail,
        })
    }

    /// Writes one problem line; `false` when the planner no longer reads.
    pub fn send(&mut self, line: &str) -> bool {
        match &mut self.stdin {
            Some(s) => s.write_all(line.as_bytes()).and_then(|()| s.flush()).is_ok(),
            None => false,
        }
    }

    /// The next line of standard output, waiting until `deadline`; `None` at the deadline.
    pub fn read(&mut self, deadline: Instant) -> Option<Read1> {
        let wait = deadline.saturating_duration_since(Instant::now());
        match self.lines.recv_timeout(wait) {
            Ok(r) => Some(r),
            Err(RecvTimeoutError::Timeout) => None,
            Err(RecvTimeoutError::Disconnected) => Some(Read1::Eof),
        }
    }

    /// The last lines of standard error, joined with ` | ` (empty when there were none).
    pub fn stderr_tail(&self) -> String {
        let t = self.stderr.lock().unwrap_or_else(|e| e.into_inner());
        t.iter().cloned().collect::<Vec<_>>().join(" | ")
    }

    /// Waits up to `grace` for the process to exit by itself; its status, if it did.
    pub fn wait_exit(&mut self, grace: Duration) -> Option<ExitStatus> {
        let end = Instant::now() + grace;
        loop {
            if self.exited.is_some() {
                return self.exited;
            }
            if let Ok(Some(s)) = self.child.try_wait() {
                self.exited = Some(s);
                return Some(s);
            }
            if Instant::now() >= end {
                return None;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// Kills the process group (the planner and whatever it started) and reaps the
    /// planner.
    pub fn kill(&mut self) {
        self.stdin = None;
        if self.exited.is_some() {
            return;
        }
        if let Ok(pid) = i32::try_from(self.child.id()) {
            // SAFETY: kill(2) with a negative pid signals the process group `pid`, which
            // `process_group(0)` made the child's own; the child is not reaped yet, so the
            // id is still its group's. It touches no memory.
            unsafe {
                libc::kill(-pid, libc::SIGKILL);
            }
        }
        let _ = self.child.kill();
        self.exited = self.child.wait().ok();
    }

    /// Closes standard input (the planner should then exit), waits up to `grace`, and
    /// kills the group if it is still there.
    pub fn close(mut self, grace: Duration) {
        self.stdin = None;
        if self.wait_exit(grace).is_none() {
            self.kill();
        }
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        self.kill();
    }
}

/// A process's end as words: `exited with status 3`, `was killed by signal 11`.
pub fn describe_exit(status: Option<ExitStatus>) -> String {
    match status {
        None => "is still running".into(),
        Some(s) => match (s.code(), s.signal()) {
            (Some(c), _) => format!("exited with status {c}"),
            (None, Some(sig)) => format!("was killed by signal {sig}"),
            _ => "exited".into(),
        },
    }
}
