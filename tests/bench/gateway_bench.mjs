// The dashboard gateway's benchmark (BENCHMARKS.md, section g). Runs inside one private network
// namespace (scripts/bench gateway wraps it in tests/isolated.sh); every run is bounded in time.
//  1. Load: swarmtwin-loadgen plays 1000 robot ids (one RobotState per robot and second) and
//     20 000 samples/s in batches of 10, so the twin publishes status on change and coverage tiles
//     at its 4 Hz maximum. Gateway CPU with 0 and with N WebSocket clients (@foxglove/ws-protocol's
//     FoxgloveClient), and the twin-status-to-client-frame latency: the frame's log time is the
//     status sample's DDS source timestamp, taken on the same host's clock. For each client count
//     of GATEWAY_BENCH_CLIENTS (default "20"; e.g. "20 100 200" finds where the gateway falls
//     behind: frames dropped, latency growing), and each configuration of GATEWAY_BENCH_CONFIGS
//     (default "per-frame paced"), in the same run:
//       per-frame  the gateway's sender writes each frame as it comes (--client-batch-ms 0) and
//                  every client subscribes as the page did before robot/states: the twin's topics
//                  and every robot state (one frame per robot per second)
//       paced      the defaults (--client-batch-ms 20), clients alternating between the page
//                  (the twin's topics and robot/states, all robots in one message twice a second)
//                  and a Foxglove user (the twin's topics and every robot state, one frame each)
//       pages      as paced, every client the page
//  2. Ingest: an unpaced loadgen (8 robots, batches of 256) against the twin alone, and against the
//     twin with the gateway and the first count's clients attached: samples/s the twin accepted.
// Prints tables; never fails on a number.
import { spawn } from "node:child_process";
import { mkdtempSync, readFileSync, openSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { Worker } from "node:worker_threads";

const sourceDir = path.resolve(path.dirname(new URL(import.meta.url).pathname), "../..");
const binDir = process.env.SWARMTWIN_BINARY_DIR ?? path.join(sourceDir, "build");
process.env.SWARMTWIN_SOURCE_DIR ??= sourceDir;
process.env.SWARMTWIN_BINARY_DIR ??= binDir;
const { sleep, waitFor, cli } = await import("../gateway/harness.mjs");

const duration = Number(process.env.SWARMTWIN_BENCH_DURATION ?? 10);
const reps = Number(process.env.SWARMTWIN_BENCH_REPS ?? 1);
const clientCounts = String(process.env.GATEWAY_BENCH_CLIENTS ?? "20").trim().split(/[\s,]+/).map(Number);
if (clientCounts.some((n) => !Number.isInteger(n) || n < 1 || n > 1000)) {
  console.error(`gateway_bench: GATEWAY_BENCH_CLIENTS must be client counts in 1..1000, got "${process.env.GATEWAY_BENCH_CLIENTS}"`);
  process.exit(2);
}
const nClients = clientCounts[0];
const scenario = path.join(sourceDir, "config/scenarios/scenario-1.json");
const bin = {
  twin: path.join(binDir, "twin/service/swarmtwin-twin"),
  gateway: path.join(binDir, "clients/gateway/swarmtwin-gateway"),
  loadgen: path.join(binDir, "tests/bench/swarmtwin-loadgen"),
};
const work = mkdtempSync(path.join(tmpdir(), "gateway-bench-"));
const ticks = 100;  // USER_HZ

function start(name, exe, args) {
  const log = openSync(path.join(work, `${name}.log`), "w");
  const child = spawn(exe, args, { stdio: ["ignore", log, log], detached: true });
  child.name = name;
  return child;
}
async function stop(child) {
  if (!child || child.exitCode !== null || child.signalCode !== null) return;
  try { process.kill(-child.pid, "SIGTERM"); } catch {}
  const deadline = Date.now() + 10000;
  while (child.exitCode === null && child.signalCode === null && Date.now() < deadline) await sleep(50);
  if (child.exitCode === null && child.signalCode === null) try { process.kill(-child.pid, "SIGKILL"); } catch {}
}
function cpuSeconds(pid) {
  const f = readFileSync(`/proc/${pid}/stat`, "utf8").split(") ")[1].split(" ");
  return (Number(f[11]) + Number(f[12])) / ticks;  // utime + stime
}
function runLoadgen(args, timeoutMs) {
  return new Promise((resolve) => {
    const out = [];
    const child = spawn(bin.loadgen, ["--scenario", scenario, ...args], { stdio: ["ignore", "pipe", "inherit"] });
    const timer = setTimeout(() => child.kill("SIGKILL"), timeoutMs);
    child.stdout.on("data", (d) => out.push(d));
    child.on("close", () => {
      clearTimeout(timer);
      const lines = Buffer.concat(out).toString().trim().split("\n");
      try { resolve(JSON.parse(lines[lines.length - 1])); } catch { resolve(null); }
    });
  });
}
async function startTwin(tag) {
  const twin = start(`${tag}-twin`, bin.twin, ["--scenario", scenario, "--mission-id", "1", "--state-dir",
                                              path.join(work, `${tag}-state`), "--lease", "3600"]);
  await waitFor(() => cli(["status", "--timeout", "2"]).then(() => true), 30000, "the twin");
  return twin;
}
const configs = String(process.env.GATEWAY_BENCH_CONFIGS ?? "per-frame paced").trim().split(/[\s,]+/);
if (configs.some((c) => !["per-frame", "paced", "pages"].includes(c))) {
  console.error(`gateway_bench: GATEWAY_BENCH_CONFIGS must name per-frame, paced or pages, got "${process.env.GATEWAY_BENCH_CONFIGS}"`);
  process.exit(2);
}
// The clients' kinds (what each subscribes to: gateway_bench_clients.mjs): the per-frame
// configuration's clients all subscribe as the page did before robot/states; the paced one's
// alternate between the page and a Foxglove user.
const kindOf = (config, i) => (config === "per-frame" ? "old" : config === "pages" || i % 2 === 0 ? "page" : "foxglove");
const kWorkers = 4;
// The paced configurations' --client-batch-ms (GATEWAY_BENCH_BATCH_MS, default the gateway's 20).
const batchMs = String(Number(process.env.GATEWAY_BENCH_BATCH_MS ?? 20));

async function startGateway(tag, config = "paced") {
  const gw = start(`${tag}-gateway`, bin.gateway, ["--scenario", scenario, "--listen", "127.0.0.1:8080",
                                                  "--client-batch-ms", config === "per-frame" ? "0" : batchMs]);
  await waitFor(() => fetch("http://127.0.0.1:8080/api/status").then((r) => r.ok), 30000, "the gateway");
  return gw;
}
// n clients in up to kWorkers worker threads. Returns {ready, measure(), stop() -> {latencies, frames}}.
function connectClients(n, config = "paced") {
  const workers = [];
  for (let w = 0; w < Math.min(kWorkers, n); ++w) {
    const kinds = [];
    for (let i = w; i < n; i += kWorkers) kinds.push(kindOf(config, i));
    workers.push(new Worker(new URL("./gateway_bench_clients.mjs", import.meta.url),
                            { workerData: { url: "ws://127.0.0.1:8080/", kinds } }));
  }
  const ready = Promise.all(workers.map((w) => new Promise((resolve) => w.once("message", resolve))));
  return {
    ready,
    measure: () => { for (const w of workers) w.postMessage("measure"); },
    stop: async () => {
      const results = await Promise.all(workers.map((w) => new Promise((resolve) => { w.once("message", resolve); w.postMessage("stop"); })));
      await Promise.all(workers.map((w) => w.terminate()));
      return { latencies: results.flatMap((r) => r.latencies), frames: results.reduce((a, r) => a + r.frames, 0) };
    },
  };
}
const pct = (xs, q) => { if (!xs.length) return NaN; const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };
const fmt = (x, d = 1) => (Number.isFinite(x) ? x.toFixed(d) : "-");

async function loadRun(clientsWanted, config) {
  const tag = `load${clientsWanted}-${config}`;
  const twin = await startTwin(tag);
  const gw = await startGateway(tag, config);
  const clients = connectClients(clientsWanted, config);
  await Promise.race([clients.ready, sleep(20000 + 100 * clientsWanted).then(() => { throw new Error("the clients did not subscribe"); })]);
  await sleep(1000);
  clients.measure();
  const cpu0 = cpuSeconds(gw.pid), twinCpu0 = cpuSeconds(twin.pid), clientsCpu0 = process.cpuUsage(), t0 = performance.now();
  const result = await runLoadgen(["--robots", "1000", "--batch", "10", "--rate", "20000", "--duration", String(duration),
                                   "--monitor-ms", "200", "--drain-timeout", "20"], (duration + 60) * 1000);
  const wall = (performance.now() - t0) / 1000;
  const cpu = cpuSeconds(gw.pid) - cpu0, twinCpu = cpuSeconds(twin.pid) - twinCpu0;
  // The clients run in kWorkers threads of this process (process.cpuUsage counts them all).
  const clientsCpu = process.cpuUsage(clientsCpu0), clientsCpuS = (clientsCpu.user + clientsCpu.system) / 1e6;
  const metrics = await (await fetch("http://127.0.0.1:8080/metrics")).text();
  const dropped = [...metrics.matchAll(/^swarmtwin_gateway_frames_dropped_total\{[^}]*\} (\S+)$/gm)].reduce((a, m) => a + Number(m[1]), 0);
  const tilesIn = Number((metrics.match(/^swarmtwin_gateway_twin_messages_total\{topic="swarmtwin\/twin\/coverage_tile"\} (\S+)$/m) ?? [0, 0])[1]);
  const { latencies, frames } = await clients.stop();
  await stop(gw);
  await stop(twin);
  return { clients: clientsWanted, config, wall, gatewayCpuPct: (100 * cpu) / wall, twinCpuPct: (100 * twinCpu) / wall,
           clientsCpuPct: (100 * clientsCpuS) / wall,
           statusFramesPerClient: clientsWanted ? latencies.length / clientsWanted : 0,
           framesPerClient: clientsWanted ? frames / clientsWanted : 0,
           p50: pct(latencies, 0.5), p99: pct(latencies, 0.99), max: pct(latencies, 1), dropped, tilesIn,
           accepted: result ? result.delivered : null, offered: result ? result.offered_rate : null };
}

