// /metrics and the REST reads against a real mission: promtool accepts the exposition, and its
// numbers and the REST bodies equal what `swarmtwin status/robots/sources --json` print.
import { spawnSync } from "node:child_process";
import { withMission, cliJson, waitFor, check, fail, sleep } from "./harness.mjs";

function parseExposition(text) {
  const samples = new Map();
  for (const line of text.split("\n")) {
    if (!line || line.startsWith("#")) continue;
    const m = line.match(/^([a-zA-Z_:][a-zA-Z0-9_:]*(?:\{[^}]*\})?) (\S+)$/);
    if (!m) fail(`unparsable exposition line: ${line}`);
    samples.set(m[1], Number(m[2]));
  }
  return samples;
}

const twinFields = {
  swarmtwin_coverage_fraction: "coverage_fraction",
  swarmtwin_coverage_threshold: "coverage_threshold",
  swarmtwin_mean_certainty: "mean_certainty",
  swarmtwin_covered_cells: "covered_cells",
  swarmtwin_inspectable_cells: "total_cells",
  swarmtwin_covered_area_square_metres: "covered_area_m2",
  swarmtwin_inspectable_area_square_metres: "total_area_m2",
  swarmtwin_sources_confirmed: "sources_confirmed",
  swarmtwin_robots_alive: "robots_alive",
  swarmtwin_robots_lost: "robots_lost",
  swarmtwin_samples_accepted_total: "samples_accepted",
  swarmtwin_samples_duplicate_total: "samples_duplicate",
  swarmtwin_samples_rejected_total: "samples_rejected",
  swarmtwin_sample_gaps_total: "sample_gaps",
  swarmtwin_checkpoint_failures_total: "checkpoint_failures",
  swarmtwin_states_accepted_total: "states_accepted",
  swarmtwin_states_rejected_total: "states_rejected",
  swarmtwin_reports_accepted_total: "reports_accepted",
  swarmtwin_reports_rejected_total: "reports_rejected",
  swarmtwin_robot_restarts_total: "robot_restarts",
  swarmtwin_records_old_incarnation_total: "records_old_incarnation",
  swarmtwin_dds_samples_lost_total: "dds_samples_lost",
  swarmtwin_dds_samples_rejected_total: "dds_samples_rejected",
  swarmtwin_dds_incompatible_writers_total: "dds_incompatible_writers",
  swarmtwin_mission_elapsed_seconds: "elapsed_s",
};

const same = (a, b) => a === b || Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(a), Math.abs(b));
const twinPart = (m) => JSON.stringify([...m].filter(([k]) => !k.startsWith("swarmtwin_gateway")));

await withMission({}, 240000, async (mission) => {
  const done = await waitFor(async () => {
    const s = await cliJson(["status"]);
    return s.phase === "COMPLETE" && s;
  }, 120000, "phase COMPLETE from swarmtwin status --json");
  check(done.coverage_fraction >= done.coverage_threshold, `the mission completed at coverage ${done.coverage_fraction}`);

  const scrape = async () => {
    const r = await fetch(mission.url + "metrics");
    if (r.status !== 200) fail(`/metrics answered ${r.status}`);
    check(r.headers.get("content-type").startsWith("text/plain; version=0.0.4"), "/metrics has the text exposition content type");
    return r.text();
  };
  // The same moment: the status query lies between two scrapes whose twin numbers are equal.
  let text, samples, status;
  for (let attempt = 0; ; ++attempt) {
    const first = await scrape();
    status = await cliJson(["status"]);
    text = await scrape();
    if (twinPart(parseExposition(first)) === twinPart(parseExposition(text))) break;
    if (attempt >= 20) fail("the twin's numbers kept changing between scrapes");
    await sleep(250);
  }
  samples = parseExposition(text);

  const lint = spawnSync("promtool", ["check", "metrics"], { input: text, encoding: "utf8", timeout: 20000 });
  if (lint.error) fail(`promtool could not run: ${lint.error.message}`);
  check(lint.status === 0, `promtool check metrics accepts /metrics (said: ${(lint.stdout + lint.stderr).trim() || "nothing"})`);

  check(samples.get("swarmtwin_twin_up") === 1, "swarmtwin_twin_up is 1");
  for (const [metric, field] of Object.entries(twinFields)) {
    if (!same(samples.get(metric), status[field])) fail(`${metric} ${samples.get(metric)} != status --json ${field} ${status[field]}`);
  }
  check(true, `${Object.keys(twinFields).length} twin metrics equal swarmtwin status --json`);
  for (const [state, n] of Object.entries(status.robots_by_state)) {
    if (samples.get(`swarmtwin_robots{state="${state}"}`) !== n) fail(`robots in state ${state}: metrics ${samples.get(`swarmtwin_robots{state="${state}"}`)} != ${n}`);
  }
  for (const [reason, n] of Object.entries(status.rejected_by_reason)) {
    if (samples.get(`swarmtwin_records_rejected_total{reason="${reason}"}`) !== n) fail(`rejections for ${reason}: metrics ${samples.get(`swarmtwin_records_rejected_total{reason="${reason}"}`)} != ${n}`);
  }
  check(Object.keys(status.rejected_by_reason).length === 11, "rejections by reason: 11 reasons, equal to status --json");
  check(samples.get('swarmtwin_mission_phase{phase="COMPLETE"}') === 1, "the phase gauge says COMPLETE");
  check(samples.get('swarmtwin_gateway_dds_matched_endpoints{endpoint="reader",topic="swarmtwin/twin/status"}') >= 1,
        "the gateway's status reader matched the twin's writer");
  check(samples.get('swarmtwin_gateway_query_duration_seconds_count{query="STATUS"}') >= 1, "query latency is recorded");
  check(samples.has("swarmtwin_gateway_clients") && samples.has('swarmtwin_gateway_frames_dropped_total{class="tile"}'),
        "the gateway's own client and drop metrics are exposed");

  const get = async (p) => {
    const r = await fetch(mission.url + p);
    if (r.status !== 200) fail(`${p} answered ${r.status}: ${await r.text()}`);
    return r;
  };
  const restStatus = await (await get("api/status")).json();
  const again = await cliJson(["status"]);
  check(JSON.stringify(restStatus) === JSON.stringify(again), "/api/status equals swarmtwin status --json");
  const restRobots = await (await get("api/robots")).json();
  const cliRobots = await cliJson(["robots"]);
  check(restRobots.length === cliRobots.length && restRobots.length === 4, `/api/robots lists the ${cliRobots.length} robots of robots --json`);
  check(JSON.stringify(restRobots.map((r) => [r.robot_id, r.state, r.seq])) === JSON.stringify(cliRobots.map((r) => [r.robot_id, r.state, r.seq])),
        "/api/robots equals swarmtwin robots --json");
  const restSources = await (await get("api/sources")).json();
  check(JSON.stringify(restSources) === JSON.stringify(await cliJson(["sources"])), `/api/sources equals sources --json (${restSources.length} sources)`);
  const map = Buffer.from(await (await get("api/map.ot")).arrayBuffer());
  check(map.subarray(0, 21).toString() === "# Octomap OcTree file", `/api/map.ot is an OctoMap file (${map.length} bytes)`);

  const post = await fetch(mission.url + "api/status", { method: "POST" });
  check(post.status === 405, "POST /api/status is refused with 405");
  const getCommand = await fetch(mission.url + "api/command/abort");
  check(getCommand.status === 405, "GET /api/command/abort is refused with 405 (commands never via GET)");
  check((await cliJson(["status"])).phase === "COMPLETE", "and the mission was not aborted");
});
