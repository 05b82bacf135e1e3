// A twin sharded by region into 2 processes behind the gateway, over real Fast DDS; shard 1 is
// SIGKILLed mid-mission and restarted from its checkpoints. While it is down, within its status
// writer's 4 s liveliness lease (services/dds/qos.cpp) and a bounded wait: the gateway's
// /api/status and `swarmtwin watch --json` name it missing and leave its cells out of the totals;
// shard 0, which watches it (twin/service: shard K watches (K+1) mod M), emits the event
// shard_missing and raises a critical shard_not_heard alarm, each once in /api/events,
// /api/alarms and /metrics. Restarted, it is merged again, shard 0 emits shard_back, and the
// alarm clears (listed until acknowledged).
import path from "node:path";
import { readFileSync, readdirSync } from "node:fs";
import { withMission, check, waitFor, bins } from "./harness.mjs";

const json = async (url) => (await fetch(url)).json();
// The JSON lines `swarmtwin watch --json` wrote to its log so far.
const watchLines = (file) => readFileSync(file, "utf8").split("\n").filter((l) => l.startsWith("{")).map((l) => JSON.parse(l));

await withMission({ shards: 2, realTimeFactor: 5 }, 240000, async (mission) => {
  const status = () => json(mission.url + "api/status");
  const full = await waitFor(async () => {
    const s = await status();
    return s.shard_count === 2 && (s.shards_missing ?? []).length === 0 && s.coverage_fraction > 0.05 && s;
  }, 90000, "both shards merged in /api/status, coverage past 5 %");
  check(true, `both shards merged: ${full.total_cells} cells, coverage ${(100 * full.coverage_fraction).toFixed(1)} %`);
  const watchLog = path.join(mission.dir, "watch.log");
  mission.run("watch", bins.cli, ["watch", "--json"]);
  await waitFor(() => watchLines(watchLog).some((l) => l.shard_count === 2 && l.shards_missing.length === 0), 15000,
                "swarmtwin watch to show both shards");
  // Shard 1 has checkpointed (every 10 s by default): its restart resumes from it.
  await waitFor(() => readdirSync(path.join(mission.dir, "state-1")).some((f) => f.endsWith(".ckpt")), 30000,
                "shard 1's first checkpoint");

  const victim = mission.children.find((c) => c.name === "twin-1");
  process.kill(-victim.pid, "SIGKILL");
  const killedAt = Date.now();

  const down = await waitFor(async () => {
    const s = await status();
    return (s.shards_missing ?? []).join() === "1" && s;
  }, 20000, "/api/status to name shard 1 missing");
  check(down.total_cells < full.total_cells && down.shard_count === 2,
        `/api/status names shard 1 missing ${Date.now() - killedAt} ms after the SIGKILL; its cells are out: ` +
        `${down.total_cells} of ${full.total_cells} cells`);
  await waitFor(() => watchLines(watchLog).some((l) => l.shards_missing.join() === "1"), 10000,
                "swarmtwin watch to name shard 1 missing");
  check(true, "swarmtwin watch --json names shard 1 missing");

  const missingEvent = await waitFor(async () => {
    const body = await json(mission.url + "api/events?kind=shard_missing");
    return body.events.length > 0 && body.events;
  }, 10000, "/api/events to list shard_missing");
  check(missingEvent.length === 1 && missingEvent[0].subject === 1 && missingEvent[0].shard === 0 &&
        missingEvent[0].severity === "critical",
        `one shard_missing event, from shard 0 about shard 1: "${missingEvent[0].message}"`);
  const alarms = async () => (await json(mission.url + "api/alarms")).alarms.filter((a) => a.kind === "shard_not_heard");
  const raised = await waitFor(async () => { const a = await alarms(); return a.length > 0 && a; }, 10000,
                               "/api/alarms to list shard_not_heard");
  check(raised.length === 1 && raised[0].subject === 1 && raised[0].shard === 0 && raised[0].active &&
        raised[0].severity === "critical" && raised[0].alarm_id < 1e9,
        `one critical shard_not_heard alarm ${raised[0].alarm_id} of shard 0, active: "${raised[0].text}"`);
  const metrics = await waitFor(async () => {
    const text = await (await fetch(mission.url + "metrics")).text();
    return /swarmtwin_alarm_active\{kind="shard_not_heard",severity="critical"\} 1\b/.test(text) && text;
  }, 10000, "/metrics to count the shard_not_heard alarm");
  check(Boolean(metrics), "/metrics: swarmtwin_alarm_active{shard_not_heard, critical} 1");

  // Restarted from its checkpoints, as the harness started it.
  mission.run("twin-1-restarted", bins.twin, ["--scenario", mission.scenarioPath, "--mission-id", "1", "--state-dir",
    path.join(mission.dir, "state-1"), "--lease", "60", "--shard", "1/2"]);
  const restartedAt = Date.now();
  const back = await waitFor(async () => {
    const s = await status();
    return (s.shards_missing ?? []).length === 0 && s.total_cells === full.total_cells && s;
  }, 30000, "/api/status to merge shard 1 again");
  check(back.coverage_fraction >= full.coverage_fraction,
        `shard 1 merged again ${Date.now() - restartedAt} ms after its restart: coverage ` +
        `${(100 * back.coverage_fraction).toFixed(1)} % (was ${(100 * full.coverage_fraction).toFixed(1)} % before the kill)`);
  await waitFor(() => {
    const lines = watchLines(watchLog);
    const gone = lines.findIndex((l) => l.shards_missing.join() === "1");
    return gone >= 0 && lines.slice(gone).some((l) => l.shards_missing.length === 0);
  }, 10000, "swarmtwin watch to merge shard 1 again");
  check(true, "swarmtwin watch --json merges shard 1 again after naming it missing");
  const backEvent = await waitFor(async () => {
    const body = await json(mission.url + "api/events?kind=shard_back");
    return body.events.length > 0 && body.events;
  }, 10000, "/api/events to list shard_back");
  check(backEvent.length === 1 && backEvent[0].subject === 1 && backEvent[0].shard === 0,
        `one shard_back event, from shard 0: "${backEvent[0].message}"`);
  const cleared = await waitFor(async () => { const a = await alarms(); return a.length === 1 && !a[0].active && a; }, 10000,
                                "the shard_not_heard alarm to clear");
  check(cleared[0].alarm_id === raised[0].alarm_id && !cleared[0].acknowledged,
        `alarm ${cleared[0].alarm_id} cleared, listed until acknowledged`);
  check((await json(mission.url + "api/events?kind=shard_missing")).events.length === 1,
        "still one shard_missing event in the merged view");
});
