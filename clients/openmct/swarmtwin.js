// swarmtwin in NASA's Open MCT (4.2): one plugin that gives Open MCT
// - a dictionary (object provider, namespace "swarmtwin") under the root "swarmtwin mission": the
//   mission's telemetry points, one folder per robot, the mission's events, and two ready displays
//   (a LAD table of the mission, an overlay plot of coverage);
// - historical telemetry from the mission's recording (GET /api/telemetry; `latest` for a LAD) and
//   realtime telemetry from the gateway's Foxglove WebSocket (channels swarmtwin/twin/status and
//   swarmtwin/robot/state, through @foxglove/ws-protocol's FoxgloveClient as the dashboard does);
// - limits derived from the twin's alarms (a lost robot is critical, ...);
// - the twin's alarms in Open MCT's fault management (GET /api/alarms; acknowledge and shelve POST
//   /api/alarms/{id}/{ack,shelve,unshelve} with the operator token, which the user enters in the
//   status bar and which is kept in sessionStorage only).
import FoxgloveClient from "@foxglove/ws-protocol";

const NS = "swarmtwin";
const kTokenKey = "swarmtwin.operatorToken";
const kAlarmPollMs = 1000;
const kEventPollMs = 1000;

// Mirrors clients/gateway/telemetry_api.hpp (the gateway's keys and enums).
export const kPhases = ["PENDING", "RUNNING", "PAUSED", "COMPLETE", "ABORTED"];
export const kControlStates = ["RW", "PSO", "DW", "CA", "NICHE", "PAUSED", "DONE"];
const kMissionFields = [
  { field: "coverage_fraction", name: "Coverage fraction", unit: "", format: "float" },
  { field: "sources_confirmed", name: "Sources confirmed", unit: "" },
  { field: "robots_alive", name: "Robots alive", unit: "" },
  { field: "robots_lost", name: "Robots lost", unit: "" },
  { field: "samples_accepted", name: "Samples accepted", unit: "" },
  { field: "samples_rejected", name: "Rejected records", unit: "" },
  { field: "phase", name: "Phase", enumerations: kPhases },
];
const kRobotFields = [
  { field: "u", name: "u", unit: "m" },
  { field: "v", name: "v", unit: "m" },
  { field: "heading_rad", name: "Heading", unit: "rad" },
  { field: "state", name: "Control state", enumerations: kControlStates },
  { field: "samples_sent", name: "Samples sent", unit: "" },
];

// Limits from the twin's alarm rules: a lost robot is the critical robot_lost alarm; a rejected
// record (ingest_rejected) a warning; an aborted mission (ABORTED, the last phase) critical. Each
// is a nominal range [low, high] of the value; above high is the limit's severity.
const kLimits = {
  "mission.robots_lost": { low: 0, high: 0, severity: "CRITICAL", color: "red", name: "robot_lost (critical)" },
  "mission.samples_rejected": { low: 0, high: 0, severity: "WARNING", color: "yellow", name: "rejected records (warning)" },
  "mission.phase": { low: 0, high: kPhases.indexOf("ABORTED") - 1, severity: "CRITICAL", color: "red", name: "mission aborted" },
};

/// The key's value in a status or robot state (the channels' JSON shapes), enums as their index.
export function telemetryValue(key, message) {
  const parts = key.split(".");
  const field = parts[parts.length - 1];
  if (parts[0] === "mission") {
    if (field === "phase") return indexOr(kPhases, message.phase);
    return typeof message[field] === "number" ? message[field] : undefined;
  }
  if (field === "u" || field === "v") return Array.isArray(message.uv) ? message.uv[field === "u" ? 0 : 1] : undefined;
  if (field === "state") return indexOr(kControlStates, message.state);
  return typeof message[field] === "number" ? message[field] : undefined;
}

function indexOr(names, value) {
  const i = names.indexOf(value);
  return i < 0 ? undefined : i;
}

function identifier(key) {
  return { namespace: NS, key };
}

function pointObject(key, spec, location) {
  const value = { key: "value", name: spec.name, hints: { range: 1 } };
  if (spec.unit) value.unit = spec.unit;
  if (spec.enumerations) {
    value.format = "enum";
    value.enumerations = spec.enumerations.map((string, i) => ({ value: i, string }));
  }
  return {
    identifier: identifier(key),
    name: spec.name,
    type: "swarmtwin.telemetry",
    location,
    telemetry: {
      values: [
        { key: "utc", source: "utc", name: "Time", format: "utc", hints: { domain: 1 } },
        value,
        { key: "mission_s", name: "Mission time", unit: "s", hints: {} },
      ],
    },
  };
}

