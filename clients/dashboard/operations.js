// The operations panels: the mission's alarms (acknowledge / shelve with the operator token), its
// event log, newest first, filterable by severity and kind, and the stages of the latest commands.
// All come from the gateway's REST API (/api/alarms, /api/events?after=ID, /api/commands), polled
// once a second: the gateway keeps them from the twin's topics, so a poll costs no twin query.
const POLL_MS = 1000;
const SEVERITIES = ["info", "watch", "warning", "critical"];
const MAX_SHOWN = 500;

const $ = (id) => document.getElementById(id);
const escape = (text) => String(text).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
const ops = { events: [], lastId: 0, alarms: [], commands: [], error: "" };
const STAGES = ["received", "authorized", "applied", "acknowledged", "complete"];
window.swarmtwinOperations = ops;

export function setupOperations(tokenInput) {
  $("events-severity").addEventListener("change", renderEvents);
  $("events-kind").addEventListener("input", renderEvents);
  $("alarms").addEventListener("click", async (e) => {
    const button = e.target.closest("button[data-action]");
    if (!button) return;
    const result = $("alarm-result");
    const { action, alarm } = button.dataset;
    try {
      const r = await fetch(`/api/alarms/${alarm}/${action}`, {
        method: "POST",
        headers: { Authorization: `Bearer ${tokenInput.value.trim()}`, "Content-Type": "application/json" },
        body: JSON.stringify({ user: "dashboard operator" }),
      });
      const body = await r.json();
      result.dataset.result = r.ok ? "ok" : "refused";
      result.textContent = r.ok ? `alarm ${alarm}: ${action} done` : `alarm ${alarm}: ${action} refused (${r.status}): ${body.error}`;
    } catch (err) {
      result.dataset.result = "error";
      result.textContent = `alarm ${alarm}: ${err.message}`;
    }
    poll();
  });
  poll();
  setInterval(poll, POLL_MS);
}

async function poll() {
  try {
    const [events, alarms, commands] = await Promise.all([
      fetch(`/api/events?after=${ops.lastId}&limit=${MAX_SHOWN}`).then((r) => r.json()),
      fetch("/api/alarms").then((r) => r.json()),
      fetch("/api/commands").then((r) => r.json()),
    ]);
    ops.commands = commands.commands;
    if (events.events.length > 0) {
      ops.events = events.events.concat(ops.events).slice(0, MAX_SHOWN);  // both newest first
    }
    ops.lastId = events.last_id;
    ops.alarms = alarms.alarms;
    ops.error = "";
  } catch (e) {
    ops.error = e.message;
  }
  renderEvents();
  renderAlarms();
  renderCommands();
}

// The latest commands (of shard 0 of a sharded twin), each stage as the seconds after "received".
function renderCommands() {
  const rows = ops.commands.filter((c) => c.shard === 0).slice(0, 5).map((c) => {
    const at = Object.fromEntries(c.stages.map((s) => [s.stage, BigInt(s.wall_time_ns)]));
    const cells = STAGES.map((stage, i) => !(stage in at) ? (c.failed_stage === stage ? "✗" : "–")
      : i === 0 ? escape(c.stages[0].wall_time.slice(11, 23)) : `+${(Number(at[stage] - at.received) / 1e9).toFixed(2)} s`);
    const title = c.reason ? ` title="${escape(c.reason)}"` : "";
    return `<tr data-command-id="${escape(c.command_id)}" data-outcome="${escape(c.outcome)}"${title}><td>${escape(c.command)}</td>` +
      `<td>${escape(c.issued_by)}</td>${cells.map((x) => `<td>${x}</td>`).join("")}<td>${escape(c.outcome)}` +
      `${c.reason ? ": " + escape(c.reason) : ""}</td></tr>`;
  });
  $("command-log").tBodies[0].innerHTML = rows.join("");
}

function renderEvents() {
  const least = SEVERITIES.indexOf($("events-severity").value);
  const kind = $("events-kind").value.trim();
  const shown = ops.events.filter((e) => SEVERITIES.indexOf(e.severity) >= least && (!kind || e.kind.includes(kind)));
  $("events").tBodies[0].innerHTML = shown.map((e) =>
    `<tr class="severity-${escape(e.severity)}" data-kind="${escape(e.kind)}"><td>${escape(e.wall_time.slice(11, 23))}</td>` +
    `<td>${e.mission_time_s.toFixed(1)}</td><td>${escape(e.severity)}</td><td>${escape(e.kind)}</td>` +
    `<td class="text">${escape(e.message)}</td></tr>`).join("");
  $("events-count").textContent = `${shown.length} of ${ops.events.length}${ops.error ? ` · ${ops.error}` : ""}`;
}

function renderAlarms() {
  const buttons = (a) => [a.acknowledged ? "" : `<button data-action="ack" data-alarm="${a.alarm_id}">ack</button>`,
    a.shelved ? `<button data-action="unshelve" data-alarm="${a.alarm_id}">unshelve</button>`
              : `<button data-action="shelve" data-alarm="${a.alarm_id}">shelve</button>`].join("");
  $("alarms").tBodies[0].innerHTML = ops.alarms.map((a) =>
    `<tr class="severity-${escape(a.severity)}${a.active ? " active" : ""}" data-alarm-id="${a.alarm_id}" data-kind="${escape(a.kind)}">` +
    `<td>${a.alarm_id}</td><td>${escape(a.severity)}</td><td>${escape(a.kind)}</td>` +
    `<td>${a.active ? "ACTIVE" : "cleared"}${a.shelved ? ", shelved" : ""}</td><td>${a.raised_mission_s.toFixed(1)}</td>` +
    `<td>${a.acknowledged ? escape(a.acknowledged_by) : "–"}</td><td class="text">${escape(a.text)}</td><td>${buttons(a)}</td></tr>`).join("");
  const open = ops.alarms.filter((a) => !a.acknowledged).length;
  $("alarms-count").textContent = `${ops.alarms.length} listed, ${open} not acknowledged`;
  $("alarms-count").dataset.open = String(open);
}
