//! A tiny Chrome DevTools Protocol client (std only): starts headless Chromium with
//! `--remote-debugging-port=0`, reads the browser's WebSocket address from its stderr,
//! attaches to its page and sends commands over a minimal RFC 6455 client (text frames,
//! masked as a client must). Enough to navigate, evaluate JavaScript and take screenshots
//! at real wall-clock times (headless `--screenshot` only takes one, at load or after a
//! virtual-time budget that does not advance image animations reliably).

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Command, Stdio};

/// Headless Chromium, isolated: no sandbox (CI runs as root), no GPU, no first-run pages, no
/// network (every host name fails to resolve) and no background services.
pub const ISOLATED: [&str; 8] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--host-resolver-rules=MAP * ~NOTFOUND",
];
use std::sync::mpsc;
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// How long Chromium may take to start, and to answer one command, on a loaded machine.
const PATIENCE: Duration = Duration::from_secs(90);

/// A running headless Chromium and a WebSocket session attached to its one page.
pub struct Browser {
    child: Child,
    ws: TcpStream,
    next_id: u64,
    session: String,
}

impl Drop for Browser {
    /// Asks Chromium to close (so that its helper processes exit with it), then kills it
    /// if it has not within 10 s.
    fn drop(&mut self) {
        self.next_id += 1;
        let close = json!({ "id": self.next_id, "method": "Browser.close" });
        let _ = self.send(&close.to_string());
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(10) {
            if matches!(self.child.try_wait(), Ok(Some(_))) {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        self.child.kill().ok();
        self.child.wait().ok();
    }
}

impl Browser {
    /// Starts Chromium (isolated: fresh profile, no network) on `about:blank` with a
    /// `window` ("W,H") viewport and attaches to its page.
    pub fn start(bin: &Path, profile: &Path, window: &str) -> Browser {
        let mut child = Command::new(bin)
            .args(ISOLATED)
            .arg("--remote-debugging-port=0")
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg(format!("--window-size={window}"))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("chromium starts");
        // Chromium prints "DevTools listening on ws://127.0.0.1:PORT/devtools/browser/ID";
        // the thread keeps draining stderr afterwards so that Chromium never blocks on it.
        let stderr = child.stderr.take().expect("piped stderr");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines() {
                let Ok(line) = line else { break };
                if let Some(at) = line.find("ws://") {
                    tx.send(line[at..].trim().to_string()).ok();
                }
            }
        });
        let url = match rx.recv_timeout(PATIENCE) {
            Ok(url) => url,
            Err(_) => {
                child.kill().ok();
                panic!("chromium printed no DevTools address within {PATIENCE:?}");
            }
        };
        let rest = url.strip_prefix("ws://").expect("ws URL");
        let (host, path) = rest.split_at(rest.find('/').expect("ws path"));
        let ws = TcpStream::connect(host).expect("connect to DevTools");
        ws.set_read_timeout(Some(PATIENCE)).unwrap();
        let mut browser = Browser {
            child,
            ws,
            next_id: 0,
            session: String::new(),
        };
        browser.handshake(host, path);
        let targets = browser.call("Target.getTargets", json!({}));
        let page = targets["targetInfos"]
            .as_array()
            .expect("target list")
            .iter()
            .find(|t| t["type"] == "page")
            .expect("a page target")["targetId"]
            .clone();
        let attached = browser.call(
            "Target.attachToTarget",
            json!({ "targetId": page, "flatten": true }),
        );
        browser.session = attached["sessionId"].as_str().expect("session").into();
        browser
    }

    fn handshake(&mut self, host: &str, path: &str) {
        write!(
            self.ws,
            "GET {path} HTTP/1.1\r\nHost: {host}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
             Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n"
        )
        .unwrap();
        let mut head = Vec::new();
        let mut byte = [0u8];
        while !head.ends_with(b"\r\n\r\n") {
            self.ws.read_exact(&mut byte).expect("handshake reply");
            head.push(byte[0]);
        }
        let head = String::from_utf8_lossy(&head);
        assert!(
            head.starts_with("HTTP/1.1 101"),
            "handshake refused: {head}"
        );
    }

