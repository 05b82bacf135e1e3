// Mission history with real processes over real Fast DDS (in the test's private network namespace):
// a whole mission recorded by swarmtwin-recorder, the file read by Foxglove's own MCAP reader
// (@mcap/core: records, CRCs, chunk indexes, summary) and every message decoded from the file's
// own IDL schema (@foxglove/omgidl-parser + @foxglove/omgidl-serialization) equal to what the CLI
// prints with --json; then replayed into a fresh twin whose map equals the live twin's cell by
// cell (compare_octrees and byte for byte), with the same sources and robot states; a window
// replayed with --to; a recorder killed with SIGKILL readable to its last chunk; a recorder on a
// full disk that survives, says what it lost, and leaves the twin unaffected.
// Env: HISTORY_SCENARIO (default config/scenarios/scenario-1-short.json), HISTORY_RTF (the swarm's
// real-time factor, default 50: a paused mission's clock runs on, so a pause costs mission time).
import { spawn, execFile } from "node:child_process";
import { mkdtempSync, openSync, readFileSync, rmSync, statSync, mkdirSync, existsSync } from "node:fs";
import { open } from "node:fs/promises";
import { tmpdir } from "node:os";
import path from "node:path";
import { requireNpm, bins, sourceDir, check, fail, sleep, waitFor } from "../gateway/harness.mjs";

const { McapIndexedReader, McapStreamReader } = await import(requireNpm.resolve("@mcap/core"));
const { loadDecompressHandlers } = await import(requireNpm.resolve("@mcap/support"));
const { parseIDL } = requireNpm("@foxglove/omgidl-parser");
const { MessageReader } = requireNpm("@foxglove/omgidl-serialization");

const recorderBin = path.join(process.env.SWARMTWIN_BINARY_DIR, "clients/recorder/swarmtwin-recorder");
const scenario = path.join(sourceDir, process.env.HISTORY_SCENARIO || "config/scenarios/scenario-1-short.json");
const dir = mkdtempSync(path.join(tmpdir(), "history-test-"));
const children = [];
const limit = setTimeout(() => { console.error("FAIL: the test took longer than 280 s"); process.exit(1); }, 280000);

