//! The robot description channel: the URDF as a `std_msgs/String` (JSON, `data` = the URDF
//! text) on [`ROBOT_DESCRIPTION_TOPIC`], which Foxglove's 3D panel loads as the robot model,
//! from a file as from the live server.

use foxglove::{ChannelBuilder, Context, FoxgloveError, PartialMetadata, RawChannel, Schema};
use std::sync::Arc;

/// The topic carrying the URDF for Foxglove's 3D panel.
pub const ROBOT_DESCRIPTION_TOPIC: &str = "/robot_description";

/// The schema name Foxglove recognises for a robot description topic.
pub const ROBOT_DESCRIPTION_SCHEMA: &str = "std_msgs/String";

/// JSON schema of `std_msgs/String`.
const STRING_SCHEMA: &str =
    r#"{"type":"object","properties":{"data":{"type":"string"}},"required":["data"]}"#;

/// The description channel on `ctx` and its one message for `urdf`.
pub(crate) struct Description {
    pub(crate) channel: Arc<RawChannel>,
    pub(crate) message: Vec<u8>,
}

impl Description {
    /// Opens the channel on `ctx` and encodes `urdf` as its message.
    pub(crate) fn new(ctx: &Arc<Context>, urdf: &str) -> Result<Description, FoxgloveError> {
        let channel = ChannelBuilder::new(ROBOT_DESCRIPTION_TOPIC)
            .message_encoding("json")
            .schema(Schema::new(
                ROBOT_DESCRIPTION_SCHEMA,
                "jsonschema",
                STRING_SCHEMA.as_bytes().to_vec(),
            ))
            .context(ctx)
            .build_raw()?;
        let message = serde_json::to_vec(&serde_json::json!({ "data": urdf }))
            .map_err(|e| FoxgloveError::EncodeError(e.to_string()))?;
        Ok(Description { channel, message })
    }

    /// Logs the description at run time 0 (to every sink, or to one).
    pub(crate) fn log(&self, sink: Option<foxglove::SinkId>) {
        let at_start = PartialMetadata { log_time: Some(0) };
        self.channel
            .log_with_meta_to_sink(&self.message, at_start, sink);
    }
}
