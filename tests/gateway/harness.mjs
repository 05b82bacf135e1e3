// Shared by the gateway's Node tests: starts a real mission (swarmtwin-twin, swarmtwin-sim,
// swarmtwin-gateway as separate processes over real Fast DDS) inside the test's private network
// namespace (ctest runs each test through tests/isolated.sh), with bounded waits and cleanup.
import { spawn, execFile } from "node:child_process";
import { createRequire } from "node:module";
import { mkdtempSync, writeFileSync, openSync, readFileSync, rmSync } from "node:fs";
import { randomBytes } from "node:crypto";
import { tmpdir } from "node:os";
import path from "node:path";

export const sourceDir = process.env.SWARMTWIN_SOURCE_DIR;
export const binaryDir = process.env.SWARMTWIN_BINARY_DIR;
if (!sourceDir || !binaryDir) throw new Error("SWARMTWIN_SOURCE_DIR and SWARMTWIN_BINARY_DIR must be set (ctest sets them)");
export const dashboardDir = path.join(sourceDir, "clients/dashboard");
// The npm packages live in the dashboard's node_modules (scripts/install-deps installs them).
export const requireNpm = createRequire(path.join(dashboardDir, "package.json"));

export const bins = {
  twin: path.join(binaryDir, "twin/service/swarmtwin-twin"),
  sim: path.join(binaryDir, "services/sim/swarmtwin-sim"),
  cli: path.join(binaryDir, "clients/cli/swarmtwin"),
  gateway: path.join(binaryDir, "clients/gateway/swarmtwin-gateway"),
  recorder: path.join(binaryDir, "clients/recorder/swarmtwin-recorder"),
};

export function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exitCode = 1;
  throw new Error(message);
}

