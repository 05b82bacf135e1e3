// The Foxglove WebSocket protocol with a client no one here wrote: @foxglove/ws-protocol's
// FoxgloveClient (over the `ws` package) connects to a gateway of a real mission, receives
// serverInfo and advertise, subscribes to every channel and validates every message against the
// JSON Schema its channel advertised (Ajv). A late joiner gets the whole picture at once; bad
// input, foreign origins and many open/close cycles leave the gateway serving.
import { readFileSync } from "node:fs";
import { withMission, requireNpm, waitFor, check, fail, cliJson, sleep } from "./harness.mjs";

const { FoxgloveClient } = requireNpm("@foxglove/ws-protocol");
const WebSocket = requireNpm("ws");
const Ajv2020 = requireNpm("ajv/dist/2020").default;

function connect(url, { protocol = FoxgloveClient.SUPPORTED_SUBPROTOCOL, origin } = {}) {
  const ws = new WebSocket(url, protocol ? [protocol] : [], origin ? { origin } : {});
  const client = new FoxgloveClient({ ws });
  const state = { ws, client, serverInfo: null, channels: null, validators: new Map(), byChannel: new Map(),
                  statuses: [], errors: [], opened: false, closed: false };
  client.on("open", () => { state.opened = true; });
  client.on("close", () => { state.closed = true; });
  client.on("error", (e) => state.errors.push(String(e && e.message ? e.message : e)));
  client.on("serverInfo", (info) => { state.serverInfo = info; });
  client.on("status", (s) => state.statuses.push(s));
  client.on("advertise", (channels) => {
    state.channels = channels;
    const ajv = new Ajv2020({ allErrors: true, allowUnionTypes: true });
    for (const c of channels) state.validators.set(c.id, { channel: c, validate: ajv.compile(JSON.parse(c.schema)) });
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const sub = state.subs.get(subscriptionId);
    if (!sub) { state.errors.push(`message for unknown subscription ${subscriptionId}`); return; }
    const { channel, validate } = state.validators.get(sub);
    const message = JSON.parse(new TextDecoder().decode(data));
    if (!validate(message)) {
      state.errors.push(`${channel.topic}: ${JSON.stringify(validate.errors)} in ${JSON.stringify(message).slice(0, 300)}`);
    }
    if (typeof timestamp !== "bigint" || timestamp <= 0n) state.errors.push(`${channel.topic}: bad log time ${timestamp}`);
    if (!state.byChannel.has(channel.topic)) state.byChannel.set(channel.topic, []);
    state.byChannel.get(channel.topic).push(message);
  });
  state.subs = new Map();
  state.subscribeAll = () => { for (const c of state.channels) state.subs.set(client.subscribe(c.id), c.id); };
  state.latest = (topic, key) => {
    const out = new Map();
    for (const m of state.byChannel.get(topic) ?? []) out.set(m[key], m);
    return out;
  };
  return state;
}

