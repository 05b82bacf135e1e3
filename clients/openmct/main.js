// Open MCT with swarmtwin's plugin, against the gateway that served this page. The time conductor
// starts in real time (the last 15 minutes, UTC); a URL's tc.* parameters (fixed bounds) override it.
import { SwarmtwinPlugin } from "/openmct/swarmtwin.js";

const openmct = window.openmct;
const kMinute = 60 * 1000;

openmct.setAssetPath("/vendor/openmct/dist/");
openmct.install(openmct.plugins.Espresso());
openmct.install(openmct.plugins.UTCTimeSystem());
openmct.install(openmct.plugins.LADTable());
openmct.install(openmct.plugins.Conductor({
  menuOptions: [
    { name: "Realtime", timeSystem: "utc", clock: "local", clockOffsets: { start: -15 * kMinute, end: 5000 } },
    { name: "Fixed", timeSystem: "utc", bounds: { start: Date.now() - 30 * kMinute, end: Date.now() } },
  ],
}));
openmct.install(SwarmtwinPlugin({ baseUrl: window.location.origin }));
openmct.start(document.getElementById("app"));
window.swarmtwinReady = true;
