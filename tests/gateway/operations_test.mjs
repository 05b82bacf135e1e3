// Events, alarms and verified commands of a scripted mission, end to end over real processes: four
// robots, each its own swarmtwin-sim process. A pause with every robot live completes every stage;
// a repeated resume is refused naming the stage and reason; robot 2 is SIGKILLed and the pause
// sent right after times out at the acknowledgement naming robot 2. The twin raises a critical
// robot_lost alarm naming robot 2; it shows in `swarmtwin alarms`, `swarmtwin events`,
// /api/events, /api/alarms, /metrics (swarmtwin_alarm_active) and the page's panels; the
// acknowledgement is refused without the operator token and recorded with it, naming who; an
// unknown alarm id is refused naming the listed ones; the recording holds the event topic. The
// commands are Foxglove services too: @foxglove/ws-protocol's client calls resume without the
// token (a serviceCallFailure) and with it (the response names the phase).
import { execFile } from "node:child_process";
import { withMission, cliJson, check, waitFor, bins, requireNpm } from "./harness.mjs";
import { openBrowser } from "./browser.mjs";

// The CLI's exit code, stdout and stderr, whatever the code.
const run = (args, timeout = 15000) => new Promise((resolve) => {
  execFile(bins.cli, args, { timeout }, (error, stdout, stderr) =>
    resolve({ code: error ? error.code : 0, stdout, stderr }));
});

