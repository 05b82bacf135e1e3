// Commands from the page: pause without the operator token is refused and changes nothing; with
// the token the robots show PAUSED in the page and in `swarmtwin robots`; resume; abort (behind
// its confirmation) ends the mission.
import { withMission, cliJson, check, waitFor } from "./harness.mjs";
import { openBrowser } from "./browser.mjs";

const everyRobot = (robots, state) => robots.length > 0 && robots.every((r) => r.state === state);

await withMission({ realTimeFactor: Number(process.env.GATEWAY_RTF ?? 10) }, 240000, async (mission) => {
  const browser = await openBrowser();
  try {
    const { page, problems } = browser;
    await page.goto(mission.url, { waitUntil: "load", timeout: 30000 });
    await page.waitForFunction(() => document.getElementById("phase").dataset.phase === "RUNNING" &&
                                      document.querySelectorAll("#robots tbody tr").length === 4, null, { timeout: 60000 });
    check(await page.isDisabled("#pause") && await page.isDisabled("#abort"), "without a token the command buttons are disabled");

    const bare = await fetch(mission.url + "api/command/pause", { method: "POST" });
    check(bare.status === 401, "a POST without Authorization is refused with 401");
    await page.fill("#token", "not-the-operator-token");
    await page.click("#pause");
    await page.waitForFunction(() => document.getElementById("command-result").dataset.result === "refused", null, { timeout: 10000 });
    check((await page.textContent("#command-result")).includes("refused (403)"), "a wrong token is refused (403) and the page says so");
    await page.waitForTimeout(1500);
    const stillRunning = await cliJson(["status"]);
    const robotsNow = await cliJson(["robots"]);
    check(stillRunning.phase === "RUNNING" && !robotsNow.some((r) => r.state === "PAUSED"), "nothing paused: the twin is RUNNING and no robot is PAUSED");

    await page.fill("#token", mission.token);
    await page.click("#pause");
    await page.waitForFunction(() => document.getElementById("command-result").dataset.result === "ok", null, { timeout: 10000 });
    check(true, `the page shows: ${await page.textContent("#command-result")}`);
    await page.waitForFunction(() => {
      const rows = [...document.querySelectorAll("#robots tbody tr")];
      return rows.length === 4 && rows.every((r) => r.dataset.state === "PAUSED");
    }, null, { timeout: 30000 });
    check(true, "every robot shows PAUSED in the page");
    const paused = await waitFor(async () => { const r = await cliJson(["robots"]); return everyRobot(r, "PAUSED") && r; }, 15000, "swarmtwin robots to show PAUSED");
    check(paused.length === 4, "swarmtwin robots shows all 4 robots PAUSED");
    check((await cliJson(["status"])).phase === "PAUSED", "the twin's phase is PAUSED");

    await page.click("#resume");
    await page.waitForFunction(() => document.getElementById("phase").dataset.phase === "RUNNING", null, { timeout: 20000 });
    check(true, "resume: the page shows RUNNING again");

    page.once("dialog", (d) => d.accept());
    await page.click("#abort");
    await page.waitForFunction(() => document.getElementById("phase").dataset.phase === "ABORTED", null, { timeout: 20000 });
    check((await cliJson(["status"])).phase === "ABORTED", "abort (confirmed in its dialog) ends the mission: ABORTED");
    // Chromium logs the refused command's 403 response as a console error: that one is expected.
    const unexpected = problems.filter((p) => !p.includes("status of 403 (Forbidden)"));
    check(unexpected.length === 0 && problems.length === 1, `no other page errors${unexpected.length ? ": " + unexpected.join("; ") : ""}`);
  } finally {
    await browser.close();
  }
});
