// A benchmark, not a pass/fail test: a whole Scenario I mission (config/scenarios/scenario-1.json,
// one swarmtwin-sim as fast as the CPU allows, or at OPENMCT_BENCH_RTF times real time) recorded, then Open MCT's historical request for
// the whole recording's coverage timed in headless Chromium (openmct.telemetry.request through the
// plugin, 5 repetitions) and /api/telemetry alone from Node. Prints a table.
//   tests/isolated.sh env SWARMTWIN_SOURCE_DIR=$PWD SWARMTWIN_BINARY_DIR=$PWD/build [OPENMCT_BENCH_RTF=5] \
//     node tests/gateway/openmct_bench.mjs
import { withMission, cliJson, waitFor } from "./harness.mjs";
import { openBrowser } from "./browser.mjs";

const realTimeFactor = Number(process.env.OPENMCT_BENCH_RTF || 0);
await withMission({ scenario: "config/scenarios/scenario-1.json", record: true, realTimeFactor }, 900000, async (mission) => {
  const began = Date.now();
  await waitFor(async () => ["COMPLETE", "ABORTED"].includes((await cliJson(["status"])).phase), 800000, "the mission to end");
  const wallS = (Date.now() - began) / 1000;
  await new Promise((r) => setTimeout(r, 3000));  // the recorder's last chunk
  const range = await (await fetch(mission.url + "api/timeline")).json();
  const start = Number(BigInt(range.start_ns) / 1000000n);
  const end = Number(BigInt(range.end_ns) / 1000000n) + 1;
  const node = [];
  let count = 0;
  for (let i = 0; i < 5; ++i) {
    const t0 = performance.now();
    const body = await (await fetch(mission.url + `api/telemetry?key=mission.coverage_fraction&start=${start}&end=${end}`)).json();
    node.push(performance.now() - t0);
    count = body.points.length;
  }
  const browser = await openBrowser();
  let page = [];
  try {
    await browser.page.goto(mission.url + "openmct/", { waitUntil: "load", timeout: 60000 });
    await browser.page.waitForFunction(() => window.swarmtwinReady === true, null, { timeout: 30000 });
    page = await browser.page.evaluate(async ({ start, end }) => {
      const object = await window.openmct.objects.get({ namespace: "swarmtwin", key: "mission.coverage_fraction" });
      const ms = [];
      for (let i = 0; i < 5; ++i) {
        const t0 = performance.now();
        await window.openmct.telemetry.request(object, { start, end });
        ms.push(performance.now() - t0);
      }
      return ms;
    }, { start, end });
  } finally {
    await browser.close();
  }
  const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
  console.log("| mission | statuses (points) | recording messages | /api/telemetry from Node, median of 5 | Open MCT telemetry.request in Chromium, median of 5 (max) |");
  console.log("|---|---|---|---|---|");
  console.log(`| Scenario I, ${range.end_s.toFixed(0)} s mission time (${wallS.toFixed(0)} s wall, real-time factor ${realTimeFactor || "max"}) | ${count} | ${range.messages} | ` +
              `${median(node).toFixed(1)} ms | ${median(page).toFixed(1)} ms (${Math.max(...page).toFixed(1)} ms) |`);
});
