// The dashboard page in a real headless Chromium while a short mission runs (twin + simulator +
// gateway over real Fast DDS in this test's private network namespace): the page reaches phase
// COMPLETE, shows coverage >= threshold and the CLI's numbers of sources and robots, its WebGL
// canvas drew the surface, its rendered 2D heat map is pixel for pixel the tiles of `swarmtwin map show`,
// and a screenshot is saved as a test artefact. With GATEWAY_SHARDS=M the twin is sharded by
// region into M processes: the page shows one mission (the gateway merges the shards' statuses
// and tiles, the CLI its queries' answers and the tiles it reads) and says how many shards. At the
// end the twin (or a shard) is killed: an unsharded twin is named silent and keeps its figures; a
// shard, whose status writer's liveliness runs out, is named missing and its cells leave the totals.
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
    // Pixel for pixel the tiles the CLI reads (the twin publishes changed tiles every 250 ms), read
    // from the rendered 2D canvas, each cell's colour from the colour map the gateway publishes
    // (/api/scene), not from the page's own palette or in-memory raster.
    await page.waitForTimeout(1000);
    const raster = await cliJson(["map", "show"]);
    const colourMap = (await (await fetch(mission.url + "api/scene")).json()).colour_map;
    const drawn = await page.evaluate(async ({ r, colours }) => {
      const dash = window.swarmtwinDashboard;
      dash.ui.dirty = true;  // one more render, then read it before anything else can draw
      await new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)));
      const h = dash.ui.heatmap, canvas = document.getElementById("heatmap");
      if (h.pixelsU < r.nu || h.pixelsV < r.nv) return { error: `page raster ${h.pixelsU}x${h.pixelsV}, CLI ${r.nu}x${r.nv}` };
      const scale = Math.min(canvas.width / h.uLength, canvas.height / h.vLength);
      const cellPx = h.cellM * scale;
      if (cellPx < 3) return { error: `a cell is ${cellPx.toFixed(2)} px on the canvas: too small to read its centre` };
      const pixels = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
      // What is drawn over the cells: the frame, obstacle outlines, true-source crosses, sources and
      // robots (with their heading line); cells whose centre is near one are not compared.
      const w = h.uLength * scale, ht = h.vLength * scale;
      const marks = (h.scene.true_sources ?? []).map((t) => [t.uv, 10])
        .concat([...dash.state.sources.values()].map((x) => [x.uv, 9]), [...dash.state.robots.values()].map((x) => [x.uv, 16]));
      const nearEdge = (x, y, x0, y0, x1, y1) => x >= x0 - 3 && x <= x1 + 3 && y >= y0 - 3 && y <= y1 + 3 &&
        (Math.abs(x - x0) <= 3 || Math.abs(x - x1) <= 3 || Math.abs(y - y0) <= 3 || Math.abs(y - y1) <= 3);
      const hex = (c) => [1, 3, 5].map((k) => parseInt(c.slice(k, k + 2), 16));
      let compared = 0, cells = 0;
      const differ = [];
      for (let v = 0; v < h.pixelsV; ++v) for (let u = 0; u < h.pixelsU; ++u) {
        const value = u < r.nu && v < r.nv ? r.values[v * r.nu + u] : null;
        if (value !== null) ++cells;
        const x = (u + 0.5) * cellPx, y = (h.pixelsV - 1 - v + 0.5) * cellPx;
        if (nearEdge(x, y, 0, 0, w, ht)) continue;
        if ((h.scene.obstacles ?? []).some((o) => nearEdge(x, y, o.u_min_m * scale, ht - o.v_max_m * scale,
                                                           o.u_max_m * scale, ht - o.v_min_m * scale))) continue;
        if (marks.some(([uv, radius]) => Math.hypot(uv[0] * scale - x, ht - uv[1] * scale - y) <= radius)) continue;
        const want = hex(value === null ? colours.no_cell_colour : colours.levels[Math.round(value * 250)]);
        const at = (Math.floor(y) * canvas.width + Math.floor(x)) * 4;
        const got = [pixels[at], pixels[at + 1], pixels[at + 2]];
        if (value !== null) ++compared;
        if (got.some((c, k) => c !== want[k])) differ.push(`(${u},${v}) ${got} != ${want}`);
      }
      return { compared, cells, differ: differ.length, examples: differ.slice(0, 3), cellPx };
    }, { r: raster, colours: colourMap });
    if (drawn.error) fail(drawn.error);
    check(drawn.compared >= 0.8 * drawn.cells,
          `the rendered heat map's cells were read: ${drawn.compared} of ${drawn.cells} (${drawn.cellPx.toFixed(1)} px each; the rest lie under marks)`);
    const differing = drawn.differ;
    check(differing === 0, `the rendered heat map equals swarmtwin map show pixel for pixel (${differing} differ${differing ? ": " + drawn.examples.join("; ") : ""})`);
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
    // An unsharded twin: within the 5 s silence window and the gateway's 1 s poll the page names
    // it silent and keeps its figures. A shard: within its writer's 4 s liveliness lease and the
    // gateway's 100 ms status read the page names it missing, and its cells leave the totals.
    const before = await page.evaluate(() => Number(document.getElementById("coverage").dataset.value));
    const victim = mission.children.find((c) => c.name === (shards > 1 ? `twin-${shards - 1}` : "twin"));
    process.kill(-victim.pid, "SIGKILL");
    const marker = shards > 1 ? "missing" : "silent";
    await page.waitForFunction((m) => document.getElementById("shards").dataset[m] === "1", marker, { timeout: 20000 });
    const stopped = await page.evaluate(() => ({ hidden: document.getElementById("shards").hidden,
      text: document.getElementById("shards").textContent,
      coverage: Number(document.getElementById("coverage").dataset.value) }));
    const expected = shards > 1 ? `${shards} shards, ${shards - 1} not heard: their cells are not counted`
      : "the twin is silent (no status for more than 5 s): figures as last reported";
    check(!stopped.hidden && stopped.text === expected, `a stopped twin: the page shows "${stopped.text}"`);
    if (shards > 1) {
      const status = await (await fetch(mission.url + "api/status")).json();
      check(status.shards_missing?.join() === String(shards - 1),
            `/api/status names shard ${shards - 1} missing: shards_missing ${JSON.stringify(status.shards_missing)}`);
    } else {
      check(stopped.coverage === before, `its figures stay (coverage ${stopped.coverage}, was ${before})`);
    }
  } finally {
    await browser.close();
  }
});
