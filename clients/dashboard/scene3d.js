// The surface in 3D (three.js): the twin's own embedding as a mesh (vertices from /api/scene),
// textured with the heat map's raster canvas, obstacles as outlines, robots as arrows with a short
// track, true sources as grey balls and confirmed sources as red pins. World frame W, metres.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const kTrackPoints = 120;

export class Surface3D {
  constructor(container, scene, heatmap) {
    this.scene = scene;
    this.heatmap = heatmap;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.renderer.setSize(container.clientWidth, container.clientHeight);
    this.renderer.setClearColor(0x10131a);
    container.appendChild(this.renderer.domElement);
    this.world = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, container.clientWidth / container.clientHeight, 0.01, 100);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.texture = new THREE.CanvasTexture(heatmap.raster);
    this.texture.magFilter = THREE.NearestFilter;
    this.texture.minFilter = THREE.NearestFilter;
    this.texture.colorSpace = THREE.SRGBColorSpace;
    this.robots = new Map();
    this.sourcePins = new Map();
    this.buildSurface();
    new ResizeObserver(() => {
      this.renderer.setSize(container.clientWidth, container.clientHeight);
      this.camera.aspect = container.clientWidth / container.clientHeight;
      this.camera.updateProjectionMatrix();
      this.dirty = true;
    }).observe(container);
    // Drawn on demand (new data, orbiting, resizing), not every frame: software WebGL stays cheap.
    this.controls.addEventListener("change", () => { this.dirty = true; });
    const loop = () => {
      if (this.dirty || this.heatmap.dirty || this.heatmap.version !== this.textureVersion) this.render();
      requestAnimationFrame(loop);
    };
    this.dirty = true;
    requestAnimationFrame(loop);
  }

  // Surface embedding uv -> W, as the twin's CylinderSurface / PlaneSurface::PointAt.
  pointAt(u, v, lift = 0) {
    const s = this.scene.surface;
    if (s && s.kind === "cylinder") {
      const a = u / s.radius_m, r = s.radius_m + lift;
      return new THREE.Vector3(r * Math.cos(a), r * Math.sin(a), v);
    }
    return new THREE.Vector3(u, v, lift);
  }

  buildSurface() {
    if (this.mesh) { this.world.remove(this.mesh); this.mesh.geometry.dispose(); }
    const s = this.scene.surface;
    let nu, nv, positions;
    if (s) {
      nu = s.mesh.segments_u; nv = s.mesh.segments_v; positions = s.mesh.positions_W;
    } else {
      nu = 1; nv = 1;
      const U = this.heatmap.uLength || 1, V = this.heatmap.vLength || 1;
      positions = [0, 0, 0, U, 0, 0, 0, V, 0, U, V, 0];
    }
    const geometry = new THREE.BufferGeometry();
    const uvs = [], index = [];
    for (let j = 0; j <= nv; ++j) for (let i = 0; i <= nu; ++i) uvs.push(i / nu, j / nv);
    for (let j = 0; j < nv; ++j) for (let i = 0; i < nu; ++i) {
      const a = j * (nu + 1) + i, b = a + 1, c = a + nu + 1, d = c + 1;
      index.push(a, b, d, a, d, c);
    }
    geometry.setAttribute("position", new THREE.Float32BufferAttribute(positions, 3));
    geometry.setAttribute("uv", new THREE.Float32BufferAttribute(uvs, 2));
    geometry.setIndex(index);
    geometry.computeBoundingSphere();
    // Unlit: the cells show exactly the colour map's colours.
    this.mesh = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ map: this.texture, side: THREE.DoubleSide }));
    this.world.add(this.mesh);
    for (const o of this.scene.obstacles ?? []) {
      const pts = [];
      const edge = (u0, v0, u1, v1) => { for (let k = 0; k <= 10; ++k) pts.push(this.pointAt(u0 + (u1 - u0) * k / 10, v0 + (v1 - v0) * k / 10, 0.01)); };
      edge(o.u_min_m, o.v_min_m, o.u_max_m, o.v_min_m); edge(o.u_max_m, o.v_min_m, o.u_max_m, o.v_max_m);
      edge(o.u_max_m, o.v_max_m, o.u_min_m, o.v_max_m); edge(o.u_min_m, o.v_max_m, o.u_min_m, o.v_min_m);
      this.world.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: 0xffffff })));
    }
    for (const t of this.scene.true_sources ?? []) {
      const ball = new THREE.Mesh(new THREE.SphereGeometry(0.04, 16, 12), new THREE.MeshBasicMaterial({ color: 0xbbbbbb }));
      ball.position.copy(this.pointAt(t.uv[0], t.uv[1], 0.04));
      this.world.add(ball);
    }
    const sphere = geometry.boundingSphere;
    this.controls.target.copy(sphere.center);
    const normal = this.pointAt((s ? s.u_length_m : 1) / 2, 0, 1).sub(this.pointAt((s ? s.u_length_m : 1) / 2, 0, 0));
    this.camera.position.copy(sphere.center).addScaledVector(normal.normalize(), sphere.radius * 2.6).add(new THREE.Vector3(0, 0, -sphere.radius * 0.6));
    this.camera.up.set(0, 0, 1);
    this.controls.update();
    this.dirty = true;
  }

  updateRobot(r) {
    this.dirty = true;
    let entry = this.robots.get(r.robot_id);
    if (!entry) {
      const arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.25, 0xff7f0e, 0.1, 0.07);
      const track = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0xff4fd8 }));
      this.world.add(arrow); this.world.add(track);
      entry = { arrow, track, points: [] };
      this.robots.set(r.robot_id, entry);
    }
    const [u, v] = r.uv;
    const at = this.pointAt(u, v, 0.02);
    const ahead = this.pointAt(u + 0.05 * Math.cos(r.heading_rad), v + 0.05 * Math.sin(r.heading_rad), 0.02);
    entry.arrow.position.copy(at);
    entry.arrow.setDirection(ahead.sub(at).normalize());
    entry.arrow.setColor(r.lost ? 0x888888 : r.state === "PAUSED" ? 0x4fc3f7 : 0xff7f0e);
    const last = entry.points[entry.points.length - 1];
    if (!last || last.distanceTo(at) > 0.01) {
      entry.points.push(at.clone());
      if (entry.points.length > kTrackPoints) entry.points.shift();
      entry.track.geometry.dispose();
      entry.track.geometry = new THREE.BufferGeometry().setFromPoints(entry.points);
    }
  }

  // Removes every robot (with its track) and confirmed source (the timeline moved to another time).
  clearMission() {
    for (const { arrow, track } of this.robots.values()) { this.world.remove(arrow); this.world.remove(track); track.geometry.dispose(); }
    for (const pin of this.sourcePins.values()) this.world.remove(pin);
    this.robots.clear();
    this.sourcePins.clear();
    this.dirty = true;
  }

  updateSource(s) {
    this.dirty = true;
    if (this.sourcePins.has(s.source_id)) return;
    const pin = new THREE.Group();
    const base = this.pointAt(s.uv[0], s.uv[1], 0), top = this.pointAt(s.uv[0], s.uv[1], 0.25);
    pin.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints([base, top]), new THREE.LineBasicMaterial({ color: 0xd62728 })));
    const head = new THREE.Mesh(new THREE.SphereGeometry(0.05, 16, 12), new THREE.MeshBasicMaterial({ color: 0xd62728 }));
    head.position.copy(top);
    pin.add(head);
    this.world.add(pin);
    this.sourcePins.set(s.source_id, pin);
  }

  render() {
    this.dirty = false;
    this.heatmap.flush();
    if (this.heatmap.version !== this.textureVersion) { this.texture.needsUpdate = true; this.textureVersion = this.heatmap.version; }
    this.renderer.render(this.world, this.camera);
    this.frames = (this.frames ?? 0) + 1;
  }
}