function eventsObject(location) {
  return {
    identifier: identifier("mission.events"),
    name: "Events",
    type: "swarmtwin.events",
    location,
    telemetry: {
      values: [
        { key: "utc", source: "utc", name: "Time", format: "utc", hints: { domain: 1 } },
        { key: "severity", name: "Severity", format: "string", hints: { range: 1 } },
        { key: "kind", name: "Kind", format: "string", hints: { range: 2 } },
        { key: "subject", name: "Subject", format: "string", hints: { range: 3 } },  // all strings: a table, not a plot
        { key: "message", name: "Message", format: "string", hints: { range: 4 } },
        { key: "mission_s", name: "Mission time", unit: "s", hints: {} },
      ],
    },
  };
}

/// The objects of the dictionary: {key: domainObject}, the robots from /api/robots.
function buildDictionary(robotIds) {
  const objects = {};
  const add = (o) => { objects[o.identifier.key] = o; return o.identifier; };
  const root = "root";
  const missionPoints = kMissionFields.map((s) => add(pointObject(`mission.${s.field}`, s, `${NS}:mission`)));
  add({ identifier: identifier("mission"), name: "Mission", type: "folder", location: `${NS}:${root}`,
        composition: [...missionPoints] });
  const robotFolders = robotIds.map((id) => {
    const points = kRobotFields.map((s) => add(pointObject(`robot.${id}.${s.field}`, { ...s, name: `Robot ${id} ${s.name}` },
                                                           `${NS}:robot.${id}`)));
    return add({ identifier: identifier(`robot.${id}`), name: `Robot ${id}`, type: "folder",
                 location: `${NS}:robots`, composition: points });
  });
  add({ identifier: identifier("robots"), name: "Robots", type: "folder", location: `${NS}:${root}`, composition: robotFolders });
  const events = add(eventsObject(`${NS}:${root}`));
  const lad = add({ identifier: identifier("mission.lad"), name: "Mission LAD", type: "LadTable",
                    location: `${NS}:${root}`, composition: [...missionPoints] });
  const plot = add({
    identifier: identifier("mission.coverage-plot"), name: "Coverage", type: "telemetry.plot.overlay",
    location: `${NS}:${root}`, composition: [identifier("mission.coverage_fraction")],
    configuration: {
      series: [{ identifier: identifier("mission.coverage_fraction") }],
      legend: { expandByDefault: true, showTimestampWhenExpanded: true, showValueWhenExpanded: true,
                showMinimumWhenExpanded: true, showMaximumWhenExpanded: true },
    },
  });
  add({ identifier: identifier(root), name: "swarmtwin mission", type: "folder", location: "ROOT",
        composition: [identifier("mission"), identifier("robots"), events, lad, plot] });
  return objects;
}

/// One WebSocket to the gateway shared by every realtime subscription.
class LiveFeed {
  constructor(baseUrl) {
    this.url = baseUrl.replace(/^http/, "ws") + "/ws";
    this.listeners = new Map();  // topic -> Set(callback(message, utcMs))
    this.client = null;
  }

  subscribe(topic, callback) {
    if (!this.listeners.has(topic)) this.listeners.set(topic, new Set());
    this.listeners.get(topic).add(callback);
    this.connect();
    return () => this.listeners.get(topic).delete(callback);
  }

