// The gateway benchmark's WebSocket clients (tests/bench/gateway_bench.mjs), run in worker threads
// so that the clients' JavaScript, one thread per worker, is not what falls behind: a status frame's
// latency is taken when its worker's event loop gets it. workerData: {url, kinds: [...]} with one
// kind per client ("old", "page", "foxglove": what it subscribes to, as gateway_bench.mjs says).
// Messages from the parent: "measure" (reset the counts, start timing status frames), "stop"
// (close, answer {latencies, frames}).
import { parentPort, workerData } from "node:worker_threads";

const { requireNpm } = await import("../gateway/harness.mjs");
const { FoxgloveClient } = requireNpm("@foxglove/ws-protocol");
const WebSocket = requireNpm("ws");

const wants = {
  old: (topic) => topic.startsWith("swarmtwin/twin/") || topic === "swarmtwin/robot/state",
  page: (topic) => topic.startsWith("swarmtwin/twin/") || topic === "swarmtwin/robot/states",
  foxglove: (topic) => topic.startsWith("swarmtwin/twin/") || topic === "swarmtwin/robot/state",
};

const clients = workerData.kinds.map((kind) => {
  const ws = new WebSocket(workerData.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const c = { client, latencies: [], frames: 0, statusSub: null, measure: false };
  client.on("error", () => {});
  client.on("advertise", (channels) => {
    for (const ch of channels) {
      if (!wants[kind](ch.topic)) continue;
      const sub = client.subscribe(ch.id);
      if (ch.topic === "swarmtwin/twin/status") c.statusSub = sub;
    }
    if (clients.every((x) => x.statusSub !== null)) parentPort.postMessage({ ready: true });
  });
  client.on("message", ({ subscriptionId, timestamp }) => {
    ++c.frames;
    if (subscriptionId === c.statusSub && c.measure) {
      const nowNs = BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));
      c.latencies.push(Number(nowNs - timestamp) / 1e6);
    }
  });
  return c;
});

parentPort.on("message", (m) => {
  if (m === "measure") for (const c of clients) { c.measure = true; c.frames = 0; }
  if (m === "stop") {
    for (const c of clients) c.client.close();
    parentPort.postMessage({ latencies: clients.flatMap((c) => c.latencies), frames: clients.reduce((a, c) => a + c.frames, 0) });
  }
});
