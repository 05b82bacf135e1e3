// The swarmtwin dashboard page: plain ES modules, no build step. It reads /api/scene and
// /api/history over HTTP and everything live over the Foxglove WebSocket protocol
// (@foxglove/ws-protocol's FoxgloveClient) from the gateway that served it; commands are POSTs
// with the operator token. Late joiners get the whole picture on subscribe, then deltas.
// With a recording (the gateway's --history or --recording), the timeline shows any past mission
// time from /api/at instead (see "Timeline" below).
import FoxgloveClient from "@foxglove/ws-protocol";
import uPlot from "uplot";
import { HeatMap, drawLegend } from "./heatmap.js";
import { Surface3D } from "./scene3d.js";
import { setupOperations } from "./operations.js";

const $ = (id) => document.getElementById(id);
const decoder = new TextDecoder();
const state = { status: null, robots: new Map(), robotSeen: new Map(), sources: new Map(), history: [[], [], [], []] };
const ui = { dirty: true, mode: "live" };
// The timeline: the recording's range, the page's own clock in the past, the last picture's place.
const timeline = { range: null, t: 0, place: -1, playing: false, timer: null, loading: false, pending: null };
window.swarmtwinDashboard = { state, ui, timeline };

function fmtDuration(s) {
  if (!(s >= 0)) return "–";
  const t = Math.round(s);
  return `${Math.floor(t / 3600)}:${String(Math.floor(t / 60) % 60).padStart(2, "0")}:${String(t % 60).padStart(2, "0")}`;
}
const pct = (f) => `${(100 * f).toFixed(1)} %`;

async function main() {
  const scene = await (await fetch("/api/scene")).json();
  $("scenario-name").textContent = scene.name ? `· ${scene.name}` : "";
  drawLegend($("legend"), scene);
  const heatmap = new HeatMap($("heatmap"), scene);
  ui.heatmap = heatmap;
  let view3d = null;
  try {
    view3d = new Surface3D($("view3d"), scene, heatmap);
    heatmap.onResize = () => view3d.buildSurface();
  } catch (e) {
    $("view3d").textContent = `3D view unavailable: ${e.message}`;
  }
  ui.view3d = view3d;
  ui.chart = makeChart();
  setupCommands();
  const views = { heatmap, view3d };
  const recordingOnly = await setupTimeline(views);
  if (recordingOnly) {
    // A recording served alone: no live mission; the page starts at its end.
    $("connection").dataset.state = "recording";
    $("connection").textContent = "recording";
    document.querySelector(".commands").hidden = true;
    await goToTime(views, timeline.range.end_s);
  } else {
    connect(views);
    setupOperations($("token"));
  }
  const redraw = () => {
    if (ui.dirty) { render(heatmap); ui.dirty = false; }
    requestAnimationFrame(redraw);
  };
  requestAnimationFrame(redraw);
  setInterval(() => { ui.dirty = true; }, 1000);  // "last seen" ages
}

function makeChart() {
  const el = $("chart");
  const opts = {
    width: el.clientWidth || 600, height: 220,
    scales: { x: { time: false }, pct: { range: [0, 100] }, n: { range: (u, min, max) => [0, Math.max(3, max + 1)] } },
    axes: [{ label: "mission time s" }, { scale: "pct", label: "coverage %" }, { scale: "n", side: 1, label: "sources", grid: { show: false } }],
    series: [{}, { label: "coverage %", scale: "pct", stroke: "#21918c", width: 2 },
             { label: "threshold %", scale: "pct", stroke: "#c0392b", dash: [6, 4] },
             { label: "sources", scale: "n", stroke: "#d62728", paths: uPlot.paths.stepped({ align: 1 }) }],
  };
  const chart = new uPlot(opts, state.history, el);
  new ResizeObserver(() => chart.setSize({ width: el.clientWidth, height: 220 })).observe(el);
  return chart;
}

async function loadHistory() {
  try {
    const h = await (await fetch("/api/history")).json();
    const threshold = state.status ? 100 * state.status.coverage_threshold : null;
    state.history = [h.points.map((p) => p[0]), h.points.map((p) => 100 * p[1]), h.points.map(() => threshold), h.points.map((p) => p[2])];
    ui.chart.setData(state.history);
  } catch { /* the chart fills from the status channel */ }
}

