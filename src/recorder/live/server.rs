//! The live server and its listener (cargo feature `live`).

use super::{ROBOT_DESCRIPTION_TOPIC, TELEOP_TOPIC};
use crate::recorder::RecorderError;
use crate::runtime::teleop::{TeleopSender, twist_from_json};
use foxglove::messages::Grid;
use foxglove::websocket::{Capability, ChannelView, Client, ClientChannel, ServerListener};
use foxglove::{
    Channel, ChannelBuilder, Context, PartialMetadata, RawChannel, Schema, WebSocketServer,
    WebSocketServerHandle,
};
use std::net::SocketAddr;
use std::sync::{Arc, OnceLock};

const STRING_SCHEMA: &str =
    r#"{"type":"object","properties":{"data":{"type":"string"}},"required":["data"]}"#;

/// What the listener answers with: the latched messages and the teleop inbox.
struct Listener {
    terrain: Arc<Channel<Grid>>,
    grid: Arc<OnceLock<Grid>>,
    description: Arc<RawChannel>,
    urdf_json: Vec<u8>,
    teleop: Option<TeleopSender>,
}

impl ServerListener for Listener {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        let at_start = PartialMetadata { log_time: Some(0) };
        if channel.id() == self.terrain.id() {
            if let Some(grid) = self.grid.get() {
                self.terrain
                    .log_with_meta_to_sink(grid, at_start, client.sink_id());
            }
        } else if channel.id() == self.description.id() {
            self.description
                .log_with_meta_to_sink(&self.urdf_json, at_start, client.sink_id());
        }
    }

    fn on_message_data(&self, _client: Client, channel: &ClientChannel, payload: &[u8]) {
        let Some(tx) = &self.teleop else { return };
        if channel.topic != TELEOP_TOPIC {
            return;
        }
        if channel.encoding != "json" {
            tx.refuse(format!(
                "teleop: {TELEOP_TOPIC} in encoding `{}` refused: only json is accepted",
                channel.encoding
            ));
            return;
        }
        match twist_from_json(payload) {
            Ok(twist) => tx.send(twist),
            Err(e) => tx.refuse(format!("teleop: {TELEOP_TOPIC} message refused: {e}")),
        }
    }
}

/// A running live server.
pub(crate) struct LiveServer {
    handle: Option<WebSocketServerHandle>,
    addr: SocketAddr,
}

impl LiveServer {
    /// Serves `ctx`'s channels on `addr`, with the robot description `urdf`, the latched
    /// terrain grid, and client publishing into `teleop` if given.
    pub(crate) fn start(
        ctx: &Arc<Context>,
        addr: SocketAddr,
        urdf: &str,
        terrain: Arc<Channel<Grid>>,
        grid: Arc<OnceLock<Grid>>,
        teleop: Option<TeleopSender>,
    ) -> Result<LiveServer, RecorderError> {
        let err = |message: String| RecorderError::Live { addr, message };
        let description = ChannelBuilder::new(ROBOT_DESCRIPTION_TOPIC)
            .message_encoding("json")
            .schema(Schema::new(
                "std_msgs/String",
                "jsonschema",
                STRING_SCHEMA.as_bytes().to_vec(),
            ))
            .context(ctx)
            .build_raw()
            .map_err(|e| err(e.to_string()))?;
        let urdf_json = serde_json::to_vec(&serde_json::json!({ "data": urdf }))
            .map_err(|e| err(e.to_string()))?;
        let mut capabilities = vec![Capability::Time];
        if teleop.is_some() {
            capabilities.push(Capability::ClientPublish);
        }
        let listener = Listener {
            terrain,
            grid,
            description,
            urdf_json,
            teleop,
        };
        let handle = WebSocketServer::new()
            .name("hexapod")
            .bind(addr.ip().to_string(), addr.port())
            .capabilities(capabilities)
            .supported_encodings(["json"])
            .listener(Arc::new(listener))
            .context(ctx)
            .start_blocking()
            .map_err(|e| err(e.to_string()))?;
        let addr = SocketAddr::new(addr.ip(), handle.port());
        Ok(LiveServer {
            handle: Some(handle),
            addr,
        })
    }

    /// The address it listens on (the port chosen if 0 was asked for).
    pub(crate) fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Tells the clients the run time (ns).
    pub(crate) fn time(&self, t: u64) {
        if let Some(h) = &self.handle {
            h.broadcast_time(t);
        }
    }
}

impl Drop for LiveServer {
    fn drop(&mut self) {
        if let Some(h) = self.handle.take() {
            h.stop().wait_blocking();
        }
    }
}
