//! `bicycle serve` as its own process: it prints its address (127.0.0.1 unless told otherwise), and
//! a flood of requests (hundreds at once, twice, in a bounded loop on the loopback address) leaves
//! it answering and its memory flat.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

/// The explorer on an ephemeral port, and its address as it printed it.
struct Server {
    child: Child,
    addr: String,
}

impl Server {
    fn start() -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_bicycle"))
            .args(["serve", "--port", "0"])
            .stdout(Stdio::piped())
            .spawn()
            .expect("the binary runs");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
        let addr = line.trim().strip_prefix("bicycle explorer: http://").and_then(|a| a.strip_suffix('/'));
        let addr = addr.unwrap_or_else(|| panic!("it prints its address: {line}")).to_string();
        assert!(addr.starts_with("127.0.0.1:"), "{addr}");
        Server { child, addr }
    }

    /// The status of a `POST /api/view` with `body`.
    fn view(&self, body: &str) -> u16 {
        crate::http::http(&self.addr, "POST", "/api/view", body).0
    }

    /// Its resident memory, kB.
    fn resident(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).unwrap();
        let line = status.lines().find_map(|l| l.strip_prefix("VmRSS:")).unwrap();
        line.trim().trim_end_matches(" kB").parse().unwrap()
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn a_flood_leaves_the_server_answering_and_its_memory_flat() {
    let server = std::sync::Arc::new(Server::start());
    assert_eq!(server.view("{}"), 200);
    let flood = |server: &std::sync::Arc<Server>| {
        let threads: Vec<_> = (0..300)
            .map(|i| {
                let server = server.clone();
                std::thread::spawn(move || {
                    let body = format!(
                        "{{\"speeds\": [0, 10, 51], \"set\": {{\"g\": {}}}}}",
                        9.0 + (i % 7) as f64 * 0.1
                    );
                    server.view(&body)
                })
            })
            .collect();
        threads.into_iter().map(|t| t.join().unwrap()).collect::<Vec<u16>>()
    };
    let mut after = Vec::new();
    for _ in 0..3 {
        let statuses = flood(&server);
        // Each gets its view, or 503 if it waited its turn too long; none is dropped.
        assert!(statuses.iter().all(|s| *s == 200 || *s == 503), "{statuses:?}");
        assert!(statuses.iter().filter(|s| **s == 200).count() >= 100, "{statuses:?}");
        after.push(server.resident());
    }
    // Flat: the third flood leaves the memory within 10% of where the second did.
    assert!(after[2] * 10 < after[1] * 11, "resident memory after each flood: {after:?} kB");
    assert_eq!(server.view("{}"), 200);
}
