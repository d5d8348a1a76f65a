// report.html's script (dataprep/render/html_report.h; the data format is in
// docs/formats.md#reporthtml). No dependencies: DOM, canvas 2-D and SVG only. Every
// string of the data is set as text (append / textContent), never parsed as markup.
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('mg-data').textContent);
  const sk = data.skeleton;
  const SVG = 'http://www.w3.org/2000/svg';
  const COND = '#f59614', CONTACT = '#28a046', GRID = '#e1e1e6', TRAIL = '#9fb3ee';
  const SERIES = ['#2850d7', '#f59614', '#28a046', '#d72828'];
  const VIEW = 320;  // pixels per figure

  function el(tag, cls, ...children) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    for (const c of children) e.append(c);
    return e;
  }

  function bytesOf(b64) {
    const s = atob(b64);
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
    return out;
  }

  // (frames * J * 3) positions, decoded exactly as html_report.cpp's quantizer states.
  function decodeJoints(fig) {
    const bytes = bytesOf(fig.joints);
    const view = new DataView(bytes.buffer);
    const n = bytes.length / 2;
    const out = new Float64Array(n);
    for (let i = 0; i < n; ++i) {
      const c = i % 3;
      out[i] = fig.lo[c] + view.getUint16(2 * i, true) * fig.step[c];
    }
    return out;
  }

  // ---- tables -------------------------------------------------------------------------
  function table(t) {
    const box = el('div', 'card');
    box.append(el('h3', '', t.title));
    const tab = el('table');
    const head = el('tr');
    for (const h of t.header) head.append(el('th', '', h));
    tab.append(el('thead', '', head));
    const body = el('tbody');
    for (const row of t.rows) {
      const tr = el('tr');
      row.forEach((cell, i) => tr.append(el('td', i > 0 && /^[-+–\d.]/.test(cell) ? 'num' : '', cell)));
      body.append(tr);
    }
    tab.append(body);
    box.append(tab);
    if (t.note) box.append(el('p', 'note', t.note));
    return box;
  }

  // ---- charts (inline SVG) --------------------------------------------------------------
  function ticks(lo, hi) {  // the rule of dataprep/render/chart.cpp
    if (!(hi > lo)) return [lo];
    const raw = (hi - lo) / 5, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    let step = mag;
    for (const m of [1, 2, 5, 10]) if (m * mag >= raw) { step = m * mag; break; }
    const out = [];
    for (let t = Math.floor(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push(Math.abs(t) < step * 1e-9 ? 0 : t);
    if (out[out.length - 1] < hi) out.push(out[out.length - 1] + step);
    return out;
  }
  function tickLabel(v, step) {
    const a = Math.abs(v);
    if (v === 0) return '0';
    if (a >= 1e5 || a < 1e-3) return v.toExponential(Math.max(0, Math.floor(Math.log10(a)) - Math.floor(Math.log10(step))));
    return step >= 1 ? v.toFixed(0) : v.toFixed(Math.min(6, Math.ceil(-Math.log10(step))));
  }
  function svg(tag, attrs) {
    const e = document.createElementNS(SVG, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    return e;
  }
  function chart(c) {
    const W = 460, H = 230, L = 58, R = 12, T = 28, B = 34, pw = W - L - R, ph = H - T - B;
    const s = svg('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}`, role: 'img' });
    const title = svg('text', { x: L, y: 16, 'font-size': 13, 'font-weight': 600 });
    title.textContent = c.title;
    s.append(title);
    let xlo = Infinity, xhi = -Infinity, ylo = Infinity, yhi = -Infinity;
    for (const se of c.series) se.x.forEach((x, i) => {
      const y = se.y[i];
      if (x === null || y === null) return;
      xlo = Math.min(xlo, x); xhi = Math.max(xhi, x); ylo = Math.min(ylo, y); yhi = Math.max(yhi, y);
    });
    s.append(svg('line', { x1: L, y1: T, x2: L, y2: T + ph, stroke: '#5a5a5a' }));
    s.append(svg('line', { x1: L, y1: T + ph, x2: L + pw, y2: T + ph, stroke: '#5a5a5a' }));
    if (!(xlo <= xhi)) return s;
    const pad = (lo, hi) => hi - lo < 1e-12 * Math.max(1, Math.abs(hi))
      ? [lo - 0.5 * Math.max(1e-3, Math.abs(lo)), hi + 0.5 * Math.max(1e-3, Math.abs(hi))] : [lo, hi];
    [xlo, xhi] = pad(xlo, xhi); [ylo, yhi] = pad(ylo, yhi);
    const yt = ticks(ylo, yhi), xt = ticks(xlo, xhi);
    ylo = Math.min(ylo, yt[0]); yhi = Math.max(yhi, yt[yt.length - 1]);
    const px = (x) => L + (x - xlo) / (xhi - xlo) * pw, py = (y) => T + ph - (y - ylo) / (yhi - ylo) * ph;
    const ys = yt.length > 1 ? yt[1] - yt[0] : 1, xs = xt.length > 1 ? xt[1] - xt[0] : 1;
    for (const t of yt) {
      s.append(svg('line', { x1: L + 1, y1: py(t), x2: L + pw, y2: py(t), stroke: GRID }));
      const l = svg('text', { x: L - 5, y: py(t) + 4, 'font-size': 10, 'text-anchor': 'end', fill: '#5a5a5a' });
      l.textContent = tickLabel(t, ys);
      s.append(l);
    }
    for (const t of xt) {
      if (t < xlo || t > xhi) continue;
      const l = svg('text', { x: px(t), y: T + ph + 14, 'font-size': 10, 'text-anchor': 'middle', fill: '#5a5a5a' });
      l.textContent = tickLabel(t, xs);
      s.append(l);
    }
    const xl = svg('text', { x: L + pw, y: H - 4, 'font-size': 10, 'text-anchor': 'end', fill: '#5a5a5a' });
    xl.textContent = c.x_label;
    s.append(xl);
    let lx = L + 10 + 7.5 * c.title.length + 12;
    c.series.forEach((se, k) => {
      const color = SERIES[k % SERIES.length];
      let pts = [];
      const flush = () => {
        if (pts.length > 1) s.append(svg('polyline', { points: pts.join(' '), fill: 'none', stroke: color, 'stroke-width': 1.6 }));
        else if (pts.length === 1) { const [x, y] = pts[0].split(','); s.append(svg('circle', { cx: x, cy: y, r: 2.5, fill: color })); }
        pts = [];
      };
      se.x.forEach((x, i) => {
        const y = se.y[i];
        if (x === null || y === null) return;  // sparse columns: the finite points joined
        pts.push(`${px(x).toFixed(1)},${py(y).toFixed(1)}`);
      });
      flush();
      s.append(svg('rect', { x: lx, y: 9, width: 12, height: 3, fill: color }));
      const name = svg('text', { x: lx + 16, y: 15, 'font-size': 11, fill: '#5a5a5a' });
      name.textContent = se.name;
      s.append(name);
      lx += 16 + 6.5 * se.name.length + 14;
    });
    return s;
  }

  // ---- the player -----------------------------------------------------------------------
  function Player(sample, index) {
    this.sample = sample;
    this.figs = sample.figures.map((f) => {
      const contacts = f.contacts ? bytesOf(f.contacts) : null;
      const joints = decodeJoints(f);
      let ground = 0;  // the camera looks at the median root height
      const heights = [];
      for (let t = 0; t < f.frames; ++t) heights.push(joints[t * sk.joints * 3 + 1]);
      heights.sort((a, b) => a - b);
      if (heights.length) ground = heights[heights.length >> 1];
      return { label: f.label, frames: f.frames, joints, contacts, cond: new Set(f.condition_frames), center: ground };
    });
    this.frames = Math.max(1, ...this.figs.map((f) => f.frames));
    this.frame = 0;       // fractional while playing
    this.playing = false;
    this.speed = 1;
    this.resetView();
    this.build(index);
    this.draw();
  }
  Player.prototype.resetView = function () { this.az = 0.6; this.el = 0.3; this.dist = 4.2; };
  Player.prototype.build = function (index) {
    const n = Math.max(1, this.figs.length);
    const box = el('div', 'player');
    this.canvas = el('canvas', 'view');
    this.canvas.width = VIEW * n; this.canvas.height = VIEW;
    this.canvas.id = `player-${index}`;
    this.canvas.dataset.sample = String(index);
    this.timeline = el('canvas', 'timeline');
    this.timeline.width = VIEW * n; this.timeline.height = 10 + 8 * n;
    this.button = el('button', '', 'Play');
    this.slider = el('input');
    Object.assign(this.slider, { type: 'range', min: 0, max: this.frames - 1, step: 1, value: 0 });
    this.speedSel = el('select');
    for (const s of [0.25, 0.5, 1, 2]) {
      const o = el('option', '', `${s}×`);
      o.value = String(s);
      if (s === 1) o.selected = true;
      this.speedSel.append(o);
    }
    this.label = el('span', 'frame');
    const reset = el('button', '', 'Reset view');
    box.append(this.canvas, this.timeline, el('div', 'controls', this.button, this.slider, this.speedSel, reset, this.label));
    const legend = el('div', 'legend');
    const sw = (color, text) => { const s = el('span', 'swatch'); s.style.background = color; legend.append(s, text); };
    sw(sk.chain_colors[0] || '#d72828', 'right limbs');
    sw(sk.chain_colors[1] || '#2850d7', 'left limbs');
    sw(COND, 'condition frame');
    sw(CONTACT, 'foot contact');
    box.append(legend);
    this.root = box;

    box.addEventListener('pointerdown', () => { active = this; });
    this.button.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    this.slider.addEventListener('input', () => this.seek(Number(this.slider.value)));
    this.speedSel.addEventListener('change', () => { this.speed = Number(this.speedSel.value); });
    reset.addEventListener('click', () => { this.resetView(); this.draw(); });
    let drag = null;
    this.canvas.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; this.canvas.setPointerCapture(e.pointerId); });
    this.canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      this.az -= (e.clientX - drag[0]) * 0.01;
      this.el = Math.max(-0.2, Math.min(1.45, this.el + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY];
      this.draw();
    });
    this.canvas.addEventListener('pointerup', () => { drag = null; });
    this.canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.dist = Math.max(1.2, Math.min(20, this.dist * Math.exp(e.deltaY * 0.001)));
      this.draw();
    }, { passive: false });
    const seekAt = (e) => {
      const r = this.timeline.getBoundingClientRect();
      this.seek(Math.round((e.clientX - r.left) / r.width * (this.frames - 1)));
    };
    let scrub = false;
    this.timeline.addEventListener('pointerdown', (e) => { scrub = true; seekAt(e); });
    this.timeline.addEventListener('pointermove', (e) => { if (scrub) seekAt(e); });
    window.addEventListener('pointerup', () => { scrub = false; });
  };
  Player.prototype.play = function () { this.playing = true; this.button.textContent = 'Pause'; };
  Player.prototype.pause = function () { this.playing = false; this.button.textContent = 'Play'; this.frame = Math.floor(this.frame); this.draw(); };
  Player.prototype.seek = function (f) {
    this.frame = Math.max(0, Math.min(this.frames - 1, Math.floor(f)));
    this.draw();
  };
  Player.prototype.tick = function (dt) {
    if (!this.playing) return;
    this.frame += dt * data.fps * this.speed;
    if (this.frame >= this.frames) this.frame %= this.frames;  // loops
    this.draw();
  };
  Player.prototype.draw = function () {
    const g = this.canvas.getContext('2d');
    g.clearRect(0, 0, this.canvas.width, this.canvas.height);
    const f = Math.floor(this.frame);
    this.figs.forEach((fig, k) => this.drawFigure(g, fig, k * VIEW, Math.min(f, fig.frames - 1)));
    this.drawTimeline(f);
    this.slider.value = String(f);
    this.label.textContent = `frame ${f + 1} / ${this.frames} · ${(f / data.fps).toFixed(2)} s`;
  };
  Player.prototype.drawFigure = function (g, fig, x0, t) {
    const J = sk.joints, P = fig.joints, base = t * J * 3;
    const rx = P[base], rz = P[base + 2];
    // Orbit camera around the figure's root on the ground (it follows the root).
    const ce = Math.cos(this.el), se = Math.sin(this.el), ca = Math.cos(this.az), sa = Math.sin(this.az);
    const tx = rx, ty = fig.center, tz = rz;
    const cx = tx + this.dist * ce * sa, cy = ty + this.dist * se, cz = tz + this.dist * ce * ca;
    let fx = tx - cx, fy = ty - cy, fz = tz - cz;
    const fl = Math.hypot(fx, fy, fz); fx /= fl; fy /= fl; fz /= fl;
    let rx_ = -fz, rz_ = fx;  // right = forward x up(0,1,0)
    const rl = Math.hypot(rx_, rz_) || 1; rx_ /= rl; rz_ /= rl;
    const ux = -rz_ * fy, uy = rz_ * fx - rx_ * fz, uz = rx_ * fy;  // up = right x forward
    const focal = VIEW / (2 * Math.tan(0.35));
    const project = (x, y, z) => {
      const dx = x - cx, dy = y - cy, dz = z - cz;
      const depth = Math.max(0.05, dx * fx + dy * fy + dz * fz);
      return [x0 + VIEW / 2 + focal * (dx * rx_ + dz * rz_) / depth, VIEW / 2 - focal * (dx * ux + dy * uy + dz * uz) / depth];
    };
    g.save();
    g.beginPath(); g.rect(x0, 0, VIEW, VIEW); g.clip();
    g.lineWidth = 1; g.strokeStyle = GRID;  // ground grid, 0.5 m
    const gx = Math.round(rx * 2) / 2, gz = Math.round(rz * 2) / 2;
    for (let i = -6; i <= 6; ++i) {
      let a = project(gx + i * 0.5, 0, gz - 3), b = project(gx + i * 0.5, 0, gz + 3);
      g.beginPath(); g.moveTo(a[0], a[1]); g.lineTo(b[0], b[1]); g.stroke();
      a = project(gx - 3, 0, gz + i * 0.5); b = project(gx + 3, 0, gz + i * 0.5);
      g.beginPath(); g.moveTo(a[0], a[1]); g.lineTo(b[0], b[1]); g.stroke();
    }
    g.strokeStyle = TRAIL; g.lineWidth = 2; g.beginPath();  // root trajectory up to now
    for (let u = 0; u <= t; ++u) {
      const p = project(P[u * J * 3], 0, P[u * J * 3 + 2]);
      if (u === 0) g.moveTo(p[0], p[1]); else g.lineTo(p[0], p[1]);
    }
    g.stroke();
    const cond = fig.cond.has(t);
    g.lineCap = 'round';
    sk.chains.forEach((chain, c) => {
      g.strokeStyle = cond ? COND : sk.chain_colors[c];
      g.lineWidth = cond ? 4 : 3;
      g.beginPath();
      chain.forEach((j, i) => {
        const p = project(P[base + 3 * j], P[base + 3 * j + 1], P[base + 3 * j + 2]);
        if (i === 0) g.moveTo(p[0], p[1]); else g.lineTo(p[0], p[1]);
      });
      g.stroke();
    });
    if (fig.contacts) {
      sk.feet.forEach((j, k) => {
        const p = project(P[base + 3 * j], P[base + 3 * j + 1], P[base + 3 * j + 2]);
        g.beginPath(); g.arc(p[0], p[1], 4.5, 0, 2 * Math.PI);
        if (fig.contacts[t] >> k & 1) { g.fillStyle = CONTACT; g.fill(); } else { g.strokeStyle = '#b4b4b4'; g.lineWidth = 1; g.stroke(); }
      });
    }
    g.fillStyle = '#1d1d1f'; g.font = '13px system-ui, sans-serif';
    g.fillText(fig.label, x0 + 10, 20);
    if (cond) { g.fillStyle = COND; g.fillText('condition', x0 + 10, 38); }
    if (t < Math.floor(this.frame)) { g.fillStyle = '#6b6b70'; g.fillText('ended', x0 + VIEW - 50, 20); }
    g.restore();
  };
  Player.prototype.drawTimeline = function (f) {
    const g = this.timeline.getContext('2d'), W = this.timeline.width, H = this.timeline.height;
    g.clearRect(0, 0, W, H);
    const x = (u) => (this.frames > 1 ? u / (this.frames - 1) : 0) * (W - 2) + 1;
    this.figs.forEach((fig, k) => {
      const y = 4 + 8 * k;
      g.fillStyle = '#e6e6ea'; g.fillRect(1, y, x(fig.frames - 1) - 1, 6);
      g.fillStyle = COND;
      for (const c of fig.cond) g.fillRect(x(c) - 1, y, 3, 6);
    });
    g.fillStyle = '#1d1d1f'; g.fillRect(x(f) - 1, 0, 2, H);
  };

  // ---- the page -------------------------------------------------------------------------
  const app = document.getElementById('app');
  const header = el('header', '', el('h1', '', data.title), el('div', 'subtitle', data.subtitle));
  for (const p of data.notes) header.append(el('p', '', p));
  const nav = el('nav');
  const main = el('main');
  const section = (id, title) => {
    const s = el('section');
    s.id = id;
    s.append(el('h2', '', title));
    const a = el('a', '', title);
    a.href = `#${id}`;
    nav.append(a);
    main.append(s);
    return s;
  };
  header.append(nav);
  app.append(header, main);

  const players = [];  // by sample index; a sample whose answer decoded to nothing has none
  let active = null;   // the player the keys act on: the last one clicked
  window.addEventListener('keydown', (e) => {
    const p = active;
    if (!p || e.target.closest('input, select, button')) return;
    if (e.key === ' ') { p.playing ? p.pause() : p.play(); e.preventDefault(); }
    if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      p.pause();
      p.seek(p.frame + (e.key === 'ArrowRight' ? 1 : -1));
      e.preventDefault();
    }
  });
  if (data.samples.length) {
    const s = section('samples', 'Samples');
    s.append(el('p', 'note', `Drag a figure to orbit, scroll to zoom; after a click on a player, space plays or ` +
      `pauses and the arrow keys step one frame. Joints are stored with ${data.quantization.bits}-bit ` +
      `quantization per figure and axis (largest error ${(data.quantization.max_error_m * 1000).toFixed(3)} mm).`));
    data.samples.forEach((sample, i) => {
      const card = el('div', 'card');
      card.dataset.sample = String(i);
      const h = el('h3', '', sample.name);
      h.append(el('span', 'task', sample.task));
      card.append(h, el('p', 'caption', sample.caption));
      card.append(el('div', sample.parsed ? 'status ok' : 'status bad',
        sample.parsed ? 'answer parsed' : `answer did not parse: ${sample.error}`));
      if (sample.condition.length) card.append(el('div', 'codes', `condition: ${sample.condition.join(',')}`));
      const codes = el('div', 'codes');
      sample.codes.forEach((c, k) => {
        if (k) codes.append(',');
        codes.append(sample.condition_code[k] ? el('span', 'cond', String(c)) : String(c));
      });
      card.append(codes);
      if (sample.figures.length) {
        const p = new Player(sample, i);
        players[i] = p;
        card.append(p.root);
      }
      s.append(card);
    });
  }
  if (data.tables.length) {
    const s = section('metrics', 'Metrics');
    for (const t of data.tables) s.append(table(t));
  }
  if (data.curves.length) {
    const s = section('curves', 'Training curves');
    for (const group of data.curves) {
      const card = el('div', 'card');
      card.append(el('h3', '', group.title));
      const box = el('div', 'charts');
      for (const c of group.charts) box.append(chart(c));
      card.append(box);
      s.append(card);
    }
  }

  let last = null;
  const loop = (now) => {
    const dt = last === null ? 0 : Math.min(0.1, (now - last) / 1000);
    last = now;
    for (const p of players) if (p) p.tick(dt);
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);
  players.forEach((p) => p && p.play());

  // For scripts and tests: the players (by sample index) and the decoded joints.
  window.mgReport = {
    samples: data.samples.length,
    players: () => players.flatMap((p, i) => (p ? [i] : [])),
    frames: (i) => players[i].frames,
    frame: (i) => Math.floor(players[i].frame),
    playing: (i) => players[i].playing,
    play: (i) => players[i].play(),
    pause: (i) => players[i].pause(),
    seek: (i, f) => players[i].seek(f),
    // Joints of figure k of sample i as [frame][joint][axis], in metres.
    joints: (i, k) => {
      const f = players[i].figs[k], J = sk.joints, out = [];
      for (let t = 0; t < f.frames; ++t) {
        const frame = [];
        for (let j = 0; j < J; ++j) frame.push(Array.from(f.joints.subarray((t * J + j) * 3, (t * J + j) * 3 + 3)));
        out.push(frame);
      }
      return out;
    },
    maxError: data.quantization.max_error_m,
  };
})();
