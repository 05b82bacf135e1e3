// node tests/gateway/screenshot.mjs URL OUT.png [PHASE | COVERAGE]: opens the dashboard at URL in
// headless Chromium (as the page tests do), waits until it shows PHASE (default COMPLETE), or a
// coverage fraction >= COVERAGE (a number), at most 10 min, and writes a full-page screenshot. Used to refresh the README's picture from a real run:
//   scripts/mission --dashboard --real-time-factor 200 &   node tests/gateway/screenshot.mjs http://127.0.0.1:8080/ out.png
import path from "node:path";
process.env.SWARMTWIN_SOURCE_DIR ??= path.resolve(path.dirname(new URL(import.meta.url).pathname), "../..");
process.env.SWARMTWIN_BINARY_DIR ??= path.join(process.env.SWARMTWIN_SOURCE_DIR, "build");
const { openBrowser } = await import("./browser.mjs");

const [url, out, phase = "COMPLETE"] = process.argv.slice(2);
if (!url || !out) { console.error("usage: screenshot.mjs URL OUT.png [PHASE]"); process.exit(2); }
const browser = await openBrowser();
try {
  const { page } = browser;
  const deadline = Date.now() + 300000;  // the mission script may still be building
  for (;;) {
    try { await page.goto(url, { waitUntil: "load", timeout: 5000 }); break; } catch (e) {
      if (Date.now() > deadline) throw e;
      await page.waitForTimeout(500);
    }
  }
  try {
    await page.waitForFunction((p) => Number.isNaN(Number(p)) ? document.getElementById("phase").dataset.phase === p
                                                              : Number(document.getElementById("coverage").dataset.value) >= Number(p),
                               phase, { timeout: 600000 });
  } finally {
    if (browser.problems.length) console.error(browser.problems.join("\n"));
  }
  await page.waitForTimeout(1500);
  await page.screenshot({ path: out, fullPage: true, timeout: 120000 });
  console.log(`wrote ${out}`);
} finally {
  await browser.close();
}
