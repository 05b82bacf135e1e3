// The dashboard page in a real headless Chromium while a short mission runs (twin + simulator +
// gateway over real Fast DDS in this test's private network namespace): the page reaches phase
// COMPLETE, shows coverage >= threshold and the CLI's numbers of sources and robots, its WebGL
// canvas drew the surface, its 2D heat map is pixel for pixel the tiles of `swarmtwin map show`,
// and a screenshot is saved as a test artefact. With GATEWAY_SHARDS=M the twin is sharded by
// region into M processes: the page shows one mission (the gateway merges the shards' statuses
// and tiles, the CLI its queries' answers and the tiles it reads) and says how many shards. At the
// end the twin (or a shard) is killed: the page names it silent and keeps its cells.
import path from "node:path";
import { withMission, cliJson, check, fail } from "./harness.mjs";
import { openBrowser, webglCoverage } from "./browser.mjs";

const artefacts = process.env.GATEWAY_ARTIFACT_DIR ?? ".";
const scenario = process.env.GATEWAY_SCENARIO ?? "config/scenarios/scenario-1-short.json";
const rtf = Number(process.env.GATEWAY_RTF ?? 40);
const shards = Number(process.env.GATEWAY_SHARDS ?? 1);

await withMission({ scenario, realTimeFactor: rtf, shards }, 280000, async (mission) => {
  const browser = await openBrowser();
  try {
    const { page, problems } = browser;
    await page.goto(mission.url, { waitUntil: "load", timeout: 30000 });
    await page.waitForFunction(() => document.getElementById("connection").dataset.state === "connected", null, { timeout: 20000 });
    check(true, "the page connected over the Foxglove WebSocket protocol");
    const running = await page.evaluate(() => document.getElementById("phase").dataset.phase);
    console.log(`page phase on load: ${running}`);
    await page.waitForFunction(() => document.getElementById("phase").dataset.phase === "COMPLETE", null, { timeout: 240000 });
    check(true, "the page shows phase COMPLETE");
    const status = await cliJson(["status"]);
    const sources = await cliJson(["sources"]);
    const robots = await cliJson(["robots"]);
    await page.waitForFunction((n) => document.querySelectorAll("#sources tbody tr").length === n &&
                                      document.querySelectorAll("#robots tbody tr").length > 0, sources.length, { timeout: 10000 });
    const dom = await page.evaluate(() => ({
      coverage: Number(document.getElementById("coverage").dataset.value),
      threshold: Number(document.getElementById("threshold").dataset.value),
      coverageText: document.getElementById("coverage").textContent,
      sourcesCount: Number(document.getElementById("sources-count").textContent),
      sourceRows: document.querySelectorAll("#sources tbody tr").length,
      robotsCount: Number(document.getElementById("robots-count").textContent),
      robotRows: document.querySelectorAll("#robots tbody tr").length,
      historyPoints: window.swarmtwinDashboard.state.history[0].length,
    }));
    check(dom.coverage >= dom.threshold && dom.threshold === status.coverage_threshold,
          `the page shows coverage ${dom.coverageText} >= threshold ${dom.threshold}`);
    check(dom.coverage === status.coverage_fraction, "the page's coverage equals swarmtwin status --json");
    check(dom.sourcesCount === sources.length && dom.sourceRows === sources.length,
          `the page shows ${dom.sourceRows} sources, as swarmtwin sources (${sources.length})`);
    check(dom.robotsCount === robots.length && dom.robotRows === robots.length,
          `the page shows ${dom.robotRows} robots, as swarmtwin robots (${robots.length})`);
    check(dom.historyPoints >= 2, `the coverage chart has ${dom.historyPoints} points`);
    await page.waitForTimeout(500);  // a few more animation frames
    const gl = await webglCoverage(page);
    if (gl.error) fail(gl.error);
    check(gl.drawn > 0.05 && gl.colours >= 4,
          `the WebGL canvas (${gl.width}x${gl.height}) drew a frame: ${(100 * gl.drawn).toFixed(1)} % of pixels, ${gl.colours} colours`);
    const heat = await page.evaluate(() => {
      const c = document.getElementById("heatmap");
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let painted = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0) ++painted;
      return painted / (d.length / 4);
    });
    check(heat > 0.5, `the 2D heat map is painted (${(100 * heat).toFixed(0)} % of its canvas)`);
    // Pixel for pixel the tiles the CLI reads (the twin publishes changed tiles every 250 ms).
    await page.waitForTimeout(1000);
    const raster = await cliJson(["map", "show"]);
    const differing = await page.evaluate((r) => {
      // The CLI trims trailing rows and columns without a cell: there the page shows no cell.
      const h = window.swarmtwinDashboard.ui.heatmap;
      if (h.pixelsU < r.nu || h.pixelsV < r.nv) return `page raster ${h.pixelsU}x${h.pixelsV}, CLI ${r.nu}x${r.nv}`;
      let n = 0;
      for (let v = 0; v < h.pixelsV; ++v) for (let u = 0; u < h.pixelsU; ++u) {
        const value = u < r.nu && v < r.nv ? r.values[v * r.nu + u] : null;
        const rgb = value === null ? h.noCell : h.levels[Math.round(value * 250)];
        const at = ((h.pixelsV - 1 - v) * h.pixelsU + u) * 4;
        if (h.image.data[at] !== rgb[0] || h.image.data[at + 1] !== rgb[1] || h.image.data[at + 2] !== rgb[2]) ++n;
      }
      return n;
    }, raster);
    check(differing === 0, `the heat map equals swarmtwin map show pixel for pixel (${differing} differ)`);
    if (shards > 1) {
      const shown = await page.evaluate(() => ({ hidden: document.getElementById("shards").hidden,
        text: document.getElementById("shards").textContent, missing: document.getElementById("shards").dataset.missing }));
      check(!shown.hidden && shown.text === `${shards} shards` && shown.missing === "0" && status.shard_count === shards,
            `the page shows "${shown.text}" and no shard missing`);
    }
    const shot = path.join(artefacts, `dashboard-${path.basename(scenario, ".json")}.png`);
    await page.screenshot({ path: shot, fullPage: true });
    console.log(`screenshot: ${shot}`);
    check(problems.length === 0, `no page errors, console errors or failed requests${problems.length ? ": " + problems.join("; ") : ""}`);
    // The twin (of a sharded twin, its last shard) stops: no status arrives from it any more.
    // Within the 5 s silence window and the gateway's 1 s poll the page names it silent, and
    // keeps its cells: the coverage stays as it was.
    const before = await page.evaluate(() => Number(document.getElementById("coverage").dataset.value));
    const victim = mission.children.find((c) => c.name === (shards > 1 ? `twin-${shards - 1}` : "twin"));
    process.kill(-victim.pid, "SIGKILL");
    await page.waitForFunction(() => document.getElementById("shards").dataset.silent === "1", null, { timeout: 20000 });
    const silent = await page.evaluate(() => ({ hidden: document.getElementById("shards").hidden,
      text: document.getElementById("shards").textContent,
      coverage: Number(document.getElementById("coverage").dataset.value) }));
    const expected = shards > 1 ? `${shards} shards, ${shards - 1} silent (no status for more than 5 s): cells as last reported`
      : "the twin is silent (no status for more than 5 s): figures as last reported";
    check(!silent.hidden && silent.text === expected, `a stopped twin: the page shows "${silent.text}"`);
    check(silent.coverage === before, `its cells stay counted (coverage ${silent.coverage}, was ${before})`);
  } finally {
    await browser.close();
  }
});
