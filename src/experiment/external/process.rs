//! One external planner process: started in a process group of its own, fed problems on
//! its standard input by a writer thread (so that a planner that stops reading cannot block
//! planfig), its standard output read line by line (each line at most [`MAX_LINE_BYTES`])
//! by a reader thread, the last lines of its standard error kept for messages. Killing it
//! kills its whole group, so a planner's own children go too.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read, Write};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, SyncSender, channel, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use super::protocol::MAX_LINE_BYTES;
use crate::scene::Launch;

/// Lines of standard error kept for messages.
pub const STDERR_LINES: usize = 5;

/// Longest standard-error line kept, in characters (longer ones are cut).
const STDERR_LINE_CHARS: usize = 300;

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
    /// Problem lines for the writer thread (with whether to report when the planner has
    /// read the line); dropping it closes the planner's standard input once the lines sent
    /// are written.
    stdin: Option<Sender<(String, bool)>>,
    /// When the planner took a line marked so off its standard input.
    taken: Receiver<Instant>,
    /// No problem was sent yet.
    fresh: bool,
    lines: Receiver<Read1>,
    /// Set by the reader when bytes followed a line it read since the last problem.
    more: Arc<AtomicBool>,
    stderr: Arc<Mutex<VecDeque<String>>>,
}

/// Reads standard output line by line into `tx`. Before it hands a line over, it sets `more`
/// when the planner had already written bytes after it (read with it into the buffer);
/// [`Process::send`] clears it.
fn read_lines(out: impl Read, tx: SyncSender<Read1>, more: Arc<AtomicBool>) {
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
        if !reader.buffer().is_empty() {
            more.store(true, Ordering::SeqCst);
        }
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
        let text: String = text
            .trim_end()
            .chars()
            .map(|c| if c.is_control() { ' ' } else { c })
            .collect();
        if text.trim().is_empty() {
            continue;
        }
        let mut cut: String = text.chars().take(STDERR_LINE_CHARS).collect();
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
        let (stdin, stdout, stderr) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take());
        let (tx, lines) = sync_channel(1);
        let more = Arc::new(AtomicBool::new(false));
        let tail = Arc::new(Mutex::new(VecDeque::new()));
        // The threads end when the pipes close (they are not joined: a grandchild that
        // escaped the group could hold a pipe open).
        if let Some(out) = stdout {
            let m = Arc::clone(&more);
            std::thread::spawn(move || read_lines(out, tx, m));
        }
        if let Some(err) = stderr {
            let t = Arc::clone(&tail);
            std::thread::spawn(move || keep_stderr(err, t));
        }
        let (to_writer, from_planfig) = channel::<(String, bool)>();
        let (took, taken) = channel();
        if let Some(mut input) = stdin {
            std::thread::spawn(move || {
                for (line, report) in from_planfig {
                    let before = Instant::now();
                    if input
                        .write_all(line.as_bytes())
                        .and_then(|()| input.flush())
                        .is_err()
                    {
                        return;
                    }
                    if report {
                        let _ = took.send(drained(&input, before));
                    }
                }
            });
        }
        Ok(Process {
            child,
            exited: None,
            stdin: Some(to_writer),
            taken,
            fresh: true,
            lines,
            more,
            stderr: tail,
        })
    }

    /// Hands one problem line to the writer; `false` when the planner no longer reads.
    /// Returns at once; the time the problem is taken from is [`Process::started`].
    pub fn send(&mut self, line: String) -> bool {
        let report = std::mem::take(&mut self.fresh);
        self.more.store(false, Ordering::SeqCst);
        match &self.stdin {
            Some(s) => s.send((line, report)).is_ok(),
            None => false,
        }
    }

    /// When the planner could start on the line just sent at `sent`: then, for a process
    /// already running; for a new one, when it has read the line off its standard input
    /// (so that its start-up is not counted), waiting until `deadline`. `None` when it
    /// did not read it by then (it may still be starting); a process that exits meanwhile
    /// gives the time it was seen gone (its answer then says what happened: timed from
    /// there, so that a slow start-up cannot turn its exit into a timeout).
    pub fn started(&mut self, sent: Instant, first: bool, deadline: Instant) -> Option<Instant> {
        if !first {
            return Some(sent);
        }
        loop {
            match self.taken.recv_timeout(Duration::from_millis(2)) {
                Ok(t) => return Some(t),
                Err(RecvTimeoutError::Disconnected) => return Some(Instant::now()),
                Err(RecvTimeoutError::Timeout) => {}
            }
            if self.wait_exit(Duration::ZERO).is_some() {
                return Some(Instant::now());
            }
            if Instant::now() >= deadline {
                return None;
            }
        }
    }

    /// Whether the planner wrote more than its answers, between problems (it is then out
    /// of step with planfig: its next line would be taken as the next problem's answer).
    /// Output written with an answer, or read since, is seen; output still on its way when
    /// this is asked is not.
    pub fn wrote_unasked(&self) -> bool {
        self.more.load(Ordering::SeqCst)
            || matches!(self.lines.try_recv(), Ok(Read1::Line(_) | Read1::Oversize))
    }

    /// Whether no problem was sent to the process yet.
    pub fn is_fresh(&self) -> bool {
        self.fresh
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

    /// Closes standard input (the planner should then exit).
    pub fn close_input(&mut self) {
        self.stdin = None;
    }

    /// Closes standard input, waits up to `grace` for the planner to exit, and kills the
    /// group if it is still there.
    pub fn close(mut self, grace: Duration) {
        self.close_input();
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

/// When the planner took what was written to its pipe (at `before`, just before the write):
/// the last moment the pipe was seen still holding bytes, polled with `FIONREAD` (so never
/// later than the read); `before` when it was empty at once, or where that cannot be asked.
fn drained(input: &std::process::ChildStdin, before: Instant) -> Instant {
    use std::os::fd::AsRawFd;
    let fd = input.as_raw_fd();
    // Past the start-up limit nobody waits for the answer any more.
    let give_up = Instant::now() + 2 * super::START_LIMIT;
    let mut last = before;
    loop {
        let now = Instant::now();
        let mut queued: libc::c_int = 0;
        // SAFETY: FIONREAD writes one int, the bytes waiting in the pipe, into `queued`;
        // `fd` is the open write end of the planner's standard input, owned by `input`,
        // which outlives the call.
        let r = unsafe { libc::ioctl(fd, libc::FIONREAD, &mut queued) };
        if r != 0 || queued == 0 || now >= give_up {
            return last;
        }
        // A pipe whose reader is gone (the planner exited) reports an error: stop.
        let mut p = libc::pollfd {
            fd,
            events: libc::POLLOUT,
            revents: 0,
        };
        // SAFETY: poll(2) reads and writes the one `pollfd` given, for the open `fd`, and
        // returns at once (timeout 0).
        let polled = unsafe { libc::poll(&mut p, 1, 0) };
        if polled < 0 || p.revents & (libc::POLLERR | libc::POLLHUP) != 0 {
            return last;
        }
        last = now;
        std::thread::sleep(Duration::from_micros(100));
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