export function check(condition, message) {
  if (!condition) fail(message);
  console.log(`ok: ${message}`);
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// Polls fn (async, returns a truthy value when done) every 100 ms for at most timeoutMs.
export async function waitFor(fn, timeoutMs, what) {
  const deadline = Date.now() + timeoutMs;
  let last;
  while (Date.now() < deadline) {
    try {
      last = await fn();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    await sleep(100);
  }
  fail(`timed out after ${timeoutMs} ms waiting for ${what} (last: ${last instanceof Error ? last.message : JSON.stringify(last)})`);
}

export function cli(args, timeoutMs = 15000) {
  return new Promise((resolve, reject) => {
    execFile(bins.cli, args, { timeout: timeoutMs }, (error, stdout, stderr) => {
      if (error) reject(new Error(`swarmtwin ${args.join(" ")}: ${stderr || error.message}`));
      else resolve(stdout);
    });
  });
}

export async function cliJson(args) {
  return JSON.parse(await cli([...args, "--json", "--timeout", "5"]));
}

/// The URL a gateway started with --listen HOST:0 serves on: the port the system chose, read from
/// the line "swarmtwin-gateway: dashboard http://HOST:PORT/ ..." it prints on its log. Returns
/// {url, port}; fails naming the log if the line does not come within timeoutMs.
export async function gatewayUrlFromLog(logPath, timeoutMs = 30000) {
  const line = /^swarmtwin-gateway: dashboard (http:\/\/[^\s/]+:(\d+)\/)/m;
  const found = await waitFor(() => line.exec(readFileSync(logPath, "utf8")), timeoutMs,
                              `the gateway's "dashboard http://..." line in ${logPath}`);
  const port = Number(found[2]);
  check(port > 0, `the gateway listens on a port the system chose, got ${found[2]} in ${logPath}`);
  return { url: found[1], port };
}

/// Starts twin + gateway + simulated swarm. Options: scenario (path relative to the source tree),
/// realTimeFactor (0: as fast as possible), shards (> 1: a twin sharded by region, one
/// swarmtwin-twin --shard K/M per shard), record (a swarmtwin-recorder writing dir/mission.mcap,
/// which the gateway's timeline reads: --history). The gateway listens on a free port the system
/// chooses (--listen 127.0.0.1:0), so that runs never meet on a fixed one.
/// Returns {url, port, token, dir, stop(), recording}.
export async function startMission({ scenario = "config/scenarios/scenario-1-short.json", realTimeFactor = 0,
                                     startSim = true, shards = 1, record = false, lease = 60,
                                     twinArgs = [] } = {}) {
  const dir = mkdtempSync(path.join(tmpdir(), "gateway-test-"));
  const scenarioPath = path.join(sourceDir, scenario);
  const children = [];
  const run = (name, bin, args) => {
    const log = openSync(path.join(dir, `${name}.log`), "w");
    const child = spawn(bin, args, { stdio: ["ignore", log, log], detached: true });
    child.name = name;
    children.push(child);
    return child;
  };
  const stop = async () => {
    for (const c of children) if (c.exitCode === null) try { process.kill(-c.pid, "SIGTERM"); } catch {}
    const deadline = Date.now() + 10000;
    for (const c of children) {
      while (c.exitCode === null && c.signalCode === null && Date.now() < deadline) await sleep(50);
      if (c.exitCode === null && c.signalCode === null) try { process.kill(-c.pid, "SIGKILL"); } catch {}
    }
  };
  const logs = () => children.map((c) => `--- ${c.name}.log\n` + readFileSync(path.join(dir, `${c.name}.log`), "utf8").slice(-3000)).join("\n");
  try {
    for (let k = 0; k < shards; ++k) {
      const shard = shards > 1 ? ["--shard", `${k}/${shards}`] : [];
      run(shards > 1 ? `twin-${k}` : "twin", bins.twin, ["--scenario", scenarioPath, "--mission-id", "1", "--state-dir",
          path.join(dir, `state-${k}`), "--lease", String(lease), ...shard, ...twinArgs]);
    }
    await waitFor(() => cli(["status", "--timeout", "2"]).then(() => true), 30000, "the twin to answer");
    const recording = record ? path.join(dir, "mission.mcap") : null;
    if (record) {
      run("recorder", bins.recorder, ["--out", recording, "--scenario", scenarioPath, "--mission-id", "1",
                                      "--flush-interval", "0.2", "--chunk-kib", "64"]);
      await waitFor(() => readFileSync(path.join(dir, "recorder.log"), "utf8").includes("swarmtwin-recorder: recording"),
                    15000, "the recorder to start");
    }
    const token = randomBytes(24).toString("hex");
    const tokenFile = path.join(dir, "token");
    writeFileSync(tokenFile, token + "\n", { mode: 0o600 });
    run("gateway", bins.gateway, ["--scenario", scenarioPath, "--listen", "127.0.0.1:0", "--operator-token-file", tokenFile,
                                  ...(record ? ["--history", recording] : [])]);
    const { url, port } = await gatewayUrlFromLog(path.join(dir, "gateway.log"));
    await waitFor(() => fetch(url + "api/status").then((r) => r.ok), 30000, "the gateway to serve /api/status");
    const mission = { url, port, token, dir, scenarioPath, stop, logs, children, recording, tokenFile };
    if (startSim) mission.sim = startSwarm(mission, realTimeFactor, run);
    mission.run = run;
    return mission;
  } catch (e) {
    console.error(logs());
    await stop();
    throw e;
  }
}

function startSwarm(mission, realTimeFactor, run) {
  const args = ["--scenario", mission.scenarioPath, "--mission-id", "1", "--wait-for-twin", "30", "--linger", "600",
                "--result", path.join(mission.dir, "sim-result.json")];
  if (realTimeFactor > 0) args.push("--real-time-factor", String(realTimeFactor));
  return run("sim", bins.sim, args);
}

/// Runs body(mission) with a hard time limit; always stops the processes; exit code 1 on failure.
export async function withMission(options, limitMs, body) {
  const timer = setTimeout(() => { console.error(`FAIL: the test took longer than ${limitMs} ms`); process.exit(1); }, limitMs);
  let mission;
  try {
    mission = await startMission(options);
    await body(mission);
  } catch (e) {
    console.error(`FAIL: ${e.stack || e}`);
    if (mission) console.error(mission.logs());
    process.exitCode = 1;
  } finally {
    if (mission) await mission.stop();
    if (mission && !process.exitCode) rmSync(mission.dir, { recursive: true, force: true });
    clearTimeout(timer);
  }
}