function run(name, bin, args) {
  const log = openSync(path.join(dir, `${name}.log`), "w");
  const child = spawn(bin, args, { stdio: ["ignore", log, log], detached: true });
  child.name = name;
  child.exited = new Promise((resolve) => child.on("exit", (code, signal) => resolve({ code, signal })));
  children.push(child);
  return child;
}
const logOf = (name) => readFileSync(path.join(dir, `${name}.log`), "utf8");
async function stop(child, signal = "SIGTERM", timeoutMs = 15000) {
  if (child.exitCode !== null || child.signalCode !== null) return { code: child.exitCode, signal: child.signalCode };
  try { process.kill(-child.pid, signal); } catch {}
  const result = await Promise.race([child.exited, sleep(timeoutMs).then(() => null)]);
  if (result) return result;
  try { process.kill(-child.pid, "SIGKILL"); } catch {}
  return child.exited;
}
function exec(bin, args, timeoutMs = 60000) {
  return new Promise((resolve) => {
    execFile(bin, args, { timeout: timeoutMs, maxBuffer: 64 << 20 }, (error, stdout, stderr) =>
      resolve({ code: error ? (error.code ?? 1) : 0, stdout, stderr }));
  });
}
async function cliJson(args) {
  const r = await exec(bins.cli, [...args, "--json", "--timeout", "5"]);
  if (r.code !== 0) throw new Error(`swarmtwin ${args.join(" ")}: exit ${r.code}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}
function startTwin(name) {
  const twin = run(name, bins.twin, ["--scenario", scenario, "--mission-id", "1", "--state-dir", path.join(dir, `state-${name}`),
                                     "--no-restore", "--lease", "600"]);
  return waitFor(() => cliJson(["status"]).then(() => twin), 30000, `${name} to answer`);
}
function startRecorder(name, out) {
  const recorder = run(name, recorderBin, ["--out", out, "--scenario", scenario, "--mission-id", "1",
                                           "--flush-interval", "0.2", "--chunk-kib", "64"]);
  return waitFor(() => logOf(name).includes("swarmtwin-recorder: recording") && recorder, 15000, `${name} to start`);
}
/// Waits until the twin's status stops changing (the mission is over and every sample is in, or
/// the mission is paused) for `polls` polls in a row.
async function settled(polls = 10) {
  let last = "";
  let same = 0;
  return waitFor(async () => {
    const s = await cliJson(["status"]);
    const key = `${s.phase} ${s.covered_cells} ${s.samples_accepted} ${s.sources_confirmed} ${s.reports_accepted}`;
    same = key === last ? same + 1 : 0;
    last = key;
    return same >= polls && s;
  }, 120000, "the twin's status to settle");
}

// ---- Foxglove's readers ------------------------------------------------------------------
function readable(handle, size) {
  return {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      await handle.read(buffer, 0, buffer.length, Number(offset));
      return buffer;
    },
  };
}
/// Every record of the file in order with CRCs checked, by the stream reader; { records, done }.
function streamRecords(bytes, decompressHandlers) {
  const reader = new McapStreamReader({ validateCrcs: true, includeChunks: true, decompressHandlers });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord()); ) records.push(r);
  return { records, done: reader.done() };
}
/// Decodes every message of a closed file with the indexed reader and the file's own schemas.
async function decodeAll(file, decompressHandlers) {
  const handle = await open(file, "r");
  try {
    const reader = await McapIndexedReader.Initialize({ readable: readable(handle, statSync(file).size), decompressHandlers });
    const decoders = new Map();
    for (const [id, schema] of reader.schemasById) {
      check(schema.encoding === "omgidl", `schema ${schema.name} has encoding omgidl`);
      decoders.set(id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
    }
    const byTopic = new Map();
    let count = 0;
    for await (const m of reader.readMessages({ validateCrcs: true })) {
      const channel = reader.channelsById.get(m.channelId);
      const value = decoders.get(channel.schemaId).readMessage(m.data);
      if (!byTopic.has(channel.topic)) byTopic.set(channel.topic, []);
      byTopic.get(channel.topic).push({ value, logTime: m.logTime, publishTime: m.publishTime, channel });
      ++count;
    }
    const metadata = [];
    for await (const m of reader.readMetadata()) metadata.push(m);
    return { reader, byTopic, count, metadata };
  } finally {
    await handle.close();
  }
}

const close = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(a), Math.abs(b));
const stateNames = ["RW", "PSO", "DW", "CA", "NICHE", "PAUSED", "DONE"];
const phaseNames = ["PENDING", "RUNNING", "PAUSED", "COMPLETE", "ABORTED"];

try {
  const decompressHandlers = await loadDecompressHandlers();
  const twinA = await startTwin("twin-a");
  const recording = path.join(dir, "mission.mcap");
  const recorder = await startRecorder("recorder", recording);
  const killedRecording = path.join(dir, "killed.mcap");
  const killed = await startRecorder("recorder-killed", killedRecording);
  // A full disk: a 128 KiB tmpfs (the test runs as root in its own mount namespace).
  const fullDir = path.join(dir, "full");
  mkdirSync(fullDir);
  const mount = await exec("mount", ["-t", "tmpfs", "-o", "size=128k", "tmpfs", fullDir]);
  if (mount.code !== 0) fail(`mount a small tmpfs for the full-disk recorder: ${mount.stderr}`);
  const full = await startRecorder("recorder-full", path.join(fullDir, "full.mcap"));
  await sleep(1000);  // the recorders' readers match the robots' writers as the twin's do

  // Slow enough to pause the mission twice and note what the live twin answered, fast enough that
  // the pauses (a few seconds each, while the mission clock runs on) fit the time limit.
  const rtf = process.env.HISTORY_RTF || "50";
  const sim = run("sim", bins.sim, ["--scenario", scenario, "--mission-id", "1", "--wait-for-twin", "30", "--linger", "600",
                                    "--real-time-factor", rtf, "--result", path.join(dir, "sim-result.json")]);
  const pauses = [];
  for (const fraction of [0.3, 0.6]) {
    await waitFor(async () => (await cliJson(["status"])).coverage_fraction > fraction, 120000, `${fraction} of the map covered`);
    // SIGKILL one recorder mid-mission.
    if (fraction === 0.3) await stop(killed, "SIGKILL");
    check((await exec(bins.cli, ["command", "pause", "--no-wait", "--timeout", "10"])).code === 0, `paused at coverage > ${fraction}`);
    await waitFor(async () => (await cliJson(["robots"])).every((r) => r.state === "PAUSED"), 20000, "every robot PAUSED");
    const status = await settled(3);
    const robots = await cliJson(["robots"]);
    const ot = path.join(dir, `live-${fraction}.ot`);
    check((await exec(bins.cli, ["map", "export", ot, "--timeout", "10"])).code === 0, "the paused twin's map exported");
    pauses.push({ t: Math.max(...robots.map((r) => r.mission_time_s)), status, robots, sources: await cliJson(["sources"]), ot });
    check((await exec(bins.cli, ["command", "resume", "--no-wait", "--timeout", "10"])).code === 0, "resumed");
  }
  await waitFor(() => existsSync(path.join(dir, "sim-result.json")), 180000, "the mission to end");
  const live = await settled();
  check(live.phase === "COMPLETE", `the live twin completed the mission (phase ${live.phase})`);
  check(live.samples_rejected === 0, "the live twin rejected no sample");
  const liveSources = await cliJson(["sources"]);
  const liveRobots = await cliJson(["robots"]);
  const liveOt = path.join(dir, "live.ot");
  check((await exec(bins.cli, ["map", "export", liveOt, "--timeout", "10"])).code === 0, "the live twin's map exported");
  await sleep(1500);  // one more 1 Hz status into the recordings

  const stopped = await stop(recorder);
  check(stopped.code === 0, `the recorder stopped cleanly on SIGTERM (exit ${stopped.code}): ${logOf("recorder").slice(-400)}`);
  const fullStopped = await stop(full);
  const fullLog = logOf("recorder-full");
  check(fullStopped.code === 4, `the full-disk recorder survived to SIGTERM and exits 4 for data lost (exit ${fullStopped.code})`);
  check(/\b[1-9]\d* lost\b/.test(fullLog) && /No space left on device/.test(fullLog),
        `the full-disk recorder said what it lost and why: ${fullLog.slice(-600)}`);
  console.log(`recording: ${statSync(recording).size} bytes`);

  // ---- the closed recording, by Foxglove's readers -------------------------------------------
  const bytes = readFileSync(recording);
  const stream = streamRecords(bytes, decompressHandlers);
  check(stream.done, `@mcap/core's stream reader parsed the whole file with CRCs checked (${stream.records.length} records)`);
  const kinds = new Set(stream.records.map((r) => r.type));
  for (const kind of ["Header", "Schema", "Channel", "Chunk", "Message", "MessageIndex", "Metadata", "DataEnd", "ChunkIndex",
                      "Statistics", "SummaryOffset", "MetadataIndex", "Footer"]) {
    check(kinds.has(kind), `the file has ${kind} records`);
  }
  const { reader, byTopic, count, metadata } = await decodeAll(recording, decompressHandlers);
  check(reader.chunkIndexes.length > 1, `the summary indexes ${reader.chunkIndexes.length} chunks`);
  check(reader.statistics && Number(reader.statistics.messageCount) === count,
        `the summary's statistics count ${reader.statistics?.messageCount} messages, ${count} decoded`);
  check(reader.chunkIndexes.every((c) => c.compression === "zstd"), "every chunk is zstd-compressed");
  const header = metadata.find((m) => m.name === "swarmtwin");
  check(header && header.metadata.get("mission_id") === "1" && /^[0-9a-f]{64}$/.test(header.metadata.get("idl_sha256")),
        "the swarmtwin metadata names the mission and the IDL's SHA-256");
  for (const topic of ["swarmtwin/robot/state", "swarmtwin/robot/samples", "swarmtwin/robot/source_report",
                       "swarmtwin/twin/status", "swarmtwin/twin/source", "swarmtwin/twin/coverage_tile"]) {
    check((byTopic.get(topic) || []).length > 0, `${topic}: ${(byTopic.get(topic) || []).length} messages decoded`);
  }
  const channel = byTopic.get("swarmtwin/robot/state")[0].channel;
  check(channel.messageEncoding === "cdr" && /^[0-9a-f]{2}(\.[0-9a-f]{2}){11}\|/.test(channel.metadata.get("writer_guid")),
        "a channel is cdr with its writer's GUID");

  // The decoded values equal what the CLI printed.
  const statuses = byTopic.get("swarmtwin/twin/status").map((m) => m.value);
  const last = statuses[statuses.length - 1];
  for (const key of ["covered_cells", "total_cells", "sources_confirmed", "samples_accepted", "reports_accepted"]) {
    check(Number(last[key]) === live[key], `the last recorded status's ${key} ${last[key]} = the CLI's ${live[key]}`);
  }
  check(phaseNames[last.phase] === live.phase, `the last recorded status's phase ${phaseNames[last.phase]}`);
  check(close(last.coverage_fraction, live.coverage_fraction), "the last recorded status's coverage fraction");
  const sources = new Map();
  for (const { value } of byTopic.get("swarmtwin/twin/source")) sources.set(value.source_id, value);
  check(sources.size === liveSources.length, `${sources.size} recorded sources, the CLI lists ${liveSources.length}`);
  for (const s of liveSources) {
    const r = sources.get(s.source_id);
    check(r && close(r.uv.u_m, s.uv[0]) && close(r.uv.v_m, s.uv[1]) && close(r.time_found_s, s.time_found_s),
          `source ${s.source_id} decoded at (${r?.uv.u_m}, ${r?.uv.v_m}), found at ${r?.time_found_s} s, as the CLI prints it`);
  }
  const robots = new Map();
  for (const { value } of byTopic.get("swarmtwin/robot/state")) robots.set(value.robot_id, value);
  for (const robot of liveRobots) {
    const r = robots.get(robot.robot_id);
    check(r && BigInt(r.seq) === BigInt(robot.seq) && close(r.mission_time_s, robot.mission_time_s) &&
          close(r.uv.u_m, robot.uv[0]) && close(r.uv.v_m, robot.uv[1]) && stateNames[r.state] === robot.state,
          `robot ${robot.robot_id}'s last recorded state (seq ${r?.seq}, ${stateNames[r?.state]}) is the CLI's`);
  }

  // ---- the killed recorder's file: readable to its last chunk ----------------------------------
  const info = await cliJson(["recording", killedRecording]);
  check(!info.complete && info.chunk_error === "" && info.messages > 0,
        `the SIGKILLed recording reads to its last complete chunk: ${info.messages} messages, ${info.chunks} chunks`);
  const killedStream = streamRecords(readFileSync(killedRecording), decompressHandlers);
  check(!killedStream.done && killedStream.records.filter((r) => r.type === "Message" || r.type === "Chunk").length > 0,
        "@mcap/core's stream reader reads the cut file's chunks too");
  const fullInfo = await cliJson(["recording", path.join(fullDir, "full.mcap")]);
  check(fullInfo.chunk_error === "" && fullInfo.messages > 0, `the full disk's recording is readable (${fullInfo.messages} messages)`);

  // ---- replay into a fresh twin -----------------------------------------------------------------
  await stop(sim);
  await stop(twinA);
  const twinB = await startTwin("twin-b");
  const replay = await exec(bins.cli, ["replay", recording, "--max-rate", "--json", "--timeout", "30"], 120000);
  check(replay.code === 0, `swarmtwin replay --max-rate exits 0: ${replay.stdout} ${replay.stderr}`);
  const replayed = JSON.parse(replay.stdout);
  console.log(`replay: ${replayed.messages} messages in ${replayed.seconds.toFixed(2)} s`);
  const rebuilt = await waitFor(async () => {
    const s = await cliJson(["status"]);
    return s.samples_accepted === live.samples_accepted && s.reports_accepted === live.reports_accepted && s;
  }, 60000, "the replayed twin to take every sample");
  for (const key of ["covered_cells", "sources_confirmed", "samples_accepted", "samples_duplicate", "phase"]) {
    check(rebuilt[key] === live[key], `replayed twin's ${key} ${rebuilt[key]} = the live twin's ${live[key]}`);
  }
  const replayOt = path.join(dir, "replay.ot");
  check((await exec(bins.cli, ["map", "export", replayOt, "--timeout", "10"])).code === 0, "the replayed twin's map exported");
  const compare = await exec("compare_octrees", [liveOt, replayOt]);
  console.log(compare.stdout.trim().split("\n").slice(-4).join("\n"));
  check(compare.code === 0, "compare_octrees read both maps");
  check(Buffer.compare(readFileSync(liveOt), readFileSync(replayOt)) === 0, "the replayed twin's coverage.ot equals the live twin's byte for byte");
  const replaySources = await cliJson(["sources"]);
  check(JSON.stringify(replaySources) === JSON.stringify(liveSources), "the replayed twin's sources equal the live twin's");
  const strip = (robots) => JSON.stringify(robots.map(({ lost, ...r }) => r));
  check(strip(await cliJson(["robots"])) === strip(liveRobots), "the replayed twin's robot states equal the live twin's");
  await stop(twinB);

  // ---- a window: --to T --------------------------------------------------------------------------
  const half = live.elapsed_s / 2;
  const twinC = await startTwin("twin-c");
  // At 50x the recorded pace: a few seconds.
  const window = await exec(bins.cli, ["replay", recording, "--rate", "50", "--to", String(half), "--json", "--timeout", "30"], 120000);
  check(window.code === 0, `replay --rate 50 --to ${half.toFixed(1)} exits 0`);
  const windowed = JSON.parse(window.stdout);
  const halfRobots = await waitFor(async () => {
    const r = await cliJson(["robots"]);
    return r.length === liveRobots.length && r;
  }, 30000, "the window's robots");
  check(halfRobots.every((r) => r.mission_time_s <= half), `every robot of the window stands at or before t = ${half.toFixed(1)} s`);
  check(windowed.messages < replayed.messages, `the window replayed ${windowed.messages} of ${replayed.messages} messages`);
  const halfStatus = await cliJson(["status"]);
  check(halfStatus.covered_cells > 0 && halfStatus.covered_cells < live.covered_cells,
        `the window's map covers ${halfStatus.covered_cells} of the ${live.covered_cells} cells`);
  const noHistory = await exec(bins.cli, ["status", "--at", "100", "--timeout", "5"]);
  check(noHistory.code === 1 && noHistory.stderr.includes("keeps no history"),
        `a twin without --history refuses --at, saying why: ${noHistory.stderr.trim()}`);
  const mapShowAt = await exec(bins.cli, ["map", "show", "--at", "100"]);
  check(mapShowAt.code === 2 && mapShowAt.stderr.includes("map export FILE.ot --at T"),
        "map show --at is refused (it draws the live tiles), naming map export --at instead");
  await stop(twinC);

  // ---- time travel: --at T from a twin with --history, against what the live twin answered at T ----
  const twinH = run("twin-h", bins.twin, ["--scenario", scenario, "--mission-id", "1", "--state-dir", path.join(dir, "state-h"),
                                          "--no-restore", "--history", recording, "--seek-interval", "60"]);
  await waitFor(() => cliJson(["status"]).then(() => true), 30000, "the history twin to answer");
  for (const pause of [...pauses, { t: live.elapsed_s + 1000, status: live, robots: liveRobots, sources: liveSources, ot: liveOt }]) {
    const at = ["--at", String(pause.t)];
    const started = Date.now();
    const s = await cliJson(["status", ...at]);
    console.log(`status --at ${pause.t.toFixed(1)}: ${Date.now() - started} ms`);
    for (const key of ["phase", "covered_cells", "samples_accepted", "sources_confirmed", "reports_accepted"]) {
      check(s[key] === pause.status[key], `--at ${pause.t.toFixed(1)}: ${key} ${s[key]} = the live twin's ${pause.status[key]}`);
    }
    const ot = path.join(dir, `at-${pause.t}.ot`);
    check((await exec(bins.cli, ["map", "export", ot, ...at, "--timeout", "10"])).code === 0, "map export --at");
    check(Buffer.compare(readFileSync(ot), readFileSync(pause.ot)) === 0, `--at ${pause.t.toFixed(1)}: the map equals the live twin's byte for byte`);
    check(JSON.stringify(await cliJson(["sources", ...at])) === JSON.stringify(pause.sources), `--at ${pause.t.toFixed(1)}: the sources equal the live twin's`);
    const robotsAt = await cliJson(["robots", ...at]);
    check(robotsAt.length === pause.robots.length && robotsAt.every((r, i) =>
            close(r.uv[0], pause.robots[i].uv[0]) && close(r.uv[1], pause.robots[i].uv[1]) && r.mission_time_s <= pause.t),
          `--at ${pause.t.toFixed(1)}: every robot stands where the live twin had it`);
  }
  const early = await cliJson(["status", "--at", "0"]);
  check(early.covered_cells < pauses[0].status.covered_cells, `--at 0 covers ${early.covered_cells} cells`);
  await stop(twinH);
  // The same from the file alone: --recording starts a private twin on a domain of its own.
  const viaFile = await cliJson(["status", "--recording", recording, "--at", String(pauses[1].t)]);
  check(viaFile.covered_cells === pauses[1].status.covered_cells && viaFile.samples_accepted === pauses[1].status.samples_accepted,
        `status --recording FILE --at ${pauses[1].t.toFixed(1)} answers without a running twin (${viaFile.covered_cells} cells)`);
  const endViaFile = await cliJson(["sources", "--recording", recording]);
  check(JSON.stringify(endViaFile) === JSON.stringify(liveSources), "sources --recording FILE (its end) equal the live twin's");
} catch (e) {
  console.error(`FAIL: ${e.stack || e}`);
  for (const c of children) {
    try { console.error(`--- ${c.name}.log\n${logOf(c.name).slice(-2500)}`); } catch {}
  }
  process.exitCode = 1;
} finally {
  for (const c of children) await stop(c, "SIGKILL", 5000);
  await exec("umount", [path.join(dir, "full")]);
  if (!process.exitCode) rmSync(dir, { recursive: true, force: true });
  clearTimeout(limit);
}
