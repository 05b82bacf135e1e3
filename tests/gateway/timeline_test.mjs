// The mission's history on the page and in Foxglove's playback control, on real processes: a
// Scenario I mission recorded by swarmtwin-recorder, its gateway started with --history.
// - The page in headless Chromium scrubs back to a time T of a pause: its coverage equals
//   `swarmtwin status --recording FILE --at T --json` (the model rebuilt at T); it plays forward at
//   10x on its own clock, pauses, and returns to live.
// - After the mission, a second gateway serves the closed recording alone (--recording): the
//   page scrubs it; @foxglove/ws-protocol's FoxgloveClient on foxglove.sdk.v1 sees serverInfo's
//   playbackControl and data range, and the test seeks, plays at 2x and pauses it. That package
//   (0.8.0) has no playback messages, so the test writes PLAYBACK_CONTROL_REQUEST and reads
//   PLAYBACK_STATE by the protocol's layout (opcodes 3 and 5); TIME frames come through the client.
import { spawn } from "node:child_process";
import { openSync } from "node:fs";
import path from "node:path";
import { withMission, requireNpm, waitFor, check, cli, cliJson, sleep, bins, gatewayUrlFromLog } from "./harness.mjs";
import { openBrowser } from "./browser.mjs";

const { FoxgloveClient } = requireNpm("@foxglove/ws-protocol");
const WebSocket = requireNpm("ws");

function playbackRequest({ play, speed, seekNs, id }) {
  const idBytes = Buffer.from(id, "utf8");
  const b = Buffer.alloc(19 + idBytes.length);
  b.writeUInt8(3, 0);
  b.writeUInt8(play ? 0 : 1, 1);
  b.writeFloatLE(speed, 2);
  b.writeUInt8(seekNs === undefined ? 0 : 1, 6);
  b.writeBigUInt64LE(seekNs ?? 0n, 7);
  b.writeUInt32LE(idBytes.length, 15);
  idBytes.copy(b, 19);
  return b;
}

function parsePlaybackState(b) {
  const idLength = b.readUInt32LE(15);
  return { status: b.readUInt8(1), currentNs: b.readBigUInt64LE(2), speed: b.readFloatLE(10), didSeek: b.readUInt8(14) === 1,
           requestId: b.subarray(19, 19 + idLength).toString("utf8") };
}

function connect(url, protocol) {
  const ws = new WebSocket(url, [protocol]);
  const client = new FoxgloveClient({ ws });
  const c = { ws, client, info: null, channels: null, states: [], times: [], statuses: [], messages: [], subs: new Map() };
  client.on("error", () => {});  // 0.8.0 reports the PLAYBACK_STATE opcode it does not know; read below
  client.on("serverInfo", (info) => { c.info = info; });
  client.on("advertise", (channels) => { c.channels = channels; });
  client.on("status", (s) => c.statuses.push(s));
  client.on("time", ({ timestamp }) => c.times.push({ ns: timestamp, wall: Date.now() }));
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    c.messages.push({ topic: c.subs.get(subscriptionId), ns: timestamp, m: JSON.parse(new TextDecoder().decode(data)) });
  });
  ws.on("message", (data, isBinary) => {  // an ArrayBuffer: the client set binaryType
    const b = Buffer.from(data);
    if (isBinary && b[0] === 5) c.states.push(parsePlaybackState(b));
  });
  c.subscribe = (topic) => c.subs.set(client.subscribe(c.channels.find((ch) => ch.topic === topic).id), topic);
  c.request = (r) => ws.send(playbackRequest(r));
  return c;
}

// The page's figures: its status (mission time, covered cells, coverage) and its table rows.
const pageFigures = (page) => page.evaluate(() => {
  const s = window.swarmtwinDashboard.state.status;
  return { t: Number(document.getElementById("timeline-time").dataset.value), mode: document.getElementById("timeline").dataset.mode,
           coverage: Number(document.getElementById("coverage").dataset.value), covered: s?.covered_cells,
           sources: document.querySelectorAll("#sources tbody tr").length, robots: document.querySelectorAll("#robots tbody tr").length };
});

async function scrub(page, t) {
  await page.$eval("#timeline-slider", (el, value) => { el.value = String(value); el.dispatchEvent(new Event("input")); }, t);
  await page.waitForFunction((value) => document.getElementById("timeline").dataset.mode === "past" &&
                                        Math.abs(Number(document.getElementById("timeline-time").dataset.value) - value) < 1e-6,
                             t, { timeout: 15000 });
  return pageFigures(page);
}

async function settled(polls) {
  let last = null, same = 0;
  return waitFor(async () => {
    const s = await cliJson(["status"]);
    same = last && s.covered_cells === last.covered_cells && s.samples_accepted === last.samples_accepted ? same + 1 : 0;
    last = s;
    await sleep(400);
    return same >= polls && s;
  }, 30000, "the twin's status to settle");
}