await withMission({ realTimeFactor: Number(process.env.GATEWAY_RTF ?? 100) }, 240000, async (mission) => {
  const wsUrl = `ws://127.0.0.1:${mission.port}/`;
  const live = connect(wsUrl);
  await waitFor(() => live.channels, 10000, "serverInfo and advertise");
  check(live.serverInfo.name === "swarmtwin-gateway", "serverInfo names the gateway");
  check(live.ws.protocol === "foxglove.websocket.v1", "the gateway selected subprotocol foxglove.websocket.v1");
  const topics = live.channels.map((c) => c.topic).sort();
  check(JSON.stringify(topics) === JSON.stringify(["swarmtwin/coverage_grid", "swarmtwin/robot/state", "swarmtwin/robot/states",
                                                  "swarmtwin/scene", "swarmtwin/twin/coverage_tile", "swarmtwin/twin/source",
                                                  "swarmtwin/twin/status"]),
        `advertise lists the seven channels (${topics.join(", ")})`);
  const schemaNames = Object.fromEntries(live.channels.map((c) => [c.topic, c.schemaName]));
  check(schemaNames["swarmtwin/scene"] === "foxglove.SceneUpdate" && schemaNames["swarmtwin/coverage_grid"] === "foxglove.Grid",
        "the scene and grid channels carry Foxglove's own schemas (foxglove.SceneUpdate, foxglove.Grid)");
  check(live.channels.every((c) => c.encoding === "json" && c.schemaEncoding === "jsonschema"), "every channel is JSON with a JSON Schema");
  live.subscribeAll();

  const final = await waitFor(() => {
    const status = [...live.latest("swarmtwin/twin/status", "mission_id").values()][0];
    return status && status.phase === "COMPLETE" && status;
  }, 120000, "a COMPLETE status on the status channel");
  await sleep(1500);  // the last robot states and tiles after COMPLETE
  check(live.errors.length === 0, `every live message matched its channel's schema (${[...live.byChannel.values()].reduce((n, l) => n + l.length, 0)} messages)${live.errors.length ? ": " + live.errors.slice(0, 3).join("; ") : ""}`);
  const cliStatus = await cliJson(["status"]);
  check(live.latest("swarmtwin/twin/source", "source_id").size === cliStatus.sources_confirmed,
        `the source channel carried the ${cliStatus.sources_confirmed} confirmed sources`);
  check(live.latest("swarmtwin/robot/state", "robot_id").size === 4, "the robot channel carried all 4 robots");
  const batches = live.byChannel.get("swarmtwin/robot/states") ?? [];
  const perRobot = live.byChannel.get("swarmtwin/robot/state").length;
  check(batches.length > 0 && batches.at(-1).robots.length === 4 && batches.length < perRobot,
        `the robot/states channel carried all 4 robots in ${batches.length} paced messages (robot/state: ${perRobot})`);
  const statusCount = live.byChannel.get("swarmtwin/twin/status").length;
  const tileCount = live.byChannel.get("swarmtwin/twin/coverage_tile").length;
  check(statusCount >= 5 && tileCount > 4, `the live client saw the mission progress: ${statusCount} status and ${tileCount} tile messages`);
  const tiles = live.latest("swarmtwin/twin/coverage_tile", "tile_id");
  check(tiles.size === 4, `the tile channel carried all ${tiles.size} tiles of the 2 m x 2 m surface`);
  check(final.coverage_fraction >= final.coverage_threshold, `the status channel's final coverage ${final.coverage_fraction.toFixed(3)} reached the threshold`);

  // A late joiner gets the whole current picture at once.
  const late = connect(wsUrl);
  await waitFor(() => late.channels, 10000, "the late joiner's advertise");
  late.subscribeAll();
  await waitFor(() => late.latest("swarmtwin/twin/coverage_tile", "tile_id").size === 4 &&
                      late.latest("swarmtwin/robot/state", "robot_id").size === 4 &&
                      late.latest("swarmtwin/twin/source", "source_id").size === cliStatus.sources_confirmed &&
                      late.latest("swarmtwin/twin/status", "mission_id").size === 1, 10000, "the late joiner's snapshot");
  check(late.errors.length === 0, "the late joiner's snapshot matched the schemas");
  const entities = new Set();
  await waitFor(() => {
    for (const u of late.byChannel.get("swarmtwin/scene") ?? []) for (const e of u.entities) entities.add(e.id);
    return [...entities].filter((id) => id.startsWith("tile-")).length === 4 &&
           [...entities].filter((id) => id.startsWith("robot-")).length === 4 &&
           [...entities].filter((id) => id.startsWith("source-")).length === cliStatus.sources_confirmed;
  }, 10000, "the late joiner's scene entities");
  check(true, `the foxglove.SceneUpdate channel drew ${entities.size} entities: 4 tiles, 4 robots, ${cliStatus.sources_confirmed} sources`);
  const grid = (late.byChannel.get("swarmtwin/coverage_grid") ?? []).at(-1);
  check(grid && grid.column_count === 32 && Buffer.from(grid.data, "base64").length === 32 * 32 * 4,
        "the foxglove.Grid channel holds the 32 x 32 raster of the four tiles as FLOAT32");
  const lateTiles = late.latest("swarmtwin/twin/coverage_tile", "tile_id");
  check([...tiles].every(([id, t]) => JSON.stringify(lateTiles.get(id).certainty) === JSON.stringify(t.certainty)),
        "the late joiner's tiles equal the live client's latest tiles");

  // Bad input is answered with a status message and leaves the session open.
  late.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 99, channelId: 77 }] }));
  late.ws.send("{not json");
  late.ws.send(JSON.stringify({ op: "setParameters", parameters: [] }));
  await waitFor(() => late.statuses.length >= 3, 5000, "three error status messages");
  check(late.statuses[0].level === 2 && late.statuses[0].message.startsWith("subscribe: unknown channel 77; channels are 1 (swarmtwin/twin/status)"),
        `an unknown channel is named in the error: "${late.statuses[0].message}"`);
  check(late.statuses[1].message.startsWith("malformed JSON message"), "malformed JSON is refused with a reason");
  check(late.statuses[2].message.includes('op "setParameters" is not supported'), "an unsupported op is refused with a reason");
  check(!late.closed, "the session stays open after bad input");
  late.ws.send("x".repeat(100000));
  await waitFor(() => late.closed, 5000, "the gateway to close a session that sent an oversized message");
  check(true, "an oversized message closes only that session");

  // Foreign origins and missing subprotocols are refused before any session exists.
  const foreign = connect(wsUrl, { origin: "http://evil.example" });
  const noProtocol = connect(wsUrl, { protocol: null });
  await waitFor(() => foreign.closed && noProtocol.closed, 5000, "refused upgrades to close");
  check(!foreign.opened && !noProtocol.opened, "a foreign Origin and a missing subprotocol are refused");
  const sdk = connect(wsUrl, { protocol: "foxglove.sdk.v1" });
  await waitFor(() => sdk.channels, 5000, "a foxglove.sdk.v1 client's advertise");
  check(sdk.ws.protocol === "foxglove.sdk.v1", "the subprotocol foxglove.sdk.v1 is accepted too");
  sdk.client.close();

  // Many open/close cycles: nothing crashes and memory returns to its level.
  const gatewayPid = mission.children.find((c) => c.name === "gateway").pid;
  const rssKiB = () => Number(readFileSync(`/proc/${gatewayPid}/status`, "utf8").match(/VmRSS:\s+(\d+)/)[1]);
  const cycles = Number(process.env.GATEWAY_CYCLES ?? 2000);
  const cycle = async (n) => {
    for (let i = 0; i < n; ++i) {
      const ws = new WebSocket(wsUrl, ["foxglove.websocket.v1"]);
      await new Promise((resolve) => {
        ws.on("message", () => { ws.close(); });
        ws.on("close", resolve);
        ws.on("error", resolve);
      });
    }
  };
  await cycle(200);  // warm up: thread stacks and allocator arenas reach their working size
  const before = rssKiB();
  const started = Date.now();
  await cycle(cycles);
  await waitFor(async () => (await (await fetch(mission.url + "metrics")).text()).includes("swarmtwin_gateway_clients 1"),
                10000, "the client gauge to return to the one live client");
  const after = rssKiB();
  check(after - before < 16 * 1024, `${cycles} open/close cycles in ${Date.now() - started} ms: gateway RSS ${before} -> ${after} KiB`);
  check(!live.closed && live.errors.length === 0, "the live client stayed connected throughout");
  live.client.close();
});
