//! The live view: the recorder's channels served over the Foxglove WebSocket protocol
//! (<https://docs.foxglove.dev/docs/sdk/websocket-server>) as a second sink of the log's
//! context, so a live client sees exactly what the MCAP file gets, as it happens.
//!
//! The log's channels include `/robot_description` (`std_msgs/String` in JSON, `data` = the
//! URDF text), which Foxglove's 3D panel loads as the robot model. The server also
//! accepts client publishing of `geometry_msgs/Twist` in JSON on [`TELEOP_TOPIC`] (Foxglove's
//! Teleop panel) for [`crate::runtime::teleop`]. Messages logged once (`/terrain`, the
//! robot description) are sent again to each client that subscribes later. The server's
//! time (the `Time` capability) is the run time of the latest tick.

#[cfg(feature = "live")]
mod server;

#[cfg(feature = "live")]
pub(crate) use server::LiveServer;

use std::net::SocketAddr;

/// Where the live server listens unless told otherwise: loopback only.
pub const DEFAULT_LIVE_ADDR: &str = "127.0.0.1:8765";

/// The topic teleop clients publish `geometry_msgs/Twist` (JSON) on: the Teleop panel's default.
pub const TELEOP_TOPIC: &str = "/cmd_vel";

pub use super::description::ROBOT_DESCRIPTION_TOPIC;

/// A `--live-addr` value as a socket address: `IP:PORT` (port 0 picks a free one).
///
/// # Errors
/// A value that is not an IP address and port, naming it.
pub fn parse_live_addr(text: &str) -> Result<SocketAddr, String> {
    text.parse().map_err(|e| {
        format!(
            "--live-addr `{text}` is invalid: expected IP:PORT such as {DEFAULT_LIVE_ADDR} \
             (an IP address, not a host name) ({e})"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn live_addresses_are_ip_and_port_and_loopback_by_default() {
        let default = parse_live_addr(DEFAULT_LIVE_ADDR).unwrap();
        assert!(default.ip().is_loopback());
        assert_eq!(default.port(), 8765);
        assert_eq!(
            parse_live_addr("0.0.0.0:9000").unwrap().to_string(),
            "0.0.0.0:9000"
        );
        for bad in ["localhost:8765", "127.0.0.1", "127.0.0.1:99999", ""] {
            let e = parse_live_addr(bad).unwrap_err();
            assert!(e.contains("--live-addr") && e.contains(bad), "{e}");
        }
    }
}