  connect() {
    if (this.client) return;
    const ws = new WebSocket(this.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const client = new FoxgloveClient({ ws });
    this.client = client;
    const topics = new Map();
    client.on("advertise", (channels) => {
      for (const c of channels) {
        if (c.topic === "swarmtwin/twin/status" || c.topic === "swarmtwin/robot/state") topics.set(client.subscribe(c.id), c.topic);
      }
    });
    client.on("message", ({ subscriptionId, timestamp, data }) => {
      const topic = topics.get(subscriptionId);
      const callbacks = this.listeners.get(topic);
      if (!callbacks || callbacks.size === 0) return;
      const message = JSON.parse(new TextDecoder().decode(data));
      const utc = Number(timestamp / 1000000n);
      for (const cb of callbacks) cb(message, utc);
    });
    client.on("close", () => {
      this.client = null;
      setTimeout(() => { if (this.listeners.size) this.connect(); }, 1000);
    });
    client.on("error", () => {});
  }
}

function alarmToFault(alarm) {
  const severity = String(alarm.severity || "watch").toUpperCase();
  const rangeCondition = severity;
  return {
    id: String(alarm.alarm_id),
    name: alarm.text || `${alarm.kind} ${alarm.subject}`,
    namespace: `/swarmtwin/${alarm.kind}/${alarm.subject}`,
    severity: ["CRITICAL", "WARNING", "WATCH"].includes(severity) ? severity : "WATCH",
    acknowledged: Boolean(alarm.acknowledged),
    shelved: Boolean(alarm.shelved),
    shortDescription: `${alarm.kind}: ${alarm.text}${alarm.active ? "" : " (cleared)"}`,
    triggerTime: alarm.raised_wall_time,
    seqNum: 0,
    triggerValueInfo: { value: `${alarm.kind} ${alarm.subject}`, rangeCondition, monitoringResult: severity },
    currentValueInfo: { value: alarm.active ? "active" : "cleared", rangeCondition, monitoringResult: severity },
    swarmtwin: alarm,
  };
}

export function SwarmtwinPlugin({ baseUrl = window.location.origin } = {}) {
  return function install(openmct) {
    const api = (path) => baseUrl + path;
    const feed = new LiveFeed(baseUrl);
    // What the history provider answered, newest last (for tests and the console: what a view got).
    const answered = [];
    window.swarmtwinHistory = answered;

    openmct.types.addType("swarmtwin.telemetry", { name: "swarmtwin telemetry point", cssClass: "icon-telemetry",
                                                   description: "A value of the swarmtwin mission or one robot" });
    openmct.types.addType("swarmtwin.events", { name: "swarmtwin events", cssClass: "icon-list-view",
                                                description: "The twin's event log" });

    let dictionary = null;
    const objects = () => {
      dictionary ??= fetch(api("/api/robots"))
        .then((r) => (r.ok ? r.json() : []))
        .catch(() => [])
        .then((robots) => buildDictionary(robots.map((r) => r.robot_id).sort((a, b) => a - b)));
      return dictionary;
    };
    openmct.objects.addRoot(identifier("root"));
    openmct.objects.addProvider(NS, {
      get: async (id) => {
        const o = (await objects())[id.key];
        if (!o) throw new Error(`swarmtwin: no object ${id.key}`);
        return structuredClone(o);
      },
    });

    // --- telemetry: history from the recording, realtime from the WebSocket
    const isPoint = (d) => d.type === "swarmtwin.telemetry";
    const isEvents = (d) => d.type === "swarmtwin.events";
    openmct.telemetry.addProvider({
      supportsRequest: (d) => isPoint(d) || isEvents(d),
      supportsSubscribe: (d) => isPoint(d) || isEvents(d),
      request: async (d, options = {}) => {
        if (isEvents(d)) return requestEvents(options);
        const key = d.identifier.key;
        const start = Math.max(0, Math.floor(options.start ?? 0));
        const end = Math.max(start, Math.ceil(options.end ?? Date.now()));
        const latest = options.strategy === "latest" && options.size === 1 ? "&latest=1" : "";
        const began = performance.now();
        const r = await fetch(api(`/api/telemetry?key=${encodeURIComponent(key)}&start=${start}&end=${end}${latest}`),
                              { signal: options.signal });
        if (r.status === 404) return [];  // no recording: only realtime values
        const body = await r.json();
        if (!r.ok) throw new Error(body.error || `/api/telemetry: HTTP ${r.status}`);
        const points = body.points.map((p) => ({ id: key, utc: p.utc, value: p.value, mission_s: p.mission_s }));
        answered.push({ key, start, end, latest: Boolean(latest), count: points.length, ms: performance.now() - began,
                        points: points.length <= 20000 ? points : undefined });
        if (answered.length > 200) answered.shift();
        return points;
      },
      subscribe: (d, callback) => {
        if (isEvents(d)) return subscribeEvents(callback);
        const key = d.identifier.key;
        const robot = key.startsWith("robot.") ? Number(key.split(".")[1]) : null;
        const topic = robot === null ? "swarmtwin/twin/status" : "swarmtwin/robot/state";
        return feed.subscribe(topic, (message, utc) => {
          if (robot !== null && message.robot_id !== robot) return;
          if (!inConductor(utc)) return;
          const value = telemetryValue(key, message);
          if (value === undefined) return;
          callback({ id: key, utc, value, mission_s: robot === null ? message.elapsed_s : message.mission_time_s });
        });
      },
      supportsLimits: (d) => isPoint(d) && d.identifier.key in kLimits,
      getLimitEvaluator: (d) => {
        const limit = kLimits[d.identifier.key];
        return {
          evaluate: (datum, valueMetadata) => {
            if (!limit || (valueMetadata && valueMetadata.key !== "value")) return undefined;
            if (!(datum.value > limit.high)) return undefined;
            return { cssClass: `is-limit--upr is-limit--${limit.color}`, name: limit.name, low: limit.high,
                     high: Number.POSITIVE_INFINITY };
          },
        };
      },
      getLimits: (d) => ({
        limits: async () => {
          const limit = kLimits[d.identifier.key];
          return { [limit.severity]: { low: { color: limit.color, value: limit.low }, high: { color: limit.color, value: limit.high } } };
        },
      }),
    });

    // A fixed time span is history: a live value past its end is not part of it (Open MCT's plot
    // would otherwise add it to its series and its statistics).
    function inConductor(utc) {
      if (openmct.time.isRealTime()) return true;
      const { start, end } = openmct.time.getBounds();
      return utc >= start && utc <= end;
    }

    async function requestEvents(options) {
      const body = await (await fetch(api("/api/events?limit=2048"), { signal: options.signal })).json();
      const start = options.start ?? 0;
      const end = options.end ?? Date.now();
      return body.events.map(eventDatum).filter((e) => e.utc >= start && e.utc <= end).reverse();
    }

    function eventDatum(e) {
      return { id: "mission.events", utc: Number(BigInt(e.wall_time_ns) / 1000000n), severity: e.severity, kind: e.kind,
               subject: e.subject, message: e.message, mission_s: e.mission_time_s, eventId: e.id };
    }

    function subscribeEvents(callback) {
      let after = null;
      let stopped = false;
      const poll = async () => {
        if (stopped) return;
        try {
          const body = await (await fetch(api(`/api/events?limit=2048${after === null ? "" : `&after=${after}`}`))).json();
          if (after !== null) {
            for (const e of [...body.events].reverse()) if (inConductor(eventDatum(e).utc)) callback(eventDatum(e));
          }
          after = body.last_id ?? after ?? 0;
        } catch { /* the gateway restarts: poll again */ }
        if (!stopped) setTimeout(poll, kEventPollMs);
      };
      poll();
      return () => { stopped = true; };
    }

    // --- fault management: the twin's alarms
    openmct.install(openmct.plugins.FaultManagement());
    const token = () => sessionStorage.getItem(kTokenKey) || "";
    async function alarmAction(fault, action, comment) {
      const headers = { "Content-Type": "application/json" };
      if (token()) headers.Authorization = `Bearer ${token()}`;
      const r = await fetch(api(`/api/alarms/${encodeURIComponent(fault.id)}/${action}`), {
        method: "POST", headers, body: JSON.stringify({ user: "Open MCT operator" }),
      });
      const body = await r.json().catch(() => ({}));
      const result = { ok: r.ok, status: r.status, action, alarm: fault.id, error: body.error, comment };
      window.swarmtwinLastAlarmAction = result;
      if (!r.ok) {
        openmct.notifications.error(`${action} of alarm ${fault.id} refused (${r.status}): ${body.error || r.statusText}`);
        return { success: false, ...result };
      }
      openmct.notifications.info(`alarm ${fault.id}: ${action} done`);
      notifyFaults();
      return { success: true, ...result };
    }
    const faultListeners = new Set();
    let lastAlarms = "";
    const notifyFaults = () => { for (const cb of faultListeners) cb({ type: "global-alarm-status" }); };
    setInterval(async () => {
      if (faultListeners.size === 0) return;
      try {
        const text = JSON.stringify((await (await fetch(api("/api/alarms"))).json()).alarms);
        if (text !== lastAlarms) {
          lastAlarms = text;
          notifyFaults();
        }
      } catch { /* poll again */ }
    }, kAlarmPollMs);
    openmct.faults.addProvider({
      supportsRequest: (d) => d.type === "faultManagement",
      supportsSubscribe: (d) => d.type === "faultManagement",
      request: async () => {
        const body = await (await fetch(api("/api/alarms"))).json();
        return body.alarms.map((a) => ({ type: "alarms", fault: alarmToFault(a) }));
      },
      subscribe: (d, callback) => {
        faultListeners.add(callback);
        callback({ type: "global-alarm-status" });
        return () => faultListeners.delete(callback);
      },
      acknowledgeFault: (fault, { comment = "" } = {}) => alarmAction(fault, "ack", comment),
      shelveFault: (fault, { shelved = true, comment = "" } = {}) => alarmAction(fault, shelved ? "shelve" : "unshelve", comment),
      // The twin shelves for its own time (the scenario's alarm parameter shelve_s), not one the
      // operator picks: the only choice offered says so.
      getShelveDurations: () => [{ name: "the twin's shelve time (shelve_s, default 10 minutes)", value: null }],
    });

    // --- the operator token, entered in the status bar, kept for this tab only
    const element = document.createElement("div");
    element.className = "c-indicator swarmtwin-token";
    element.innerHTML = `<label style="display:flex;gap:4px;align-items:center">operator token
      <input id="swarmtwin-token" type="password" autocomplete="off" size="18" placeholder="for ack / shelve"></label>`;
    const input = element.querySelector("input");
    input.value = token();
    input.addEventListener("change", () => {
      if (input.value) sessionStorage.setItem(kTokenKey, input.value);
      else sessionStorage.removeItem(kTokenKey);
    });
    openmct.indicators.add({ key: "swarmtwin-token", element, priority: openmct.priority.HIGH });
  };
}
