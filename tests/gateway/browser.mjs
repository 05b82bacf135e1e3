// Headless Chromium (Debian's /usr/bin/chromium driven by playwright-core; nothing downloads a
// browser) with background networking off, a fresh profile, and SwiftShader for WebGL.
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { requireNpm } from "./harness.mjs";

const { chromium } = requireNpm("playwright-core");

export async function openBrowser() {
  const profile = mkdtempSync(path.join(tmpdir(), "gateway-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium",
    headless: true,
    viewport: { width: 1280, height: 1400 },
    args: ["--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
           "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
    timeout: 60000,
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const problems = [];
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("console", (m) => { if (m.type() === "error") problems.push(`console error: ${m.text()}`); });
  // A request still in flight when the page navigates (a poll, a worker's script) fails with
  // net::ERR_ABORTED: the navigation cut it short, not the page. Each request is stamped with a
  // navigation count when issued, and whether a navigation was under way; an abort of a request
  // issued before a later navigation began is not a problem. Any other failure is. The count moves
  // when the test calls goto/reload (about:blank issues no request, so this is the only sign of
  // it before its commit), when the main frame requests a document, and when it commits one.
  let navigations = 0;
  let navigating = false;
  const begin = () => { ++navigations; navigating = true; };
  for (const method of ["goto", "reload", "goBack", "goForward"]) {
    const original = page[method].bind(page);
    page[method] = (...args) => { begin(); return original(...args); };
  }
  const issued = new WeakMap();
  page.on("request", (r) => {
    if (r.isNavigationRequest() && r.frame() === page.mainFrame()) begin();
    issued.set(r, { navigations, navigating });
  });
  page.on("framenavigated", (frame) => { if (frame === page.mainFrame()) { ++navigations; navigating = false; } });
  page.on("requestfailed", (r) => {
    const stamp = issued.get(r);
    const cutShort = r.failure()?.errorText === "net::ERR_ABORTED" && stamp &&
                     (stamp.navigations < navigations || stamp.navigating);
    if (!cutShort) problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`);
  });
  const close = async () => { await context.close(); rmSync(profile, { recursive: true, force: true }); };
  return { context, page, problems, close };
}

/// Share of the WebGL canvas's pixels that differ from its clear colour, and distinct colours.
export async function webglCoverage(page) {
  return page.evaluate(() => {
    const gl = document.querySelector("#view3d canvas");
    if (!gl) return { error: "no canvas in #view3d" };
    const c = document.createElement("canvas");
    c.width = gl.width; c.height = gl.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(gl, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let drawn = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - 0x10) + Math.abs(d[i + 1] - 0x13) + Math.abs(d[i + 2] - 0x1a) > 12) ++drawn;
      colours.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3));
    }
    return { drawn: drawn / (d.length / 4), colours: colours.size, width: c.width, height: c.height,
             webgl2: !!gl.getContext("webgl2") };
  });
}