await withMission({ realTimeFactor: Number(process.env.GATEWAY_RTF ?? 20), record: true }, 280000, async (mission) => {
  const browser = await openBrowser();
  let served = null;
  try {
    const { page, problems } = browser;
    await page.goto(mission.url, { waitUntil: "load", timeout: 30000 });
    await page.waitForFunction(() => !document.getElementById("timeline").hidden &&
                                      document.getElementById("timeline").dataset.mode === "live" &&
                                      document.getElementById("phase").dataset.phase === "RUNNING", null, { timeout: 60000 });
    check(true, "the page shows the timeline, live, on a mission whose gateway has --history");

    // A pause: the recording then holds a steady twin, which `status --at T` must match.
    await waitFor(async () => (await cliJson(["status"])).coverage_fraction > 0.25, 120000, "a quarter of the map covered");
    await cli(["command", "pause", "--no-wait", "--timeout", "10"]);
    await waitFor(async () => (await cliJson(["robots"])).every((r) => r.state === "PAUSED"), 20000, "every robot PAUSED");
    const paused = await settled(3);
    const t = Math.max(...(await cliJson(["robots"])).map((r) => r.mission_time_s));
    await sleep(1500);  // statuses of the paused twin into the recording (flushed every 0.2 s)
    await cli(["command", "resume", "--no-wait", "--timeout", "10"]);
    await waitFor(async () => (await cliJson(["status"])).covered_cells > paused.covered_cells, 60000, "coverage to rise again");

    const past = await scrub(page, t);
    const at = await cliJson(["status", "--recording", mission.recording, "--at", String(t)]);
    // The fraction is a sum over cells: the live twin adds as it goes, the rebuilt model in another
    // order, so the two agree to rounding (1e-12), the cells exactly.
    const same = (a, b) => Math.abs(a - b) < 1e-12;
    check(past.covered === at.covered_cells && same(past.coverage, at.coverage_fraction) && past.covered === paused.covered_cells,
          `scrubbed to T = ${t.toFixed(1)} s: the page covers ${past.covered} cells (${past.coverage}); status --at T ` +
          `${at.covered_cells} (${at.coverage_fraction}); the paused twin ${paused.covered_cells}`);
    check(past.sources === at.sources_confirmed && past.robots === 4,
          `at T the page lists ${past.sources} sources (status --at T: ${at.sources_confirmed}) and 4 robots`);
    const liveNow = await cliJson(["status"]);
    check(liveNow.covered_cells > past.covered, `the live twin has moved on (${liveNow.covered_cells} cells): the page shows the past`);

    await page.selectOption("#timeline-speed", "10");
    await page.click("#timeline-play");
    await sleep(2000);
    await page.click("#timeline-play");
    const played = await pageFigures(page);
    check(played.t - t > 5 && played.t - t < 60 && played.mode === "past",
          `play at 10x for 2 s moved the page's clock by ${(played.t - t).toFixed(1)} s of mission time`);
    await sleep(1000);
    const still = await pageFigures(page);
    check(still.t === played.t, `paused, the page's clock stays at ${still.t.toFixed(1)} s`);

    await page.click("#timeline-live");
    await page.waitForFunction((cells) => document.getElementById("timeline").dataset.mode === "live" &&
                                          document.getElementById("connection").dataset.state === "connected" &&
                                          window.swarmtwinDashboard.state.status?.covered_cells > cells,
                               past.covered, { timeout: 20000 });
    check(true, "back to live: the page reconnects and shows the live mission");

    await waitFor(async () => ["COMPLETE", "ABORTED"].includes((await cliJson(["status"])).phase), 180000, "the mission to end");
    const end = await settled(3);
    await sleep(1000);
    const recorder = mission.children.find((c) => c.name === "recorder");
    process.kill(-recorder.pid, "SIGTERM");
    await waitFor(() => recorder.exitCode !== null, 15000, "the recorder to close its file");
    check(recorder.exitCode === 0, `the recorder closed the file (exit ${recorder.exitCode})`);

    // ---- the recording alone ------------------------------------------------------------------
    const logPath = path.join(mission.dir, "gateway-recording.log");
    const log = openSync(logPath, "w");
    served = spawn(bins.gateway, ["--recording", mission.recording, "--scenario", mission.scenarioPath, "--listen",
                                  "127.0.0.1:0", "--operator-token-file", mission.tokenFile],
                   { stdio: ["ignore", log, log], detached: true });
    const { url, port } = await gatewayUrlFromLog(logPath, 20000);
    const range = await waitFor(() => fetch(url + "api/timeline").then((r) => r.ok && r.json()), 20000, "the recording's gateway");
    check(range.complete && !range.live && range.end_ns > range.start_ns, `the recording's timeline: ${range.start_s}-${range.end_s} s`);
    const refused = await fetch(url + "api/command/pause", { method: "POST", headers: { Authorization: `Bearer ${mission.token}` } });
    check(refused.status === 409 && (await refused.json()).error.includes("plays a recording"), "commands to a recording are refused (409)");

    await page.goto(url, { waitUntil: "load", timeout: 30000 });
    await page.waitForFunction(() => document.getElementById("timeline").dataset.mode === "past" &&
                                      document.getElementById("timeline-time").dataset.value !== "", null, { timeout: 20000 });
    const last = await pageFigures(page);
    check(last.covered === end.covered_cells, `a recording opens at its end: ${last.covered} cells, the live twin ended with ${end.covered_cells}`);
    const again = await scrub(page, t);
    check(again.covered === at.covered_cells && same(again.coverage, at.coverage_fraction),
          `the recording's page at T = ${t.toFixed(1)} s: ${again.covered} cells = status --at T`);
    check(problems.length === 0, `no page errors: ${problems.join("; ")}`);

    // ---- Foxglove's playback control ----------------------------------------------------------
    const fox = connect(`ws://127.0.0.1:${port}/`, "foxglove.sdk.v1");
    await waitFor(() => fox.info && fox.channels, 10000, "serverInfo and advertise");
    check(fox.ws.protocol === "foxglove.sdk.v1", "the gateway selected foxglove.sdk.v1");
    const stamp = (s) => BigInt(s.sec) * 1000000000n + BigInt(s.nsec);
    check(fox.info.capabilities.includes("playbackControl") && fox.info.capabilities.includes("time") &&
          stamp(fox.info.dataStartTime) === BigInt(range.start_ns) && stamp(fox.info.dataEndTime) === BigInt(range.end_ns),
          `serverInfo: capabilities ${fox.info.capabilities}, the data range ${range.start_ns}..${range.end_ns}`);
    fox.subscribe("swarmtwin/twin/status");
    await sleep(300);
    fox.messages.length = 0;  // the picture at the start, sent on subscribe
    const seekNs = BigInt(range.start_ns) + (BigInt(range.end_ns) - BigInt(range.start_ns)) / 3n;
    fox.request({ play: false, speed: 1, seekNs, id: "seek-1" });
    const seeked = await waitFor(() => fox.states.find((s) => s.requestId === "seek-1"), 5000, "the seek's PLAYBACK_STATE");
    check(seeked.didSeek && seeked.status === 1 && seeked.currentNs === seekNs, `seek: paused at ${seeked.currentNs}, did_seek`);
    const afterSeek = await waitFor(() => fox.messages.find((m) => m.ns <= seekNs), 5000, "the status at the seek");
    check(afterSeek.m.elapsed_s <= range.end_s, `after the seek the status of mission time ${afterSeek.m.elapsed_s} s (log time before the seek)`);

    fox.request({ play: true, speed: 2, id: "play-2x" });
    await waitFor(() => fox.states.find((s) => s.requestId === "play-2x"), 5000, "the play's PLAYBACK_STATE");
    const from = fox.times.length;
    await sleep(2500);
    const ticks = fox.times.slice(from);
    const rate = Number(ticks[ticks.length - 1].ns - ticks[0].ns) / 1e6 / (ticks[ticks.length - 1].wall - ticks[0].wall);
    check(ticks.length > 10 && rate > 1.5 && rate < 2.6, `playing at 2x: TIME advanced ${rate.toFixed(2)}x the wall clock over ${ticks.length} frames`);
    const laterStatuses = fox.messages.filter((m) => m.ns > seekNs);
    check(laterStatuses.length > 0, `statuses after the seek point stream in while playing (${laterStatuses.length})`);

    fox.request({ play: false, speed: 2, id: "pause" });
    const pausedState = await waitFor(() => fox.states.find((s) => s.requestId === "pause"), 5000, "the pause's PLAYBACK_STATE");
    await sleep(800);
    const stopped = fox.times.filter((x) => x.ns > pausedState.currentNs);
    check(pausedState.status === 1 && stopped.length === 0, `paused at ${pausedState.currentNs}: the clock stays`);

    fox.request({ play: true, speed: 0, id: "bad" });
    await waitFor(() => fox.statuses.find((s) => s.level === 2 && s.message.includes("speed")), 5000, "the refusal of speed 0");
    check(!fox.states.find((s) => s.requestId === "bad"), "a request of speed 0 is refused with a status naming the speed");

    const v1 = connect(`ws://127.0.0.1:${port}/`, FoxgloveClient.SUPPORTED_SUBPROTOCOL);
    await waitFor(() => v1.info, 10000, "serverInfo on foxglove.websocket.v1");
    check(!v1.info.capabilities.includes("playbackControl"), `a foxglove.websocket.v1 client is offered ${v1.info.capabilities} (no playback control)`);
    v1.request({ play: true, speed: 1, id: "v1" });
    await waitFor(() => v1.statuses.find((s) => s.level === 2 && s.message.includes("foxglove.sdk.v1")), 5000, "the v1 refusal");
    check(true, "a playback request from a foxglove.websocket.v1 client is refused, naming foxglove.sdk.v1");
    fox.ws.close();
    v1.ws.close();
  } finally {
    await browser.close();
    if (served && served.exitCode === null) {
      process.kill(-served.pid, "SIGTERM");
      await waitFor(() => served.exitCode !== null, 10000, "the recording's gateway to stop").catch(() => {});
    }
  }
});
