//! The `/log` events of an MCAP log, for tests that check what a run said.

use std::path::Path;

/// The text of every `/log` message of the log at `path`, in log order (each message's
/// protobuf bytes as lossy UTF-8, so its text can be searched).
pub fn log_messages(path: &Path) -> Vec<String> {
    let bytes = std::fs::read(path).expect("log");
    mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == "/log")
        .map(|m| String::from_utf8_lossy(&m.data).into_owned())
        .collect()
}