function appendHistory(s) {
  const [t, c, th, n] = state.history;
  if (t.length && s.elapsed_s < t[t.length - 1]) { state.history = [[], [], [], []]; return appendHistory(s); }
  if (t.length && t[t.length - 1] === s.elapsed_s) { c[c.length - 1] = 100 * s.coverage_fraction; n[n.length - 1] = s.sources_confirmed; }
  else { t.push(s.elapsed_s); c.push(100 * s.coverage_fraction); th.push(100 * s.coverage_threshold); n.push(s.sources_confirmed); }
  for (let i = 0; i < th.length; ++i) th[i] = 100 * s.coverage_threshold;
  ui.chart.setData(state.history);
}

// The page's channels: robots come all in one message a few times a second (robot/states), not
// one frame per robot state as Foxglove's per-robot channel has them.
const kTopics = new Set(["swarmtwin/twin/status", "swarmtwin/robot/states", "swarmtwin/twin/source", "swarmtwin/twin/coverage_tile"]);
let backoffMs = 500;
function connect(views) {
  const url = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/`;
  const conn = $("connection");
  let ws;
  try {
    ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  } catch (e) {
    return scheduleReconnect(views, e.message);
  }
  const client = new FoxgloveClient({ ws });
  const topics = new Map();
  let subscribed = false;
  client.on("open", () => { conn.dataset.state = "connected"; conn.textContent = "connected"; backoffMs = 500; loadHistory(); });
  client.on("error", () => {});
  client.on("status", (s) => console.warn(`gateway: ${s.message}`));
  client.on("advertise", (channels) => {
    if (subscribed) return;
    subscribed = true;
    // The page's own four channels (the scene and grid channels are for Foxglove's panels).
    for (const c of channels) if (kTopics.has(c.topic)) topics.set(client.subscribe(c.id), c.topic);
  });
  views.reconnectNow = () => { backoffMs = 0; ws.close(); };
  client.on("message", ({ subscriptionId, data }) => {
    if (ui.mode !== "live") return;  // in the past; back to live reconnects for the whole picture
    const topic = topics.get(subscriptionId);
    const m = JSON.parse(decoder.decode(data));
    switch (topic) {
      case "swarmtwin/twin/status":
        state.status = m;
        appendHistory(m);
        break;
      case "swarmtwin/robot/states":
        state.robots.clear();
        m.robots.forEach((r, i) => {
          state.robots.set(r.robot_id, r);
          state.robotSeen.set(r.robot_id, m.seen_unix_ms[i]);
          if (views.view3d) views.view3d.updateRobot(r);
        });
        break;
      case "swarmtwin/twin/source":
        state.sources.set(m.source_id, m);
        if (views.view3d) views.view3d.updateSource(m);
        break;
      case "swarmtwin/twin/coverage_tile":
        views.heatmap.applyTile(m);
        break;
    }
    ui.dirty = true;
  });
  client.on("close", () => scheduleReconnect(views, "connection closed"));
}

// ---- Timeline -----------------------------------------------------------------------------
// Each page scrubs on its own: a picture at a time is a stateless read of the gateway
// (/api/at?t=T), so one screen going back in time moves no other. Playing advances the page's own
// clock at the chosen speed and asks only for what changed since the last picture (&since=place).
// Back to live, the page reconnects and gets the live picture on subscribe.

const kPlayPeriodMs = 250;

// Shows the timeline if the gateway has a recording ({"recording": false} if not); true if it
// serves a recording alone.
async function setupTimeline(views) {
  const r = await fetch("/api/timeline");
  const range = r.ok ? await r.json() : { recording: false };
  if (!range.recording) return false;
  timeline.range = range;
  const bar = $("timeline");
  bar.hidden = false;
  $("timeline-file").textContent = timeline.range.file;
  $("timeline-live").hidden = !timeline.range.live;
  const slider = $("timeline-slider");
  const updateRange = () => {
    slider.min = String(timeline.range.start_s);
    slider.max = String(timeline.range.end_s);
    if (ui.mode === "live") slider.value = slider.max;
  };
  updateRange();
  setInterval(async () => {  // a live mission's recording grows
    if (!timeline.range.live && timeline.range.complete) return;
    try {
      const next = await fetch("/api/timeline");
      if (next.ok) { timeline.range = await next.json(); updateRange(); }
    } catch { /* the gateway restarts: keep the range */ }
  }, 2000);
  slider.addEventListener("input", () => { setPlaying(views, false); goToTime(views, Number(slider.value)); });
  $("timeline-live").addEventListener("click", () => goLive(views));
  $("timeline-play").addEventListener("click", () => {
    if (ui.mode === "live") { goToTime(views, timeline.range.end_s); }
    setPlaying(views, !timeline.playing);
  });
  return !timeline.range.live;
}

// Shows the mission at mission time t (s); with `delta`, only what changed since the last picture.
async function goToTime(views, t, delta = false) {
  if (timeline.loading) { timeline.pending = { t, delta: delta && timeline.pending?.delta !== false }; return; }
  timeline.loading = true;
  ui.mode = "past";
  $("timeline").dataset.mode = "past";
  try {
    const since = delta && timeline.place >= 0 ? `&since=${timeline.place}` : "";
    const r = await fetch(`/api/at?t=${t}${since}`);
    const picture = await r.json();
    if (!r.ok) throw new Error(picture.error);
    if (ui.mode === "past") applyPicture(views, picture, since === "");
  } catch (e) {
    console.warn(`timeline: ${e.message}`);
  } finally {
    timeline.loading = false;
  }
  if (timeline.pending) {
    const next = timeline.pending;
    timeline.pending = null;
    await goToTime(views, next.t, next.delta);
  }
}

function applyPicture(views, p, whole) {
  if (whole) {
    state.robots.clear();
    state.robotSeen.clear();
    state.sources.clear();
    views.heatmap.clear();
    if (views.view3d) views.view3d.clearMission();
    const points = p.chart.points;
    const threshold = p.status ? 100 * p.status.coverage_threshold : null;
    state.history = [points.map((x) => x[0]), points.map((x) => 100 * x[1]), points.map(() => threshold), points.map((x) => x[2])];
    ui.chart.setData(state.history);
  }
  if (p.status) {
    state.status = p.status;
    if (!whole) appendHistory(p.status);
  }
  for (const r of p.robots) { state.robots.set(r.robot_id, r); if (views.view3d) views.view3d.updateRobot(r); }
  for (const x of p.sources) { state.sources.set(x.source_id, x); if (views.view3d) views.view3d.updateSource(x); }
  for (const tile of p.tiles) views.heatmap.applyTile(tile);
  timeline.t = p.time_s;
  timeline.place = p.place;
  $("timeline-slider").value = String(p.time_s);
  $("timeline-time").dataset.value = String(p.time_s);
  $("timeline-time").textContent = `${fmtDuration(p.time_s)} (${p.time_s.toFixed(1)} s)`;
  ui.dirty = true;
}

function setPlaying(views, playing) {
  timeline.playing = playing;
  $("timeline-play").dataset.playing = String(playing);
  $("timeline-play").textContent = playing ? "❚❚ pause" : "▶ play";
  clearInterval(timeline.timer);
  if (!playing) return;
  timeline.timer = setInterval(() => {
    const speed = Number($("timeline-speed").value);
    const t = Math.min(timeline.range.end_s, timeline.t + speed * kPlayPeriodMs / 1000);
    if (t >= timeline.range.end_s) {
      // The end: a live mission's recording goes on live; a recording stops there.
      if (timeline.range.live) { goLive(views); return; }
      setPlaying(views, false);
    }
    goToTime(views, t, true);
  }, kPlayPeriodMs);
}

function goLive(views) {
  setPlaying(views, false);
  ui.mode = "live";
  timeline.place = -1;
  $("timeline").dataset.mode = "live";
  $("timeline-time").dataset.value = "";
  $("timeline-time").textContent = "live";
  $("timeline-slider").value = $("timeline-slider").max;
  state.robots.clear();
  state.robotSeen.clear();
  state.sources.clear();
  views.heatmap.clear();
  if (views.view3d) views.view3d.clearMission();
  if (views.reconnectNow) views.reconnectNow();
  ui.dirty = true;
}

function scheduleReconnect(views, why) {
  const conn = $("connection");
  conn.dataset.state = "reconnecting";
  conn.textContent = `disconnected (${why}); reconnecting in ${(backoffMs / 1000).toFixed(1)} s`;
  setTimeout(() => connect(views), backoffMs);
  backoffMs = Math.min(10000, Math.max(500, backoffMs * 2));
}

function render(heatmap) {
  const s = state.status;
  if (s) {
    $("mission-id").textContent = s.mission_id;
    $("phase").textContent = s.phase;
    $("phase").dataset.phase = s.phase;
    $("elapsed").textContent = `${fmtDuration(s.elapsed_s)} (${s.elapsed_s.toFixed(0)} s)`;
    // A twin sharded by region: the gateway merges its shards; one not heard leaves its cells out,
    // one silent (it stopped sending status) keeps the cells it last reported. An unsharded twin
    // that falls silent is named the same way.
    const shards = $("shards");
    const missing = s.shards_missing ?? [];
    const silent = s.shards_silent ?? [];
    shards.hidden = !(s.shard_count > 1) && silent.length === 0;
    shards.dataset.missing = String(missing.length);
    shards.dataset.silent = String(silent.length);
    const parts = s.shard_count > 1 ? [`${s.shard_count} shards`] : [];
    if (missing.length) parts.push(`${missing.join(", ")} not heard: their cells are not counted`);
    if (silent.length) {
      parts.push(s.shard_count > 1 ? `${silent.join(", ")} silent (no status for more than 5 s): cells as last reported`
        : "the twin is silent (no status for more than 5 s): figures as last reported");
    }
    shards.textContent = parts.join(", ");
    $("coverage").textContent = pct(s.coverage_fraction);
    $("coverage").dataset.value = String(s.coverage_fraction);
    $("threshold").textContent = pct(s.coverage_threshold);
    $("threshold").dataset.value = String(s.coverage_threshold);
    $("progress-fill").style.width = `${Math.min(100, (100 * s.coverage_fraction))}%`;
    $("progress-mark").style.left = `${100 * s.coverage_threshold}%`;
    $("sources-count").textContent = s.sources_confirmed;
    $("robots-count").textContent = s.robots_alive + s.robots_lost;
    $("robots-lost").textContent = s.robots_lost;
    $("states").textContent = Object.entries(s.robots_by_state).filter(([, n]) => n > 0).map(([k, n]) => `${k} ${n}`).join("  ");
  }
  const now = Date.now();
  const robotRows = [...state.robots.values()].sort((a, b) => a.robot_id - b.robot_id).map((r) => {
    const seen = state.robotSeen.get(r.robot_id);
    const age = seen ? `${Math.max(0, (now - seen) / 1000).toFixed(0)} s ago` : "–";
    return `<tr data-robot-id="${r.robot_id}" data-state="${r.state}" class="${r.lost ? "lost" : ""}"><td>${r.robot_id}</td><td class="state">${r.state}</td>` +
      `<td>${r.uv[0].toFixed(2)}</td><td>${r.uv[1].toFixed(2)}</td><td>${r.heading_rad.toFixed(2)}</td><td>${r.niche_partner ?? "–"}</td>` +
      `<td>${age}</td><td>${r.samples_sent}</td><td>${r.lost ? "LOST" : "ok"}</td></tr>`;
  });
  $("robots").tBodies[0].innerHTML = robotRows.join("");
  const sourceRows = [...state.sources.values()].sort((a, b) => a.source_id - b.source_id).map((x) =>
    `<tr data-source-id="${x.source_id}"><td>${x.source_id}</td><td>${x.uv[0].toFixed(2)}</td><td>${x.uv[1].toFixed(2)}</td>` +
    `<td>${x.uncertainty_m.toFixed(3)}</td><td>${x.peak_mps2.toExponential(2)}</td><td>${fmtDuration(x.time_found_s)}</td>` +
    `<td>${x.confirmed_by.join(", ")}</td><td>${x.error_m === null ? "–" : x.error_m.toFixed(3)}</td></tr>`);
  $("sources").tBodies[0].innerHTML = sourceRows.join("");
  heatmap.draw(state.robots, state.sources);
}

function setupCommands() {
  const token = $("token");
  token.value = sessionStorage.getItem("swarmtwin-operator-token") ?? "";
  const buttons = ["pause", "resume", "abort"].map((k) => $(k));
  const enable = () => { for (const b of buttons) b.disabled = token.value.trim() === ""; };
  token.addEventListener("input", () => { sessionStorage.setItem("swarmtwin-operator-token", token.value.trim()); enable(); });
  enable();
  for (const kind of ["pause", "resume", "abort"]) {
    $(kind).addEventListener("click", async () => {
      if (kind === "abort" && !confirm("Abort the mission? The robots stop and the mission cannot be resumed.")) return;
      const result = $("command-result");
      result.dataset.result = "pending";
      result.textContent = `${kind}: sending…`;
      try {
        const r = await fetch(`/api/command/${kind}`, { method: "POST", headers: { Authorization: `Bearer ${token.value.trim()}` } });
        const body = await r.json();
        result.dataset.result = r.ok ? "ok" : r.status === 401 || r.status === 403 ? "refused" : "error";
        result.textContent = r.ok ? `${kind}: accepted; phase ${body.status.phase}` : `${kind}: refused (${r.status}): ${body.error}`;
      } catch (e) {
        result.dataset.result = "error";
        result.textContent = `${kind}: ${e.message}`;
      }
    });
  }
}

main().catch((e) => {
  document.body.insertAdjacentHTML("afterbegin", `<pre class="fatal">dashboard failed to start: ${e.message}</pre>`);
});