    fn send(&mut self, text: &str) -> std::io::Result<()> {
        let data = text.as_bytes();
        // FIN + text opcode; the payload length with the mask bit; a zero mask (a client
        // must mask; XOR with zero leaves the payload as it is).
        let mut frame = vec![0x81];
        match data.len() {
            n if n < 126 => frame.push(0x80 | n as u8),
            n if n < 65536 => {
                frame.push(0x80 | 126);
                frame.extend_from_slice(&(n as u16).to_be_bytes());
            }
            n => {
                frame.push(0x80 | 127);
                frame.extend_from_slice(&(n as u64).to_be_bytes());
            }
        }
        frame.extend_from_slice(&[0; 4]);
        frame.extend_from_slice(data);
        self.ws.write_all(&frame)
    }

    fn read_exact(&mut self, n: usize) -> Vec<u8> {
        let mut buf = vec![0; n];
        self.ws.read_exact(&mut buf).expect("read from DevTools");
        buf
    }

    /// One whole message (continuation frames joined; control frames skipped).
    fn receive(&mut self) -> Value {
        let mut message = Vec::new();
        loop {
            let head = self.read_exact(2);
            let len = match head[1] & 0x7f {
                126 => u16::from_be_bytes(self.read_exact(2).try_into().unwrap()) as usize,
                127 => u64::from_be_bytes(self.read_exact(8).try_into().unwrap()) as usize,
                n => n as usize,
            };
            assert_eq!(head[1] & 0x80, 0, "a server frame is never masked");
            let payload = self.read_exact(len);
            let opcode = head[0] & 0x0f;
            assert_ne!(opcode, 0x8, "DevTools closed the connection");
            if opcode >= 0x8 {
                continue;
            }
            message.extend_from_slice(&payload);
            if head[0] & 0x80 != 0 {
                return serde_json::from_slice(&message).expect("DevTools sends JSON");
            }
        }
    }

    /// Sends one command (to the page once attached) and returns its result, skipping
    /// the events that arrive in between.
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut command = json!({ "id": id, "method": method, "params": params });
        if !self.session.is_empty() {
            command["sessionId"] = json!(self.session);
        }
        self.send(&command.to_string()).expect("send to DevTools");
        loop {
            let mut reply = self.receive();
            if reply["id"] == id {
                if let Some(error) = reply.get("error") {
                    panic!("{method} failed: {error}");
                }
                return reply["result"].take();
            }
        }
    }

    /// Evaluates a JavaScript expression (awaiting a promise) and returns its value.
    pub fn eval(&mut self, expression: &str) -> Value {
        let mut r = self.call(
            "Runtime.evaluate",
            json!({ "expression": expression, "awaitPromise": true, "returnByValue": true }),
        );
        if let Some(e) = r.get("exceptionDetails") {
            panic!("{expression} threw: {e}");
        }
        r["result"]["value"].take()
    }

    /// Opens `url` and waits until it has loaded.
    pub fn open(&mut self, url: &str) {
        self.call("Page.navigate", json!({ "url": url }));
        let start = Instant::now();
        let probe = format!(
            "document.readyState === 'complete' && location.href === {}",
            json!(url)
        );
        while self.eval(&probe) != json!(true) {
            assert!(start.elapsed() < PATIENCE, "{url} did not load");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// A screenshot of the page rectangle `clip` (CSS pixels, document coordinates).
    pub fn screenshot(&mut self, clip: [f64; 4]) -> image::RgbImage {
        let [x, y, width, height] = clip;
        let r = self.call(
            "Page.captureScreenshot",
            json!({ "format": "png",
                    "clip": { "x": x, "y": y, "width": width, "height": height, "scale": 1 } }),
        );
        use base64::Engine;
        let png = base64::engine::general_purpose::STANDARD
            .decode(r["data"].as_str().expect("screenshot data"))
            .expect("screenshot is base64");
        image::load_from_memory(&png)
            .expect("screenshot decodes")
            .to_rgb8()
    }
}
