// NASA's Open MCT (npm openmct 4.2.0) with swarmtwin's plugin (clients/openmct) in headless
// Chromium, against a real mission: four robots, each its own swarmtwin-sim process, recorded by
// swarmtwin-recorder, the gateway started with --history.
// - The coverage plot over a fixed time range shows the recording's points: the points Open MCT's
//   history request got, and the plot legend's minimum and maximum, equal the statuses the MCAP
//   file holds in that range (read here with @mcap/core and the file's own IDL schema).
// - The mission LAD table's values, paused, equal `swarmtwin status --json`.
// - Robot 2 SIGKILLed: the robot_lost alarm is in Open MCT's fault management; acknowledging it
//   from Open MCT without the operator token is refused (401) and changes nothing; with the token
//   entered in the status bar it is acknowledged; the LAD shows robots_lost past its limit.
// - The twin's event log is an Open MCT telemetry table (robot_lost, alarm_acknowledged).
// - Benchmark: Open MCT's historical request for the whole mission's coverage, timed in the page.
import { readFileSync } from "node:fs";
import { execFile } from "node:child_process";
import { withMission, cliJson, check, waitFor, bins, requireNpm } from "./harness.mjs";
import { openBrowser } from "./browser.mjs";

const { McapStreamReader } = await import(requireNpm.resolve("@mcap/core"));
const { loadDecompressHandlers } = await import(requireNpm.resolve("@mcap/support"));
const { parseIDL } = requireNpm("@foxglove/omgidl-parser");
const { MessageReader } = requireNpm("@foxglove/omgidl-serialization");

const run = (args, timeout = 40000) => new Promise((resolve) => {
  execFile(bins.cli, args, { timeout }, (error, stdout, stderr) => resolve({ code: error ? error.code : 0, stdout, stderr }));
});

/// The statuses of a recording (a live one too: its complete chunks), decoded with its own schema:
/// [{logNs (BigInt), coverage}] in file order.
async function recordedStatuses(file) {
  const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers: await loadDecompressHandlers() });
  reader.append(readFileSync(file));
  const schemas = new Map();
  const channels = new Map();
  const out = [];
  for (let r; (r = reader.nextRecord()); ) {
    if (r.type === "Schema") schemas.set(r.id, new MessageReader(r.name, parseIDL(new TextDecoder().decode(r.data))));
    if (r.type === "Channel") channels.set(r.id, r);
    if (r.type === "Message" && channels.get(r.channelId)?.topic === "swarmtwin/twin/status") {
      const s = schemas.get(channels.get(r.channelId).schemaId).readMessage(r.data);
      out.push({ logNs: r.logTime, coverage: s.coverage_fraction });
    }
  }
  return out;
}

const kOpenMct = (mission, hash) => mission.url + "openmct/" + hash;