async function ingestRun(withGateway) {
  const tag = `ingest${withGateway ? "gw" : "alone"}`;
  const twin = await startTwin(tag);
  let gw = null, clients = null;
  if (withGateway) {
    gw = await startGateway(tag);
    clients = connectClients(nClients);
    await Promise.race([clients.ready, sleep(20000).then(() => { throw new Error("the clients did not subscribe"); })]);
  }
  const twinCpu0 = cpuSeconds(twin.pid), gwCpu0 = gw ? cpuSeconds(gw.pid) : 0, t0 = performance.now();
  const result = await runLoadgen(["--robots", "8", "--batch", "256", "--rate", "0", "--duration", String(duration),
                                   "--monitor-ms", "200", "--drain-timeout", "20"], (duration + 60) * 1000);
  const wall = (performance.now() - t0) / 1000;
  const out = { withGateway, delivered: result ? result.delivered_rate : NaN, offered: result ? result.offered_rate : NaN,
                complete: result ? result.complete : false, twinCpuPct: (100 * (cpuSeconds(twin.pid) - twinCpu0)) / wall,
                gatewayCpuPct: gw ? (100 * (cpuSeconds(gw.pid) - gwCpu0)) / wall : 0 };
  if (clients) await clients.stop();
  await stop(gw);
  await stop(twin);
  return out;
}

