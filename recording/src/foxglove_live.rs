//! A live Foxglove WebSocket server (the `foxglove` crate's, subprotocol `foxglove.sdk.v1`:
//! `foxglove.websocket.v1` under its new name) carrying
//! the MCAP recording's topics, schemas and JSON messages as the run makes them; Foxglove's app
//! connects to `ws://ADDR:PORT` and plays the run as it happens, its clock on simulated time.
//!
//! The server never holds the simulation back: each client has its own queue of
//! [`CLIENT_BACKLOG`] messages, and a client slower than the run loses the oldest of them (the
//! SDK's policy, which it logs but does not count). A client that subscribes to `/terrain`
//! after the run started is sent the whole ground again ([`FoxgloveLive::terrain_wanted`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use foxglove::websocket::{Capability, ChannelView, Client, ServerListener};
use foxglove::{Context, PartialMetadata, RawChannel, Schema, WebSocketServerHandle};

/// Messages queued per client before its oldest are dropped.
pub const CLIENT_BACKLOG: usize = 4096;
/// The topic of the ground tiles.
const TERRAIN_TOPIC: &str = "/terrain";

/// Sets a flag when a client subscribes to the terrain topic.
struct TerrainWanted(Arc<AtomicBool>);

impl ServerListener for TerrainWanted {
    fn on_subscribe(&self, _client: Client, channel: ChannelView) {
        if channel.topic() == TERRAIN_TOPIC {
            self.0.store(true, Ordering::Relaxed);
        }
    }
}

/// A server's channels, then the running server.
pub struct FoxgloveLive {
    context: Arc<Context>,
    server: Option<WebSocketServerHandle>,
    channels: Vec<Arc<RawChannel>>,
    terrain_wanted: Arc<AtomicBool>,
    host: String,
    port: u16,
    /// `ws://host:port` (as bound once serving).
    address: String,
}

impl FoxgloveLive {
    /// A server for `address` (`HOST:PORT`; port 0 picks a free one), whose channels are
    /// declared next and which listens from [`Self::serve`] on (so that a client sees every
    /// channel at once).
    pub fn new(address: &str) -> Result<Self, String> {
        let (host, port) = address
            .rsplit_once(':')
            .ok_or_else(|| format!("--foxglove {address}: give HOST:PORT (e.g. 127.0.0.1:8765)"))?;
        let port: u16 = port.parse().map_err(|_| {
            format!("--foxglove {address}: the port must be a number from 0 to 65535")
        })?;
        Ok(Self {
            context: Context::new(),
            server: None,
            channels: Vec::new(),
            terrain_wanted: Arc::new(AtomicBool::new(false)),
            host: host.to_string(),
            port,
            address: format!("ws://{address}"),
        })
    }

    /// Starts listening.
    pub fn serve(&mut self) -> Result<(), String> {
        let server = self
            .context
            .websocket_server()
            .name("uatv")
            .bind(self.host.clone(), self.port)
            .capabilities([Capability::Time])
            .message_backlog_size(CLIENT_BACKLOG)
            .listener(Arc::new(TerrainWanted(self.terrain_wanted.clone())))
            .start_blocking()
            .map_err(|e| format!("--foxglove {}:{}: {e}", self.host, self.port))?;
        self.address = format!("ws://{}:{}", self.host, server.port());
        self.server = Some(server);
        Ok(())
    }

    /// The server's address, `ws://host:port`.
    pub fn address(&self) -> &str {
        &self.address
    }

    /// Advertises a JSON channel on `topic` with the JSON Schema `schema` named `name`; its
    /// index (the order of the calls) is the id [`Self::log`] takes.
    pub fn channel(&mut self, name: &str, schema: &[u8], topic: &str) -> Result<(), String> {
        let channel = self
            .context
            .channel_builder(topic)
            .message_encoding("json")
            .schema(Schema::new(name, "jsonschema", schema.to_vec()))
            .build_raw()
            .map_err(|e| format!("Foxglove channel {topic}: {e}"))?;
        self.channels.push(channel);
        Ok(())
    }

    /// Sends the JSON `message` on channel `index` to the clients subscribed, stamped `log_ns`.
    pub fn log(&self, index: usize, log_ns: u64, message: &[u8]) {
        self.channels[index].log_with_meta(
            message,
            PartialMetadata {
                log_time: Some(log_ns),
            },
        );
    }

    /// Moves the clients' clock to `ns` of simulated time.
    pub fn broadcast_time(&self, ns: u64) {
        if let Some(s) = &self.server {
            s.broadcast_time(ns);
        }
    }

    /// The flag a client's subscription to `/terrain` sets, for the recorder to re-send the
    /// ground and clear.
    pub fn terrain_wanted(&self) -> Arc<AtomicBool> {
        self.terrain_wanted.clone()
    }

    /// Closes every client's connection and stops the server.
    pub fn stop(&mut self) {
        if let Some(server) = self.server.take() {
            server.stop().wait_blocking();
        }
    }
}

impl Drop for FoxgloveLive {
    fn drop(&mut self) {
        self.stop();
    }
}