await withMission({ startSim: false, lease: 3, record: true }, 280000, async (mission) => {
  const robots = new Map();
  for (const id of [1, 2, 3, 4]) {
    robots.set(id, mission.run(`robot-${id}`, bins.sim, ["--scenario", mission.scenarioPath, "--mission-id", "1",
      "--robot-id", String(id), "--real-time-factor", "5", "--wait-for-twin", "30", "--linger", "600"]));
  }
  await waitFor(async () => (await cliJson(["status"])).robots_alive === 4, 60000, "four robots alive");
  const range = await waitFor(async () => {
    const t = await (await fetch(mission.url + "api/timeline")).json();
    return t.recording && BigInt(t.end_ns) - BigInt(t.start_ns) > 10_000_000_000n && t;
  }, 60000, "a recording of 10 s");
  check(true, `four robots alive; the recording spans ${(Number(BigInt(range.end_ns) - BigInt(range.start_ns)) / 1e9).toFixed(1)} s`);

  const browser = await openBrowser();
  try {
    const { page, problems } = browser;
    // A new page load each time: Open MCT reads the time conductor's URL parameters when it starts.
    const gotoObject = async (key, query = "") => {
      await page.goto("about:blank");
      await page.goto(kOpenMct(mission, `#/browse/swarmtwin:root/swarmtwin:${key}${query}`), { waitUntil: "load", timeout: 60000 });
      await page.waitForFunction(() => window.swarmtwinReady === true, null, { timeout: 30000 });
    };

    // --- the dictionary
    await page.goto(kOpenMct(mission, ""), { waitUntil: "load", timeout: 60000 });
    await page.waitForSelector('.c-tree__item:has-text("swarmtwin mission")', { timeout: 30000 });
    check(true, "Open MCT starts with the plugin: its tree holds the root 'swarmtwin mission'");

    // --- the coverage plot over a fixed range in the recording's middle
    const startMs = Number(BigInt(range.start_ns) / 1000000n) + 2000;
    const endMs = startMs + 6000;
    await gotoObject("mission.coverage-plot", `?tc.mode=fixed&tc.startBound=${startMs}&tc.endBound=${endMs}&tc.timeSystem=utc&view=plot-overlay`);
    const got = await page.waitForFunction(({ startMs, endMs }) => (window.swarmtwinHistory || []).find(
      (h) => h.key === "mission.coverage_fraction" && !h.latest && h.start === startMs && h.end === endMs), { startMs, endMs },
      { timeout: 30000 }).then((h) => h.jsonValue());
    const recorded = (await recordedStatuses(mission.recording))
      .filter((s) => s.logNs >= BigInt(startMs) * 1000000n && s.logNs <= BigInt(endMs) * 1000000n + 999999n);
    check(recorded.length > 5 && got.count === recorded.length,
          `the plot's history request for [${startMs}, ${endMs}] got ${got.count} points; the MCAP file holds ${recorded.length} statuses there`);
    const worst = Math.max(...recorded.map((s, i) => Math.abs(Number(s.logNs) / 1e6 - got.points[i].utc)));
    check(recorded.every((s, i) => s.coverage === got.points[i].value) && worst <= 1,
          `each point's coverage equals the recorded status's, and its time the recorded log time (within ${worst.toFixed(3)} ms)`);
    // The legend shows the point nearest the cursor and the series' minimum and maximum: the
    // cursor at five places across the plot, each point shown must be a recorded status.
    const values = recorded.map((s) => s.coverage);
    const [min, max] = [Math.min(...values), Math.max(...values)];
    const area = await page.locator("canvas.js-overlay-canvas").boundingBox();
    const shown = [];
    for (const f of [0.1, 0.3, 0.5, 0.7, 0.9]) {
      await page.mouse.move(area.x + area.width * f, area.y + area.height / 2);
      const cells = await page.waitForFunction(() => {
        const c = [...document.querySelectorAll("tr.plot-legend-item .plot-series-value")].map((e) => e.textContent.trim());
        return c.length === 5 && c[0] !== "" && c[3] !== "" && c;
      }, null, { timeout: 10000 }).then((h) => h.jsonValue()).catch(async (e) => {
        await page.screenshot({ path: `${process.env.GATEWAY_ARTIFACT_DIR || "/tmp"}/openmct-plot.png` });
        throw e;
      });
      shown.push(cells);
    }
    await page.screenshot({ path: `${process.env.GATEWAY_ARTIFACT_DIR || "/tmp"}/openmct-plot.png` });
    const onRecording = shown.every(([ts, value]) => {
      const t = Date.parse(ts.replace(" ", "T"));
      return recorded.some((s) => s.coverage === Number(value) && Math.abs(Number(s.logNs) / 1e6 - t) <= 1);
    });
    check(onRecording && new Set(shown.map((c) => c[0])).size >= 3,
          `the plot's cursor at five places shows recorded points: ${shown.map((c) => `${c[0].slice(11)} ${Number(c[1]).toFixed(4)}`).join(", ")}`);
    check(shown.every((c) => Number(c[3]) === min && Number(c[4]) === max),
          `the plot's legend shows the range's minimum ${shown[0][3]} and maximum ${shown[0][4]} (recording: ${min}, ${max})`);

    // --- the LAD table against swarmtwin status --json, the mission paused (steady figures)
    const pause = await run(["command", "pause", "--json"]);
    check(pause.code === 0, `command pause completes (exit ${pause.code})`);
    await gotoObject("mission.lad");
    const fields = ["coverage_fraction", "sources_confirmed", "robots_alive", "robots_lost", "samples_accepted", "samples_rejected"];
    const names = { coverage_fraction: "Coverage fraction", sources_confirmed: "Sources confirmed", robots_alive: "Robots alive",
                    robots_lost: "Robots lost", samples_accepted: "Samples accepted", samples_rejected: "Rejected records", phase: "Phase" };
    const ladRows = () => page.$$eval("tr.js-lad-table__body__row", (rows) => Object.fromEntries(rows.map((r) => [
      r.querySelector('[aria-label="lad name"]')?.textContent.trim(), r.querySelector('[aria-label="lad value"]')?.textContent.trim()])));
    let lad, status;
    await waitFor(async () => {
      lad = await ladRows();
      status = await cliJson(["status"]);
      return lad[names.phase] === status.phase && fields.every((f) => Number(lad[names[f]]) === status[f]);
    }, 20000, "the LAD table's values to equal swarmtwin status --json").catch(() => {});
    check(lad[names.phase] === "PAUSED" && lad[names.phase] === status.phase && fields.every((f) => Number(lad[names[f]]) === status[f]),
          `the LAD table equals swarmtwin status --json: ${fields.map((f) => `${f} ${lad[names[f]]}`).join(", ")}, phase ${lad[names.phase]}`);
    const resume = await run(["command", "resume", "--json"]);
    check(resume.code === 0, `command resume completes (exit ${resume.code})`);

    // --- robot 2 SIGKILLed: its LOST alarm in Open MCT's fault management
    process.kill(-robots.get(2).pid, "SIGKILL");
    const alarm = await waitFor(async () => (await cliJson(["alarms"])).find((a) => a.kind === "robot_lost" && a.subject === 2),
                                30000, "a robot_lost alarm for robot 2");
    await page.goto("about:blank");
    await page.goto(kOpenMct(mission, "#/browse/faults.taxonomy:faultManagement.view"), { waitUntil: "load", timeout: 60000 });
    const item = page.locator('[role="listitem"].c-fault-mgmt__list', { hasText: "/swarmtwin/robot_lost/2" });
    await item.waitFor({ timeout: 20000 });
    check(await item.locator(".is-severity-critical").count() === 1 && /is-unacknowledged/.test(await item.getAttribute("class")),
          `Open MCT's fault management lists alarm ${alarm.alarm_id} (/swarmtwin/robot_lost/2) as critical and unacknowledged`);
    const acknowledge = async () => {
      await item.locator('input[type="checkbox"]').check();
      await page.click('button[aria-label="Acknowledge selected faults"]');
      await page.click('button[aria-label="Save"]');
      return page.waitForFunction(() => window.swarmtwinLastAlarmAction, null, { timeout: 10000 }).then((h) => h.jsonValue());
    };
    const refused = await acknowledge();
    check(refused.status === 401 && /need Authorization: Bearer/.test(refused.error),
          `acknowledged from Open MCT without the token: refused (${refused.status}: ${refused.error})`);
    check(!(await cliJson(["alarms"])).find((a) => a.alarm_id === alarm.alarm_id).acknowledged, "and the alarm stays unacknowledged");
    await page.evaluate(() => { window.swarmtwinLastAlarmAction = undefined; });
    await page.fill("#swarmtwin-token", mission.token);
    await page.dispatchEvent("#swarmtwin-token", "change");
    check(await page.evaluate(() => sessionStorage.getItem("swarmtwin.operatorToken")) === mission.token &&
          await page.evaluate(() => localStorage.length === 0 || !Object.values(localStorage).some((v) => v.includes(window.sessionStorage.getItem("swarmtwin.operatorToken")))),
          "the token entered in Open MCT's status bar is kept in sessionStorage, not localStorage");
    const accepted = await acknowledge();
    check(accepted.ok && accepted.status === 200, `acknowledged from Open MCT with the token: ${accepted.status}`);
    const acked = await waitFor(async () => (await cliJson(["alarms"])).find((a) => a.alarm_id === alarm.alarm_id && a.acknowledged),
                                10000, "the alarm to be acknowledged");
    check(acked.acknowledged_by === "Open MCT operator", `swarmtwin alarms lists it acknowledged by '${acked.acknowledged_by}'`);
    await page.waitForFunction(() => document.querySelector('[role="listitem"].c-fault-mgmt__list.is-acknowledged'), null, { timeout: 10000 });
    check(true, "Open MCT shows the fault acknowledged");
    await page.evaluate(() => { window.swarmtwinLastAlarmAction = undefined; });
    await item.locator('input[type="checkbox"]').check();
    await page.click('button[aria-label="Shelve selected faults"]');
    await page.click('button[aria-label="Save"]');
    const shelveAction = await page.waitForFunction(() => window.swarmtwinLastAlarmAction, null, { timeout: 10000 }).then((h) => h.jsonValue());
    const shelved = await waitFor(async () => (await cliJson(["alarms"])).find((a) => a.alarm_id === alarm.alarm_id && a.shelved),
                                  10000, "the alarm to be shelved");
    check(shelveAction.action === "shelve" && shelveAction.status === 200 && shelved.shelved_until,
          `shelved from Open MCT with the token: swarmtwin alarms lists it shelved until ${shelved.shelved_until}`);
    await item.waitFor({ state: "detached", timeout: 10000 });
    check(true, "and Open MCT's standard view no longer lists it (its Shelved filter does)");

    // --- the event log as an Open MCT telemetry table
    await gotoObject("mission.events");  // its default view: every value is a string
    await page.waitForSelector('[aria-label="kind table cell robot_lost"]', { timeout: 20000 }).catch(async (e) => {
      await page.screenshot({ path: `${process.env.GATEWAY_ARTIFACT_DIR || "/tmp"}/openmct-events.png` });
      console.error(problems.join("\n"));
      console.error((await page.evaluate(() => document.querySelector(".c-telemetry-table")?.outerHTML))?.slice(0, 3000));
      throw e;
    });
    await page.waitForSelector('[aria-label="kind table cell alarm_acknowledged"]', { timeout: 20000 });
    check(true, "the Events table lists robot 2's robot_lost and the acknowledgement");

    // --- the limit: robots_lost > 0 is critical in the LAD
    await gotoObject("mission.lad");
    const lost = await page.waitForFunction(() => {
      const row = [...document.querySelectorAll("tr.js-lad-table__body__row")]
        .find((r) => r.querySelector('[aria-label="lad name"]')?.textContent.trim() === "Robots lost");
      const cell = row?.querySelector('[aria-label="lad value"]');
      return cell && Number(cell.textContent) > 0 && cell.className;
    }, null, { timeout: 20000 }).then((h) => h.jsonValue());
    check(/is-limit--red/.test(lost), `the LAD's robots_lost cell is past its critical limit (class "${lost}")`);

    // --- benchmark: the whole mission's coverage through Open MCT's telemetry API
    const whole = await (await fetch(mission.url + "api/timeline")).json();
    const bench = await page.evaluate(async ({ start, end }) => {
      const object = await window.openmct.objects.get({ namespace: "swarmtwin", key: "mission.coverage_fraction" });
      const began = performance.now();
      const points = await window.openmct.telemetry.request(object, { start, end });
      return { ms: performance.now() - began, count: points.length };
    }, { start: Number(BigInt(whole.start_ns) / 1000000n), end: Number(BigInt(whole.end_ns) / 1000000n) + 1 });
    console.log(`BENCHMARK openmct_history_whole_mission_coverage points=${bench.count} ms=${bench.ms.toFixed(1)} ` +
                `mission_s=${whole.end_s.toFixed(1)}`);
    check(bench.count > 0 && bench.ms < 1000, `Open MCT's history request for the whole mission's coverage: ${bench.count} points in ${bench.ms.toFixed(1)} ms`);

    // The refused acknowledgement's 401 is expected. So is one aborted request per page load for
    // Open MCT's search worker: it is a SharedWorker, whose script the worker fetches itself, and
    // Chromium reports the page's own request for it as aborted.
    const unexpected = problems.filter((p) => !p.includes("status of 401") && !p.includes("refused (401)") &&
                                              !/^request failed: \S+\/inMemorySearchWorker\.js net::ERR_ABORTED$/.test(p));
    check(unexpected.length === 0, `no page errors${unexpected.length ? ": " + unexpected.join("; ") : ""}`);
  } finally {
    await browser.close();
  }
});
