//! A minimal Foxglove WebSocket client, as Foxglove's app speaks to the `foxglove` crate's
//! server: it reads the server's `serverInfo` and channel advertisements, subscribes to every
//! channel and receives the binary message frames. The bench drives the live server with it,
//! and the tests decode what it receives against the advertised schemas.
//!
//! Protocol: `foxglove.websocket.v1` (<https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md>)
//! under the name the `foxglove` 0.30 server negotiates, `foxglove.sdk.v1` (it refuses the old
//! name with HTTP 400): text frames are JSON with an `op`; a binary frame of opcode 1 is a
//! message: u32 subscription id, u64 log time (ns), then the payload, little-endian.

use std::collections::BTreeMap;
use std::net::TcpStream;
use std::time::{Duration, Instant};

use serde_json::{Value, json};
use tungstenite::client::IntoClientRequest;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

/// The subprotocol a Foxglove client asks for (inline schemas in the advertisements).
pub const SUBPROTOCOL: &str = "foxglove.sdk.v1";
/// Binary opcode of a message frame.
const MESSAGE_DATA: u8 = 1;

/// A channel the server advertised.
#[derive(Debug, Clone, PartialEq)]
pub struct Advertised {
    /// The server's channel id.
    pub id: u64,
    /// Topic.
    pub topic: String,
    /// Message encoding (`json`).
    pub encoding: String,
    /// Schema name (`foxglove.SceneUpdate`, `uatv.TrackState`, …).
    pub schema_name: String,
    /// Schema encoding (`jsonschema`).
    pub schema_encoding: String,
    /// The schema, parsed.
    pub schema: Value,
}

/// One message received.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    /// Its channel's topic.
    pub topic: String,
    /// Log time, ns.
    pub log_ns: u64,
    /// The payload (JSON text for our channels).
    pub payload: Vec<u8>,
}

/// A connected client.
pub struct FoxgloveClient {
    ws: WebSocket<MaybeTlsStream<TcpStream>>,
    /// Channels by id.
    channels: BTreeMap<u64, Advertised>,
    /// Subscription id → channel id.
    subscriptions: BTreeMap<u32, u64>,
    /// The server's name (from `serverInfo`).
    pub server_name: String,
}

fn field<'a>(v: &'a Value, key: &str) -> Result<&'a Value, String> {
    v.get(key).ok_or_else(|| format!("no `{key}` in {v}"))
}

fn text(v: &Value, key: &str) -> Result<String, String> {
    field(v, key)?
        .as_str()
        .map(str::to_string)
        .ok_or_else(|| format!("`{key}` is not a string in {v}"))
}

impl FoxgloveClient {
    /// Connects to `url` (`ws://host:port`), retrying for up to `wait` while the server is not
    /// up yet, and reads until the first channel advertisement.
    pub fn connect(url: &str, wait: Duration) -> Result<Self, String> {
        let deadline = Instant::now() + wait;
        let mut ws = loop {
            let mut request = url.into_client_request().map_err(|e| e.to_string())?;
            request.headers_mut().insert(
                "Sec-WebSocket-Protocol",
                SUBPROTOCOL.parse().expect("a valid header value"),
            );
            match tungstenite::connect(request) {
                Ok((ws, _)) => break ws,
                // Not listening (or not accepting) yet: try again.
                Err(tungstenite::Error::Url(_) | tungstenite::Error::Io(_))
                    if Instant::now() < deadline =>
                {
                    std::thread::sleep(Duration::from_millis(20));
                }
                Err(e) => return Err(format!("{url}: {e}")),
            }
        };
        if let MaybeTlsStream::Plain(s) = ws.get_mut() {
            s.set_read_timeout(Some(Duration::from_secs(10)))
                .map_err(|e| e.to_string())?;
        }
        let mut client = Self {
            ws,
            channels: BTreeMap::new(),
            subscriptions: BTreeMap::new(),
            server_name: String::new(),
        };
        while client.channels.is_empty() {
            match client.ws.read().map_err(|e| format!("{url}: {e}"))? {
                Message::Text(t) => client.on_text(&t)?,
                Message::Close(_) => return Err(format!("{url}: closed before advertising")),
                _ => {}
            }
        }
        Ok(client)
    }

    fn on_text(&mut self, t: &str) -> Result<(), String> {
        let v: Value = serde_json::from_str(t).map_err(|e| format!("{e}: {t}"))?;
        match field(&v, "op")?.as_str() {
            Some("serverInfo") => self.server_name = text(&v, "name")?,
            Some("advertise") => {
                for c in field(&v, "channels")?
                    .as_array()
                    .ok_or("`channels` is not a list")?
                {
                    let schema = text(c, "schema")?;
                    let a = Advertised {
                        id: field(c, "id")?.as_u64().ok_or("channel id")?,
                        topic: text(c, "topic")?,
                        encoding: text(c, "encoding")?,
                        schema_name: text(c, "schemaName")?,
                        schema_encoding: text(c, "schemaEncoding")?,
                        schema: serde_json::from_str(&schema)
                            .map_err(|e| format!("schema of {c}: {e}"))?,
                    };
                    self.channels.insert(a.id, a);
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// The channels advertised so far, by id.
    pub fn channels(&self) -> &BTreeMap<u64, Advertised> {
        &self.channels
    }

    /// Subscribes to every channel advertised.
    pub fn subscribe_all(&mut self) -> Result<(), String> {
        let subs: Vec<Value> = self
            .channels
            .keys()
            .enumerate()
            .map(|(k, id)| json!({"id": k, "channelId": id}))
            .collect();
        for (k, id) in self.channels.keys().enumerate() {
            self.subscriptions.insert(k as u32, *id);
        }
        let msg = json!({"op": "subscribe", "subscriptions": subs}).to_string();
        self.ws
            .send(Message::Text(msg.into()))
            .map_err(|e| e.to_string())
    }

    /// The next message on a subscribed channel; `None` once the server closes the connection.
    pub fn receive(&mut self) -> Result<Option<Received>, String> {
        loop {
            let frame = match self.ws.read() {
                Ok(f) => f,
                Err(tungstenite::Error::ConnectionClosed | tungstenite::Error::AlreadyClosed) => {
                    return Ok(None);
                }
                Err(tungstenite::Error::Protocol(_)) => return Ok(None),
                Err(e) => return Err(e.to_string()),
            };
            match frame {
                Message::Binary(b) if b.first() == Some(&MESSAGE_DATA) && b.len() >= 13 => {
                    let sub = u32::from_le_bytes(b[1..5].try_into().expect("4 bytes"));
                    let log_ns = u64::from_le_bytes(b[5..13].try_into().expect("8 bytes"));
                    let topic = self
                        .subscriptions
                        .get(&sub)
                        .and_then(|id| self.channels.get(id))
                        .map(|c| c.topic.clone())
                        .ok_or_else(|| format!("a message for unknown subscription {sub}"))?;
                    return Ok(Some(Received {
                        topic,
                        log_ns,
                        payload: b[13..].to_vec(),
                    }));
                }
                Message::Text(t) => self.on_text(&t)?,
                Message::Close(_) => return Ok(None),
                _ => {}
            }
        }
    }
}
