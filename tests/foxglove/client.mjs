// A Foxglove WebSocket client for the sink's tests (tests/tests/foxglove_sink.rs,
// tests/tests/foxglove_live.rs), built on the official npm client `@foxglove/ws-protocol`
// (installed by scripts/foxglove-env.sh).
//
//   node --experimental-websocket tests/foxglove/client.mjs URL PROTOCOL TOPIC[,TOPIC…] SECONDS [FILE]
//
// Connects offering subprotocol PROTOCOL only (the client's own `foxglove.websocket.v1`, or
// `foxglove.sdk.v1`), subscribes to every advertised channel and prints `{"subscribed": N}`,
// and once each TOPIC has delivered its first message prints a second JSON line: the negotiated protocol, the server's
// name, every channel as advertised, and per topic the first message's time and bytes (hex),
// plus, for tf2_msgs/msg/TFMessage, the first transform's frame ids read by the small CDR
// reader below (independent of the Rust decoder). Exits 1 (after printing what it has) if
// SECONDS pass first.
//
// With FILE: subscribes to the TOPICs only and writes every message they deliver to FILE, one
// JSON line each (`{"topic", "timestamp", "hex"}`, in the order received), until the server
// closes the connection; then prints the second line (as above) and exits 0.
import fs from "node:fs";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const modules = process.env.FOXGLOVE_NODE_MODULES;
if (!modules) {
  console.error("FOXGLOVE_NODE_MODULES is not set (scripts/foxglove-env.sh prints it)");
  process.exit(2);
}
const { FoxgloveClient } = require(`${modules}/@foxglove/ws-protocol`);

const [url, protocol, topicList, seconds, file] = process.argv.slice(2);
const wanted = topicList.split(",");
const all = file ? fs.createWriteStream(file) : null;

/** The first transform's (frame_id, child_frame_id) of a TFMessage's CDR bytes. */
function tfFrames(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const little = bytes[1] === 1; // encapsulation CDR_LE (0x0001) or CDR_BE (0x0000)
  let at = 4; // after the encapsulation header; alignment counts from here
  const align = (n) => {
    at = 4 + Math.ceil((at - 4) / n) * n;
  };
  const u32 = () => {
    align(4);
    const v = view.getUint32(at, little);
    at += 4;
    return v;
  };
  const string = () => {
    const len = u32(); // includes the terminating NUL
    const s = new TextDecoder().decode(bytes.subarray(at, at + len - 1));
    at += len;
    return s;
  };
  const count = u32();
  if (count === 0) return null;
  u32(); // header.stamp.sec
  u32(); // header.stamp.nanosec
  const frame = string();
  const child = string();
  return { count, frame_id: frame, child_frame_id: child };
}

const ws = new WebSocket(url, [protocol]);
const client = new FoxgloveClient({ ws });
const out = { protocol: null, server: null, channels: [], first: {} };
const byId = new Map();
let done = false;

function finish(code) {
  if (done) return;
  done = true;
  const report = () => {
    console.log(JSON.stringify(out));
    client.close();
    process.exit(code);
  };
  if (all) all.end(report);
  else report();
}

client.on("open", () => {
  out.protocol = ws.protocol;
});
client.on("serverInfo", (info) => {
  out.server = info.name;
});
client.on("error", (e) => {
  console.error(`client error: ${e}`);
});
client.on("close", () => finish(all ? 0 : 1));
client.on("advertise", (channels) => {
  let subscribed = 0;
  for (const c of channels) {
    out.channels.push(c);
    if (all && !wanted.includes(c.topic)) continue;
    byId.set(client.subscribe(c.id), c);
    subscribed += 1;
  }
  console.log(JSON.stringify({ subscribed }));
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const c = byId.get(subscriptionId);
  if (!c) return;
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  const message = { timestamp: timestamp.toString(), hex: Buffer.from(bytes).toString("hex") };
  if (all) all.write(JSON.stringify({ topic: c.topic, ...message }) + "\n");
  if (out.first[c.topic]) return;
  if (c.schemaName === "tf2_msgs/msg/TFMessage") message.tf = tfFrames(bytes);
  out.first[c.topic] = message;
  if (!all && wanted.every((t) => out.first[t])) finish(0);
});
setTimeout(() => finish(1), Number(seconds) * 1000);