await withMission({ startSim: false, lease: 3, record: true }, 240000, async (mission) => {
  const robots = new Map();
  for (const id of [1, 2, 3, 4]) {
    robots.set(id, mission.run(`robot-${id}`, bins.sim, ["--scenario", mission.scenarioPath, "--mission-id", "1",
      "--robot-id", String(id), "--real-time-factor", "5", "--wait-for-twin", "30", "--linger", "600"]));
  }
  await waitFor(async () => (await cliJson(["status"])).robots_alive === 4, 60000, "four robots alive");
  check(true, "four robot processes are alive in the twin");

  // A pause with every robot live: received, authorized, applied, acknowledged by all 4, complete.
  const pause = await run(["command", "pause", "--json", "--as", "alice"], 40000);
  const paused = JSON.parse(pause.stdout);
  check(pause.code === 0 && paused.outcome === "complete", `command pause completes (exit ${pause.code}): ${paused.outcome}`);
  const p0 = paused.progress[0];
  check(p0.stages.map((s) => s.stage).join() === "received,authorized,applied,acknowledged,complete" &&
        p0.robots_expected === 4 && p0.robots_acknowledged === 4 && p0.issued_by === "alice",
        `its stages: ${p0.stages.map((s) => s.stage).join(" -> ")}, acknowledged by ${p0.robots_acknowledged}/4 robots, issued by ${p0.issued_by}`);
  const ns = p0.stages.map((s) => BigInt(s.wall_time_ns));
  check(ns.every((t, i) => i === 0 || t >= ns[i - 1]), "the stage times run forward");
  check((await cliJson(["robots"])).every((r) => r.state === "PAUSED"), "every robot shows PAUSED");
  const text = await run(["command", "resume", "--as", "alice"], 40000);
  check(text.code === 0 && /acknowledged\s+\+[\d.]+ s/.test(text.stdout) && /resume: complete/.test(text.stdout),
        "command resume prints each stage as it passes and completes");
  const again = await run(["command", "resume", "--timeout", "5"]);
  check(again.code === 1 && /the mission is RUNNING; resume applies to PAUSED/.test(again.stderr),
        `a repeated resume is refused: ${again.stderr.trim()}`);
  const history = await cliJson(["commands"]);
  check(history[0].command === "resume" && history[0].outcome === "failed" && history[0].failed_stage === "applied" &&
        /applies to PAUSED/.test(history[0].reason), "swarmtwin commands lists it as failed at the applied stage, with the reason");
  const apiCommands = await waitFor(async () => {
    const body = await (await fetch(mission.url + "api/commands")).json();
    return body.commands.length >= 3 && body;
  }, 10000, "/api/commands to list the three commands");
  check(apiCommands.commands.some((c) => c.command === "pause" && c.outcome === "complete"), "/api/commands has the completed pause");

  process.kill(-robots.get(2).pid, "SIGKILL");
  const lostAt = Date.now();
  // Sent before the lease runs out: robot 2 is expected and never shows PAUSED.
  const stalled = await run(["command", "pause", "--json"], 40000);
  const stalledJson = JSON.parse(stalled.stdout);
  const p1 = stalledJson.progress[0];
  check(stalled.code === 1 && stalledJson.outcome === "timed_out" && p1.failed_stage === "acknowledged" &&
        p1.waiting_for.join() === "2" && /robot\(s\) 2 did not acknowledge within 15 s \(LOST: 2\)/.test(p1.reason),
        `a pause right after robot 2 was SIGKILLed times out at the acknowledgement naming it: ${p1.reason}`);
  const alarm = await waitFor(async () => (await cliJson(["alarms"])).find((a) => a.kind === "robot_lost" && a.subject === 2),
                              20000, "a robot_lost alarm for robot 2");
  check(alarm.severity === "critical" && alarm.active && !alarm.acknowledged,
        `swarmtwin alarms: robot 2 LOST is a critical, active, unacknowledged alarm ${alarm.alarm_id} (${Date.now() - lostAt} ms after SIGKILL, lease 3 s)`);
  check((await cliJson(["alarms"])).filter((a) => a.kind === "robot_lost").length === 1, "only robot 2 is LOST");

  const events = await cliJson(["events"]);
  const lost = events.find((e) => e.kind === "robot_lost" && e.subject === 2);
  check(lost && lost.severity === "critical" && lost.mission_time_s > 0 && /^\d+$/.test(lost.wall_time_ns),
        `swarmtwin events: robot_lost for robot 2 at mission time ${lost?.mission_time_s} s, ${lost?.wall_time}`);
  check(Math.abs(Number(BigInt(lost.wall_time_ns) / 1000000n) - lostAt) < 10000, "its wall time is within 10 s of the SIGKILL");
  const critical = await cliJson(["events", "--severity", "critical"]);
  check(critical.length > 0 && critical.every((e) => e.severity === "critical"), "events --severity critical shows only critical events");
  const badSeverity = await run(["events", "--severity", "loud", "--timeout", "5"]);
  check(badSeverity.code === 2 && /expected info, watch, warning or critical/.test(badSeverity.stderr),
        "events --severity loud is a usage error naming the valid severities");

  const api = await waitFor(async () => {
    const body = await (await fetch(mission.url + "api/events?kind=robot_lost")).json();
    return body.events.find((e) => e.subject === 2) && body;
  }, 10000, "/api/events to list robot 2's robot_lost");
  check(api.events.every((e) => e.kind === "robot_lost"), "/api/events?kind=robot_lost lists robot 2's loss and nothing else");
  const metrics = await waitFor(async () => {
    const text = await (await fetch(mission.url + "metrics")).text();
    return /swarmtwin_alarm_active\{kind="robot_lost",severity="critical"\} 1\b/.test(text) && text;
  }, 10000, "/metrics to count the active robot_lost alarm");
  check(/swarmtwin_alarms_unacknowledged 1\b/.test(metrics), "/metrics: swarmtwin_alarm_active{robot_lost, critical} 1 and one unacknowledged alarm");

  const browser = await openBrowser();
  try {
    const { page, problems } = browser;
    await page.goto(mission.url, { waitUntil: "load", timeout: 30000 });
    await page.waitForSelector(`#alarms tbody tr[data-alarm-id="${alarm.alarm_id}"][data-kind="robot_lost"]`, { timeout: 20000 });
    await page.waitForSelector('#events tbody tr[data-kind="robot_lost"]', { timeout: 20000 });
    check(true, "the page lists the alarm and the robot_lost event");
    await page.waitForSelector('#command-log tbody tr[data-outcome="timed_out"]', { timeout: 10000 });
    check(true, "the page's command log shows the timed-out pause");
    await page.selectOption("#events-severity", "critical");
    const shown = await page.$$eval("#events tbody tr", (rows) => rows.map((r) => r.className));
    check(shown.length > 0 && shown.every((c) => c.includes("severity-critical")), "the page's severity filter shows only critical events");

    const bare = await fetch(mission.url + `api/alarms/${alarm.alarm_id}/ack`, { method: "POST" });
    check(bare.status === 401, "an acknowledgement without the operator token is refused (401)");
    check(!(await cliJson(["alarms"])).find((a) => a.alarm_id === alarm.alarm_id).acknowledged, "and changes nothing");

    await page.fill("#token", mission.token);
    await page.click(`#alarms button[data-action="ack"][data-alarm="${alarm.alarm_id}"]`);
    await page.waitForFunction(() => document.getElementById("alarm-result").dataset.result === "ok", null, { timeout: 10000 });
    const acked = await waitFor(async () => (await cliJson(["alarms"])).find((a) => a.alarm_id === alarm.alarm_id && a.acknowledged),
                                10000, "the alarm to be acknowledged");
    check(acked.acknowledged_by === "dashboard operator" && acked.active,
          "acknowledged from the page with the token: listed as acknowledged by 'dashboard operator', still active (robot 2 is still LOST)");
    const ackEvent = (await cliJson(["events"])).find((e) => e.kind === "alarm_acknowledged" && e.subject === alarm.alarm_id);
    check(ackEvent && ackEvent.message.includes("acknowledged by dashboard operator"), `the event log names who: "${ackEvent?.message}"`);
    check(problems.filter((p) => !p.includes("status of 401")).length === 0, `no page errors${problems.length ? ": " + problems.join("; ") : ""}`);
  } finally {
    await browser.close();
  }

  const unknown = await run(["alarms", "ack", "999999", "--timeout", "5"]);
  check(unknown.code === 1 && /alarm 999999 is not listed; listed alarms: \d+/.test(unknown.stderr),
        `swarmtwin alarms ack 999999 fails naming the listed alarms: ${unknown.stderr?.trim()}`);
  const shelved = await cliJson(["alarms", "shelve", String(alarm.alarm_id), "--as", "alice"]);
  check(shelved.shelved && shelved.shelved_until, "swarmtwin alarms shelve ID --as alice shelves it");

  const recording = JSON.parse((await run(["recording", mission.recording, "--json"])).stdout);
  check(recording.topics["swarmtwin/twin/event"] > 0 && recording.topics["swarmtwin/twin/alarms"] > 0,
        `the recording holds the events (${recording.topics["swarmtwin/twin/event"]}) and alarm lists (${recording.topics["swarmtwin/twin/alarms"]})`);

  const { FoxgloveClient } = requireNpm("@foxglove/ws-protocol");
  const WebSocket = requireNpm("ws");
  const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${mission.port}/`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const seen = { info: null, services: null, responses: [], failures: [] };
  client.on("serverInfo", (info) => { seen.info = info; });
  client.on("advertiseServices", (services) => { seen.services = services; });
  client.on("serviceCallResponse", (r) => seen.responses.push(r));
  client.on("serviceCallFailure", (f) => seen.failures.push(f));
  await waitFor(() => seen.info && seen.services, 10000, "serverInfo and advertiseServices");
  const resumeService = seen.services.find((s) => s.name === "/swarmtwin/mission/resume");
  check(seen.info.capabilities.includes("services") && resumeService && resumeService.request.encoding === "json",
        `the gateway advertises ${seen.services.map((s) => s.name).join(", ")} as services`);
  const call = (callId, payload) => client.sendServiceCallRequest({ serviceId: resumeService.id, callId, encoding: "json",
                                                                     data: new TextEncoder().encode(JSON.stringify(payload)) });
  call(1, {});
  await waitFor(() => seen.failures.length === 1, 10000, "a serviceCallFailure for the call without the token");
  check(seen.failures[0].callId === 1 && /token/.test(seen.failures[0].message) && (await cliJson(["status"])).phase === "PAUSED",
        `a resume call without the token fails ("${seen.failures[0].message}") and the mission stays PAUSED`);
  call(2, { token: mission.token });
  await waitFor(() => seen.responses.length === 1, 20000, "the resume call's response");
  const answer = JSON.parse(new TextDecoder().decode(seen.responses[0].data));
  check(seen.responses[0].callId === 2 && answer.command === "resume" && answer.phase === "RUNNING",
        `with the token it answers ${JSON.stringify(answer)}`);
  client.close();
});
