// The unrolled coverage raster: one pixel per map cell (u right, v up), coloured with the colour
// map of surface.svg that /api/scene carries (one colour per tile level 0..250), drawn on the 2D
// canvas with obstacles, robots and sources on top. Its raster canvas is also the 3D mesh's texture.
export class HeatMap {
  constructor(canvas, scene) {
    this.canvas = canvas;
    this.scene = scene;
    this.levels = scene.colour_map.levels.map(hexToRgb);
    this.noCell = hexToRgb(scene.colour_map.no_cell_colour);
    const s = scene.surface;
    this.cellM = scene.cell_m ?? 0.1;
    this.uLength = s ? s.u_length_m : 0;
    this.vLength = s ? s.v_length_m : 0;
    this.raster = document.createElement("canvas");
    this.resize(Math.max(1, Math.round(this.uLength / this.cellM)), Math.max(1, Math.round(this.vLength / this.cellM)));
    this.onResize = null;
  }

  resize(pixelsU, pixelsV) {
    this.pixelsU = pixelsU;
    this.pixelsV = pixelsV;
    this.raster.width = pixelsU;
    this.raster.height = pixelsV;
    const ctx = this.raster.getContext("2d");
    ctx.fillStyle = `rgb(${this.levels[0].join(",")})`;
    ctx.fillRect(0, 0, pixelsU, pixelsV);
    this.image = ctx.getImageData(0, 0, pixelsU, pixelsV);
  }

  // Forgets every tile (the timeline moved to another time): all cells back to level 0.
  clear() {
    this.resize(this.pixelsU, this.pixelsV);
    this.dirty = true;
  }

  // A coverage tile message (the gateway's swarmtwin/twin/coverage_tile channel).
  applyTile(tile) {
    if (!this.scene.surface) {
      // No scenario: the plane grows to hold every tile.
      this.cellM = tile.cell_m;
      const u = (tile.tile_u + 1) * tile.cells_u, v = (tile.tile_v + 1) * tile.cells_v;
      if (u > this.pixelsU || v > this.pixelsV) {
        const old = this.image, oldU = this.pixelsU, oldV = this.pixelsV;
        this.resize(Math.max(u, this.pixelsU), Math.max(v, this.pixelsV));
        for (let y = 0; y < oldV; ++y) for (let x = 0; x < oldU; ++x) {
          const from = ((oldV - 1 - y) * oldU + x) * 4, to = ((this.pixelsV - 1 - y) * this.pixelsU + x) * 4;
          for (let k = 0; k < 4; ++k) this.image.data[to + k] = old.data[from + k];
        }
        this.uLength = this.pixelsU * this.cellM;
        this.vLength = this.pixelsV * this.cellM;
        if (this.onResize) this.onResize();
      }
    }
    const data = this.image.data;
    for (let j = 0; j < tile.cells_v; ++j) {
      const pv = tile.tile_v * tile.cells_v + j;
      if (pv >= this.pixelsV) break;
      for (let i = 0; i < tile.cells_u; ++i) {
        const pu = tile.tile_u * tile.cells_u + i;
        if (pu >= this.pixelsU) break;
        const level = tile.certainty[j * tile.cells_u + i];
        const rgb = level <= this.scene.colour_map.max_level ? this.levels[level] : this.noCell;
        const at = ((this.pixelsV - 1 - pv) * this.pixelsU + pu) * 4;  // row 0 is the top (largest v)
        data[at] = rgb[0]; data[at + 1] = rgb[1]; data[at + 2] = rgb[2]; data[at + 3] = 255;
      }
    }
    this.dirty = true;
  }

  flush() {
    if (!this.dirty) return false;
    this.raster.getContext("2d").putImageData(this.image, 0, 0);
    this.dirty = false;
    this.version = (this.version ?? 0) + 1;
    return true;
  }

  draw(robots, sources) {
    this.flush();
    const ctx = this.canvas.getContext("2d");
    const W = this.canvas.width, H = this.canvas.height;
    const scale = Math.min(W / Math.max(this.uLength, 1e-9), H / Math.max(this.vLength, 1e-9));
    const w = this.uLength * scale, h = this.vLength * scale;
    const X = (u) => u * scale, Y = (v) => h - v * scale;
    ctx.clearRect(0, 0, W, H);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(this.raster, 0, 0, this.pixelsU, this.pixelsV, 0, 0, this.pixelsU * this.cellM * scale, this.pixelsV * this.cellM * scale);
    ctx.strokeStyle = "#333"; ctx.lineWidth = 1;
    ctx.strokeRect(0.5, 0.5, w - 1, h - 1);
    ctx.strokeStyle = "#000"; ctx.lineWidth = 2;
    for (const o of this.scene.obstacles ?? []) ctx.strokeRect(X(o.u_min_m), Y(o.v_max_m), (o.u_max_m - o.u_min_m) * scale, (o.v_max_m - o.v_min_m) * scale);
    ctx.strokeStyle = "#fff"; ctx.lineWidth = 2;
    for (const t of this.scene.true_sources ?? []) {
      const x = X(t.uv[0]), y = Y(t.uv[1]);
      ctx.beginPath(); ctx.moveTo(x - 7, y - 7); ctx.lineTo(x + 7, y + 7); ctx.moveTo(x + 7, y - 7); ctx.lineTo(x - 7, y + 7); ctx.stroke();
    }
    for (const s of sources.values()) {
      ctx.fillStyle = "#d62728"; ctx.strokeStyle = "#fff";
      ctx.beginPath(); ctx.arc(X(s.uv[0]), Y(s.uv[1]), 6, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    }
    for (const r of robots.values()) {
      const x = X(r.uv[0]), y = Y(r.uv[1]);
      ctx.fillStyle = r.lost ? "#999" : "#ff7f0e"; ctx.strokeStyle = "#000"; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.arc(x, y, 4, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + 10 * Math.cos(r.heading_rad), y - 10 * Math.sin(r.heading_rad)); ctx.stroke();
    }
  }
}

export function hexToRgb(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

export function drawLegend(canvas, scene) {
  const ctx = canvas.getContext("2d");
  const levels = scene.colour_map.levels;
  for (let x = 0; x < canvas.width; ++x) {
    ctx.fillStyle = levels[Math.round((x / (canvas.width - 1)) * (levels.length - 1))];
    ctx.fillRect(x, 0, 1, canvas.height);
  }
}