const timer = setTimeout(() => { console.error("gateway_bench: took longer than 25 min; stopping"); process.exit(1); }, 25 * 60 * 1000);
try {
  console.log(`== g. dashboard gateway under load: 1000 robot ids at 1 Hz state, 20000 samples/s (batches of 10), ${duration} s per run, ${reps} repetition(s)`);
  console.log("config     clients  gateway CPU %  per client %  twin CPU %  clients CPU %  tiles in  frames/client  status frames/client  status latency p50 ms  p99 ms  max ms  dropped");
  const runs = [];
  for (let r = 0; r < reps; ++r) for (const n of [0, ...clientCounts]) for (const config of configs) runs.push(await loadRun(n, config));
  for (const config of configs) for (const n of [0, ...clientCounts]) {
    for (const x of runs.filter((x) => x.clients === n && x.config === config)) {
      const base = runs.find((y) => y.clients === 0 && y.config === config);
      const perClient = n ? (x.gatewayCpuPct - base.gatewayCpuPct) / n : NaN;
      console.log(`${config.padEnd(9)}  ${String(n).padStart(7)}  ${fmt(x.gatewayCpuPct).padStart(13)}  ${fmt(perClient, 2).padStart(12)}  ${fmt(x.twinCpuPct).padStart(10)}  ${fmt(x.clientsCpuPct).padStart(13)}  ${String(x.tilesIn).padStart(8)}  ${fmt(x.framesPerClient, 0).padStart(13)}  ${fmt(x.statusFramesPerClient, 0).padStart(20)}  ${fmt(x.p50, 2).padStart(21)}  ${fmt(x.p99, 2).padStart(6)}  ${fmt(x.max, 1).padStart(6)}  ${String(x.dropped).padStart(7)}`);
    }
  }
  console.log(`\n== g'. twin ingest with and without the gateway: unpaced loadgen (8 robots, batches of 256), ${duration} s per run`);
  console.log("gateway              accepted samples/s  offered samples/s  complete  twin CPU %  gateway CPU %");
  const ingest = [];
  for (let r = 0; r < reps; ++r) for (const g of [false, true]) ingest.push(await ingestRun(g));
  for (const x of ingest) {
    console.log(`${(x.withGateway ? `yes, ${nClients} clients` : "none").padEnd(19)}  ${fmt(x.delivered, 0).padStart(18)}  ${fmt(x.offered, 0).padStart(17)}  ${String(x.complete).padStart(8)}  ${fmt(x.twinCpuPct).padStart(10)}  ${fmt(x.gatewayCpuPct).padStart(13)}`);
  }
  const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
  const alone = mean(ingest.filter((x) => !x.withGateway).map((x) => x.delivered));
  const withGw = mean(ingest.filter((x) => x.withGateway).map((x) => x.delivered));
  console.log(`the gateway with ${nClients} clients changes the twin's unpaced ingest by ${fmt((100 * (withGw - alone)) / alone)} % (target: no worse than -5 %)`);
} finally {
  clearTimeout(timer);
  rmSync(work, { recursive: true, force: true });
}
