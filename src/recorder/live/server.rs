//! The live server and its listener (cargo feature `live`).

use super::TELEOP_TOPIC;
use crate::recorder::RecorderError;
use crate::recorder::description::Description;
use crate::runtime::teleop::{TeleopSender, twist_from_json};
use foxglove::messages::Grid;
use foxglove::websocket::{Capability, ChannelView, Client, ClientChannel, ServerListener};
use foxglove::{Channel, Context, PartialMetadata, WebSocketServer, WebSocketServerHandle};
use std::net::SocketAddr;
use std::sync::{Arc, OnceLock};

/// What the listener answers with: the latched messages and the teleop inbox.
struct Listener {
    terrain: Arc<Channel<Grid>>,
    grid: Arc<OnceLock<Grid>>,
    description: Arc<Description>,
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
        } else if channel.id() == self.description.channel.id() {
            self.description.log(client.sink_id());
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
    /// Serves `ctx`'s channels on `addr`, with the latched robot description and terrain
    /// grid, and client publishing into `teleop` if given.
    pub(crate) fn start(
        ctx: &Arc<Context>,
        addr: SocketAddr,
        description: Arc<Description>,
        terrain: Arc<Channel<Grid>>,
        grid: Arc<OnceLock<Grid>>,
        teleop: Option<TeleopSender>,
    ) -> Result<LiveServer, RecorderError> {
        let err = |message: String| RecorderError::Live { addr, message };
        let mut capabilities = vec![Capability::Time];
        if teleop.is_some() {
            capabilities.push(Capability::ClientPublish);
        }
        let listener = Listener {
            terrain,
            grid,
            description,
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
