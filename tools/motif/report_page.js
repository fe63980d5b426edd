// SPDX-License-Identifier: MIT
// motif report page: reads the embedded data (the `motif mine --json` document plus sampled poses)
// and draws timelines, group cards with animated stick figures, the match overview and the run's
// parameters. Written without libraries: the page must open offline from a single file.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('motif-data').textContent);
  const mine = data.mine || {};
  const groups = mine.groups || [];
  const inputs = mine.inputs || [];
  const params = mine.params || {};
  const minedFps = params.fps || (inputs[0] && inputs[0].fps) || 120;
  const occsOf = (g) => g.occurrences || g.instances || [];
  const totalOccurrences = groups.reduce((n, g) => n + occsOf(g).length, 0);

  // ---------------------------------------------------------------- small helpers
  const PALETTE = ['#4e79a7', '#f28e2b', '#e15759', '#59a14f', '#b07aa1', '#edc948', '#76b7b2', '#ff9da7',
    '#9c755f', '#6b6ecf', '#2ca02c', '#d62728', '#17becf', '#bcbd22', '#8c564b', '#e377c2'];
  const groupColor = (i) => (i < PALETTE.length ? PALETTE[i] : 'hsl(' + ((i * 137.508) % 360).toFixed(0) + ' 55% 47%)');

  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function fmtNum(v) {
    if (typeof v !== 'number') return v === null ? '—' : String(v);
    if (Number.isInteger(v)) return v.toLocaleString('en-US');
    const a = Math.abs(v);
    if (a >= 1000) return Math.round(v).toLocaleString('en-US');
    if (a >= 100) return v.toFixed(1);
    if (a >= 1) return v.toFixed(2);
    return v.toPrecision(3);
  }
  const fmtS = (s) => (s < 10 ? s.toFixed(2) : s.toFixed(1)) + ' s';
  function fmtBytes(b) {
    if (b >= 1 << 30) return (b / (1 << 30)).toFixed(2) + ' GiB';
    if (b >= 1 << 20) return (b / (1 << 20)).toFixed(1) + ' MiB';
    if (b >= 1 << 10) return (b / (1 << 10)).toFixed(1) + ' KiB';
    return b + ' B';
  }
  const inputName = (i) => (data.inputs[i] ? data.inputs[i].name : 'input ' + i);
  const startS = (o) => (o.start_s !== undefined ? o.start_s : o.start / minedFps);
  const endS = (o) => (o.end_s !== undefined ? o.end_s : o.end / minedFps);
  function globalRange(o) {
    const first = (inputs[o.input] && inputs[o.input].first_frame) || 0;
    return [o.global_start !== undefined ? o.global_start : first + o.start,
      o.global_end !== undefined ? o.global_end : first + o.end];
  }
  const hasNum = (o, k) => o && typeof o[k] === 'number';
  const groupLabel = (g, gi) => 'Group ' + (g.id !== undefined ? g.id : gi);

  // ---------------------------------------------------------------- poses and kinematics
  function base64Buffer(s) {
    const bin = atob(s);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return bytes.buffer;
  }

  // One input's sampled poses (report.cc PoseTrack): fixed joints once, moving joints as int16 x, y, z.
  class Track {
    constructor(input) {
      const skel = data.skeletons[input.skeleton];
      this.joints = skel.parents.length;
      this.moving = input.track.moving;
      this.rest = new Float32Array(4 * this.joints);
      for (let k = 0; k < this.joints; ++k) this.rest[4 * k] = 1;
      for (const f of input.track.fixed) this.rest.set(f.slice(1, 5), 4 * f[0]);
      this.segments = input.track.segments;
    }
    segment(f) {
      let best = this.segments[0];
      for (const s of this.segments) if (s.start <= f) best = s;
      if (!best.rootArr) {  // decoded on first use, so a long report opens fast
        best.rootArr = new Float32Array(base64Buffer(best.root));
        best.rotArr = new Int16Array(base64Buffer(best.rot));
      }
      return best;
    }
    // Pose at fractional source frame f: q (w, x, y, z per joint) and the root position.
    pose(f, q, root) {
      const s = this.segment(f);
      const x = Math.min(Math.max((f - s.start) / s.step, 0), s.n - 1);
      const i0 = Math.floor(x), i1 = Math.min(s.n - 1, i0 + 1), t = x - i0;
      for (let c = 0; c < 3; ++c) root[c] = s.rootArr[3 * i0 + c] * (1 - t) + s.rootArr[3 * i1 + c] * t;
      q.set(this.rest);
      const m = this.moving.length, r = s.rotArr, k = 1 / 32767;
      for (let j = 0; j < m; ++j) {
        const a = 3 * (i0 * m + j), b = 3 * (i1 * m + j);
        const ax = r[a] * k, ay = r[a + 1] * k, az = r[a + 2] * k;
        const bx = r[b] * k, by = r[b + 1] * k, bz = r[b + 2] * k;
        const aw = Math.sqrt(Math.max(0, 1 - ax * ax - ay * ay - az * az));
        let bw = Math.sqrt(Math.max(0, 1 - bx * bx - by * by - bz * bz));
        const sign = aw * bw + ax * bx + ay * by + az * bz < 0 ? -1 : 1;  // nlerp on the short arc
        const w = aw * (1 - t) + sign * bw * t, qx = ax * (1 - t) + sign * bx * t;
        const qy = ay * (1 - t) + sign * by * t, qz = az * (1 - t) + sign * bz * t;
        const n = Math.hypot(w, qx, qy, qz) || 1;
        const o = 4 * this.moving[j];
        q[o] = w / n; q[o + 1] = qx / n; q[o + 2] = qy / n; q[o + 3] = qz / n;
      }
    }
  }
  const tracks = data.inputs.map((inp) => new Track(inp));

  function rotate(q, o, x, y, z, out, p) {  // out[p..p+2] = q[o..o+3] * (x, y, z)
    const w = q[o], qx = q[o + 1], qy = q[o + 2], qz = q[o + 3];
    const tx = 2 * (qy * z - qz * y), ty = 2 * (qz * x - qx * z), tz = 2 * (qx * y - qy * x);
    out[p] = x + w * tx + (qy * tz - qz * ty);
    out[p + 1] = y + w * ty + (qz * tx - qx * tz);
    out[p + 2] = z + w * tz + (qx * ty - qy * tx);
  }
  function mul(a, ao, b, bo, out, oo) {  // out = a * b (w, x, y, z)
    const aw = a[ao], ax = a[ao + 1], ay = a[ao + 2], az = a[ao + 3];
    const bw = b[bo], bx = b[bo + 1], by = b[bo + 2], bz = b[bo + 3];
    out[oo] = aw * bw - ax * bx - ay * by - az * bz;
    out[oo + 1] = aw * bx + ax * bw + ay * bz - az * by;
    out[oo + 2] = aw * by - ax * bz + ay * bw + az * bx;
    out[oo + 3] = aw * bz + ax * by - ay * bx + az * bw;
  }

  function sideOf(name) {
    if (/left/i.test(name) || /(^|[_.\s:-])l([_.\s:-]|$)/i.test(name) || /^L[A-Z]/.test(name) ||
        /^l(?!ower)[a-z]+$/.test(name)) return 'l';
    if (/right/i.test(name) || /(^|[_.\s:-])r([_.\s:-]|$)/i.test(name) || /^R[A-Z]/.test(name) ||
        /^r(?!oot)[a-z]+$/.test(name)) return 'r';
    return 'c';
  }

  // Forward kinematics of a skeleton: world positions of joints then end sites, BVH convention
  // (joint = parent position + parent global rotation * offset; the first root at the root position).
  class Rig {
    constructor(skel) {
      this.skel = skel;
      this.joints = skel.parents.length;
      this.ends = skel.end_sites.length;
      this.points = this.joints + this.ends;
      this.global = new Float32Array(4 * this.joints);
      this.firstRoot = Math.max(0, skel.parents.indexOf(-1));
      this.bones = [];
      const side = skel.names.map(sideOf);
      const len = (o) => Math.hypot(o[0], o[1], o[2]);
      for (let k = 0; k < this.joints; ++k) {
        const p = skel.parents[k];
        if (p >= 0 && len(skel.offsets[k]) > 1e-6) this.bones.push([p, k, side[k] === 'c' ? side[p] : side[k]]);
      }
      this.head = -1;
      for (let e = 0; e < this.ends; ++e) {
        const es = skel.end_sites[e];
        if (len(es.slice(1)) > 1e-6) this.bones.push([es[0], this.joints + e, side[es[0]]]);
        if (/head/i.test(skel.names[es[0]])) this.head = this.joints + e;
      }
      if (this.head < 0) this.head = skel.names.findIndex((n) => /head/i.test(n));
    }
    solve(q, root, out) {
      const s = this.skel, g = this.global;
      for (let k = 0; k < this.joints; ++k) {
        const p = s.parents[k], o = s.offsets[k];
        if (p < 0) {
          g.set(q.subarray(4 * k, 4 * k + 4), 4 * k);
          if (k === this.firstRoot) out.set(root, 3 * k);
          else out.set(o, 3 * k);
        } else {
          mul(g, 4 * p, q, 4 * k, g, 4 * k);
          rotate(g, 4 * p, o[0], o[1], o[2], out, 3 * k);
          out[3 * k] += out[3 * p]; out[3 * k + 1] += out[3 * p + 1]; out[3 * k + 2] += out[3 * p + 2];
        }
      }
      for (let e = 0; e < this.ends; ++e) {
        const es = s.end_sites[e], p = es[0], at = 3 * (this.joints + e);
        rotate(g, 4 * p, es[1], es[2], es[3], out, at);
        out[at] += out[3 * p]; out[at + 1] += out[3 * p + 1]; out[at + 2] += out[3 * p + 2];
      }
    }
  }
  const rigs = data.skeletons.map((s) => new Rig(s));

  // ---------------------------------------------------------------- stick figure on a canvas
  const COLORS = { l: '#2f6fdf', r: '#e0632a', c: '#30343f' };
  const ALIGN_HEADING = params.remove_heading !== false;  // the miner ignores facing: so do the figures

  function setupCanvas(canvas, cssW, cssH) {
    const dpr = Math.min(2, window.devicePixelRatio || 1);
    canvas.width = Math.round(cssW * dpr);
    canvas.height = Math.round(cssH * dpr);
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return ctx;
  }

  // One span ([input, start, end) in source frames) drawn at a phase in [0, 1].
  class Figure {
    constructor(canvas, span, cssSize, detail) {
      this.canvas = canvas;
      this.span = span;
      this.size = cssSize;
      this.detail = detail;  // the large exemplar view: floor grid, joints, head
      this.ctx = setupCanvas(canvas, cssSize, cssSize);
      this.track = tracks[span[0]];
      this.rig = rigs[data.inputs[span[0]].skeleton];
      this.q = new Float32Array(4 * this.rig.joints);
      this.root = new Float32Array(3);
      this.pts = new Float32Array(3 * this.rig.points);
      this.frame = -1;
      this.bounds = null;
      this.hidden = -1;  // a joint left out of the drawing (see measure)
      this.centre = [0, 0];
    }
    frameAt(phase) { return this.span[1] + phase * Math.max(0, this.span[2] - this.span[1] - 1); }
    solveAt(f) {
      this.track.pose(f, this.q, this.root);
      this.rig.solve(this.q, this.root, this.pts);
      // The view follows the body's horizontal centre, not the root: some rigs keep a root on the floor.
      let x = 0, z = 0, n = 0;
      for (let j = 0; j < this.rig.points; ++j) {
        if (j === this.hidden) continue;
        x += this.pts[3 * j]; z += this.pts[3 * j + 2]; ++n;
      }
      this.centre = [x / n, z / n];
    }
    // Extent around the centre over the span, so the figure keeps one scale while it plays.
    measure() {
      // A first root that never moves (a ground marker such as Bandai-Namco's joint_Root) is not
      // drawn: its bone and its place would only pull the view away from the body.
      const fr = this.rig.firstRoot;
      let still = !this.track.moving.includes(fr), r0 = null;
      for (let i = 0; i <= 16 && still; ++i) {
        this.track.pose(this.frameAt(i / 16), this.q, this.root);
        if (!r0) r0 = Array.from(this.root);
        still = Math.hypot(this.root[0] - r0[0], this.root[1] - r0[1], this.root[2] - r0[2]) < 1e-6;
      }
      this.hidden = still && this.rig.points > 1 ? fr : -1;
      let lo = Infinity, hi = -Infinity, radius = 0;
      for (let i = 0; i <= 16; ++i) {
        this.solveAt(this.frameAt(i / 16));
        const p = this.pts, [cx, cz] = this.centre;
        for (let j = 0; j < this.rig.points; ++j) {
          if (j === this.hidden) continue;
          lo = Math.min(lo, p[3 * j + 1]); hi = Math.max(hi, p[3 * j + 1]);
          radius = Math.max(radius, Math.hypot(p[3 * j] - cx, p[3 * j + 2] - cz));
        }
      }
      const height = Math.max(hi - lo, 1e-3);
      this.solveAt(this.frameAt(0));
      const g = this.rig.global;  // heading of the root at the start: forward (0, 0, 1) turned
      const fw = new Float32Array(3);
      rotate(g, 4 * this.rig.firstRoot, 0, 0, 1, fw, 0);
      this.bounds = { floor: lo, height, radius: Math.max(radius, height * 0.25),
        heading: ALIGN_HEADING ? Math.atan2(fw[0], fw[2]) : 0 };
    }
    draw(phase, view) {
      if (!this.bounds) this.measure();
      const f = this.frameAt(phase);
      this.frame = f;
      this.solveAt(f);
      const ctx = this.ctx, S = this.size, b = this.bounds, p = this.pts;
      const a = view.azimuth - b.heading, ca = Math.cos(a), sa = Math.sin(a);
      const el = view.elevation, ce = Math.cos(el), se = Math.sin(el);
      const span = Math.max(2 * b.radius, b.height * ce + 2 * b.radius * se);
      const scale = (S * (this.detail ? 0.88 : 0.94)) / span, dist = 4 * span;
      const [cx, cz] = this.centre, cy = b.floor + b.height / 2;
      const proj = (x, y, z, out, o) => {
        const rx = x - cx, ry = y - cy, rz = z - cz;
        const x1 = ca * rx + sa * rz, z1 = -sa * rx + ca * rz;
        const y2 = ry * ce - z1 * se, d = ry * se + z1 * ce;
        const k = dist / (dist - d);
        out[o] = S / 2 + x1 * scale * k;
        out[o + 1] = S / 2 - y2 * scale * k + S * 0.02;
        out[o + 2] = d;
      };
      ctx.clearRect(0, 0, S, S);
      // Floor: a grid fixed in the world, so travel shows as the grid sliding under the figure.
      const tmp = new Float32Array(6);
      const step = niceStep(b.height / 2.5);
      const reach = b.radius * 2.2;
      ctx.lineWidth = 1;
      ctx.strokeStyle = this.detail ? 'rgba(60, 70, 100, .13)' : 'rgba(60, 70, 100, .10)';
      ctx.beginPath();
      for (let axis = 0; axis < 2; ++axis) {
        const c0 = axis ? cz : cx;
        for (let v = Math.ceil((c0 - reach) / step) * step; v <= c0 + reach; v += step) {
          if (axis) { proj(cx - reach, b.floor, v, tmp, 0); proj(cx + reach, b.floor, v, tmp, 3); }
          else { proj(v, b.floor, cz - reach, tmp, 0); proj(v, b.floor, cz + reach, tmp, 3); }
          ctx.moveTo(tmp[0], tmp[1]); ctx.lineTo(tmp[3], tmp[4]);
        }
      }
      ctx.stroke();
      // Shadow under the root.
      proj(cx, b.floor, cz, tmp, 0);
      ctx.fillStyle = 'rgba(40, 50, 80, .12)';
      ctx.beginPath();
      ctx.ellipse(tmp[0], tmp[1], b.radius * scale * 0.45, b.radius * scale * 0.45 * se, 0, 0, 2 * Math.PI);
      ctx.fill();
      // Bones far to near.
      const n = this.rig.points, sp = new Float32Array(3 * n);
      for (let j = 0; j < n; ++j) proj(p[3 * j], p[3 * j + 1], p[3 * j + 2], sp, 3 * j);
      const bones = this.rig.bones.slice().sort((u, v) => sp[3 * u[0] + 2] + sp[3 * u[1] + 2] - sp[3 * v[0] + 2] - sp[3 * v[1] + 2]);
      const width = this.detail ? Math.max(2, S / 70) : Math.max(1.6, S / 40);
      ctx.lineCap = 'round';
      for (const [u, v, side] of bones) {
        if (u === this.hidden) continue;
        ctx.strokeStyle = COLORS[side];
        ctx.lineWidth = width;
        ctx.beginPath();
        ctx.moveTo(sp[3 * u], sp[3 * u + 1]);
        ctx.lineTo(sp[3 * v], sp[3 * v + 1]);
        ctx.stroke();
      }
      if (this.rig.head >= 0) {
        const h = this.rig.head;
        ctx.fillStyle = '#ffffff';
        ctx.strokeStyle = COLORS.c;
        ctx.lineWidth = width * 0.8;
        ctx.beginPath();
        ctx.arc(sp[3 * h], sp[3 * h + 1], Math.max(2.5, b.height * scale * 0.045), 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
      }
      if (this.detail) {
        ctx.fillStyle = '#ffffff';
        for (let j = 0; j < this.rig.joints; ++j) {
          if (j === this.hidden) continue;
          ctx.beginPath();
          ctx.arc(sp[3 * j], sp[3 * j + 1], width * 0.55, 0, 2 * Math.PI);
          ctx.fill();
        }
      }
    }
  }
  function niceStep(x) {
    const e = Math.pow(10, Math.floor(Math.log10(x)));
    const m = x / e;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * e;
  }

  // ---------------------------------------------------------------- tooltip and selection
  const tooltip = document.getElementById('tooltip');
  function showTip(html, ev) {
    tooltip.innerHTML = html;
    tooltip.hidden = false;
    const pad = 14, w = tooltip.offsetWidth, h = tooltip.offsetHeight;
    let x = ev.clientX + pad, y = ev.clientY + pad;
    if (x + w > window.innerWidth - 4) x = ev.clientX - w - pad;
    if (y + h > window.innerHeight - 4) y = ev.clientY - h - pad;
    tooltip.style.left = Math.max(4, x) + 'px';
    tooltip.style.top = Math.max(4, y) + 'px';
  }
  const hideTip = () => { tooltip.hidden = true; };
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

  function occTip(gi, k) {
    const g = groups[gi], o = occsOf(g)[k], s = startS(o), e = endS(o);
    let t = '<b>' + esc(groupLabel(g, gi)) + '</b>' + (g.part ? ' · ' + esc(g.part) : '') +
      ' · occurrence ' + (k + 1) + ' of ' + occsOf(g).length + (o.id !== undefined ? ' (id ' + esc(o.id) + ')' : '') +
      (data.groups[gi].exemplar_index === k ? ' · <b>exemplar</b>' : '') + '<br>' +
      esc(inputName(o.input)) + ': ' + s.toFixed(2) + ' – ' + e.toFixed(2) + ' s (' + (e - s).toFixed(2) + ' s)<br>' +
      'frames ' + o.start + ' – ' + o.end;
    if (hasNum(o, 'score')) t += '<br>score <b>' + fmtNum(o.score) + '</b>';
    if (hasNum(o, 'distance')) t += (hasNum(o, 'score') ? ' · ' : '<br>') + 'distance ' + fmtNum(o.distance) + ' ε';
    return t;
  }

  let selected = -1;
  const cards = [];
  function select(gi, fromCard) {
    selected = selected === gi ? -1 : gi;
    document.body.classList.toggle('has-selection', selected >= 0);
    for (const bar of document.querySelectorAll('.occ-bar')) bar.classList.toggle('selected', +bar.dataset.group === selected);
    for (const key of document.querySelectorAll('.legend .key')) key.classList.toggle('selected', +key.dataset.group === selected);
    for (const c of cards) c.root.classList.toggle('selected', c.gi === selected);
    drawDotplot();
    if (selected >= 0 && !fromCard) cards[selected].root.scrollIntoView({ behavior: 'smooth', block: 'nearest' });
  }
  document.addEventListener('keydown', (e) => { if (e.key === 'Escape' && selected >= 0) select(selected); });

  // ---------------------------------------------------------------- header
  {
    const totalS = inputs.reduce((s, i) => s + i.frames / (i.fps || minedFps), 0);
    const sub = document.getElementById('subtitle');
    const names = data.inputs.map((i) => i.name);
    sub.textContent = names.length <= 3 ? names.join(', ') : names.slice(0, 2).join(', ') + ' … ' + names[names.length - 1];
    const summary = document.getElementById('summary');
    const item = (label, value) => {
      const s = el('span');
      s.append(label + ' ', el('b', '', value));
      summary.append(s);
    };
    item('inputs', String(inputs.length));
    item('frames', fmtNum(mine.frames || 0) + ' (' + fmtS(totalS) + ' at ' + fmtNum(minedFps) + ' fps)');
    item('groups', String(groups.length));
    item('occurrences', String(totalOccurrences));
    if (hasNum(params, 'epsilon')) item('ε', fmtNum(params.epsilon) + (params.epsilon_mode ? ' (' + params.epsilon_mode + ')' : ''));
    if (hasNum(params, 'lambda_s')) item('λ', fmtS(params.lambda_s));
    if (mine.stats && hasNum(mine.stats, 'seconds')) item('mined in', fmtS(mine.stats.seconds));
  }

  // ---------------------------------------------------------------- timelines
  {
    const legend = document.getElementById('legend');
    groups.forEach((g, gi) => {
      const key = el('span', 'key');
      key.dataset.group = gi;
      const sw = el('span', 'swatch');
      sw.style.background = groupColor(gi);
      key.append(sw, groupLabel(g, gi) + (g.part ? ' · ' + g.part : '') + ' (' + occsOf(g).length + ')');
      key.addEventListener('click', () => select(gi));
      legend.append(key);
    });
    if (!groups.length) legend.append(el('span', 'empty', 'No recurring motion was found.'));

    const box = document.getElementById('timelines');
    const durations = inputs.map((i) => i.frames / (i.fps || minedFps));
    const longest = Math.max(1e-9, ...durations);
    const axis = el('div', 'tl-axis');
    const ticks = el('div', 'ticks');
    const step = niceStep(longest / 10);
    const digits = step >= 1 ? 0 : step >= 0.1 ? 1 : 2;
    for (let i = 0; i * step <= longest + 1e-9; ++i) {
      const t = i * step;
      const tick = el('span', 'tick', t.toFixed(digits) + (i === 0 ? ' s' : ''));
      tick.style.left = (100 * t / longest) + '%';
      ticks.append(tick);
    }
    axis.append(el('div'), ticks);
    box.append(axis);

    const byInput = inputs.map(() => []);
    groups.forEach((g, gi) => occsOf(g).forEach((o, k) => { if (byInput[o.input]) byInput[o.input].push([gi, k, o]); }));
    inputs.forEach((inp, ii) => {
      const row = el('div', 'tl-row');
      const label = el('div', 'tl-label');
      label.title = data.inputs[ii] ? data.inputs[ii].path : '';
      label.append(inputName(ii), el('small', '', fmtS(durations[ii])));
      const track = el('div', 'tl-track');
      track.style.width = (100 * durations[ii] / longest) + '%';
      // Bars of different groups may overlap in time: stack them in lanes.
      const items = byInput[ii].sort((a, b) => a[2].start - b[2].start);
      const laneEnd = [];
      for (const [gi, k, o] of items) {
        let lane = laneEnd.findIndex((e) => e <= o.start);
        if (lane < 0) { lane = laneEnd.length; laneEnd.push(0); }
        laneEnd[lane] = o.end;
        const bar = el('div', 'occ-bar');
        bar.dataset.group = gi;
        bar.dataset.occ = k;
        if (data.groups[gi].exemplar_index === k) bar.classList.add('exemplar');
        bar.style.left = (100 * o.start / inp.frames) + '%';
        bar.style.width = 'max(3px, ' + (100 * (o.end - o.start) / inp.frames) + '%)';
        bar.style.top = (2 + lane * 18) + 'px';
        bar.style.background = groupColor(gi);
        const g = groups[gi];
        bar.append(el('span', '', String(g.id !== undefined ? g.id : gi) + (g.part ? ' ' + g.part : '') +
          (hasNum(o, 'score') ? ' · ' + fmtNum(o.score) : '')));
        bar.addEventListener('mousemove', (ev) => showTip(occTip(gi, k), ev));
        bar.addEventListener('mouseleave', hideTip);
        bar.addEventListener('click', () => select(gi));
        track.append(bar);
      }
      track.style.height = (4 + Math.max(1, laneEnd.length) * 18) + 'px';
      row.append(label, track);
      box.append(row);
    });
  }

  // ---------------------------------------------------------------- group cards
  const view0 = { azimuth: -0.65, elevation: 0.3 };
  const cardBox = document.getElementById('cards');
  groups.forEach((g, gi) => {
    const pg = data.groups[gi], occ = occsOf(g);
    const root = el('div', 'group-card');
    root.dataset.group = gi;
    root.id = 'group-' + (g.id !== undefined ? g.id : gi);
    root.style.setProperty('--group', groupColor(gi));
    const head = el('div', 'card-head');
    const sw = el('span', 'swatch');
    sw.style.background = groupColor(gi);
    head.append(sw, el('h3', '', groupLabel(g, gi)));
    if (g.part) head.append(el('span', 'badge part', g.part));
    head.append(el('span', 'rank', g.rank !== undefined ? 'rank ' + g.rank : ''));
    head.addEventListener('click', () => select(gi, true));

    const durs = pg.occ.map((s) => (s[2] - s[1]) / data.inputs[s[0]].fps);
    const mean = durs.reduce((a, b) => a + b, 0) / Math.max(1, durs.length);
    const stats = el('div', 'card-stats');
    const stat = (label, value) => { const s = el('span'); s.append(label + ' ', el('b', '', value)); stats.append(s); };
    stat('occurrences', String(occ.length));
    stat('duration', fmtS(mean) + (durs.length > 1 ? ' (' + Math.min(...durs).toFixed(2) + '–' + Math.max(...durs).toFixed(2) + ')' : ''));
    if (hasNum(g, 'total_s')) stat('total', fmtS(g.total_s));
    const scores = occ.filter((o) => hasNum(o, 'score')).map((o) => o.score);
    if (hasNum(g, 'score')) stat('score', fmtNum(g.score));
    else if (scores.length) stat('mean score', fmtNum(scores.reduce((a, b) => a + b, 0) / scores.length));
    if (hasNum(g, 'significance')) stat('significance', fmtNum(g.significance));
    const known = new Set(['id', 'rank', 'total_s', 'instances', 'occurrences', 'exemplar', 'part', 'score', 'significance']);
    for (const [key, v] of Object.entries(g)) {
      if (!known.has(key) && (typeof v === 'number' || typeof v === 'string' || typeof v === 'boolean')) stat(key.replace(/_/g, ' '), fmtNum(v));
    }

    const body = el('div', 'card-body');
    const stage = el('div', 'stage');
    const canvas = el('canvas', 'figure');
    const main = new Figure(canvas, pg.exemplar, 240, true);
    const controls = el('div', 'controls');
    const play = el('button', 'play', 'Pause');
    play.type = 'button';
    const loopLabel = el('label');
    const loop = el('input');
    loop.type = 'checkbox';
    loop.checked = true;
    loopLabel.append(loop, 'loop');
    const scrub = el('input');
    scrub.type = 'range';
    scrub.min = 0; scrub.max = 1000; scrub.value = 0;
    scrub.setAttribute('aria-label', 'position in the motif');
    controls.append(play, loopLabel, scrub);
    const ex = pg.exemplar, exS = ex[1] / data.inputs[ex[0]].fps, exE = ex[2] / data.inputs[ex[0]].fps;
    const caption = el('div', 'ex-caption', 'exemplar: ' + inputName(ex[0]) + ' ' + exS.toFixed(2) + '–' + exE.toFixed(2) + ' s' +
      (pg.exemplar_index >= 0 ? ' (occurrence ' + (pg.exemplar_index + 1) + ')' : ''));
    stage.append(canvas, controls, caption);

    const multiples = el('div', 'multiples');
    const minis = [];
    const exDur = (ex[2] - ex[1]) / data.inputs[ex[0]].fps;
    pg.occ.forEach((s, k) => {
      const fig = el('figure', 'mini' + (pg.exemplar_index === k ? ' is-exemplar' : ''));
      const c = el('canvas');
      const cap = el('figcaption');
      const o = occ[k];
      cap.append(el('b', '', '#' + (k + 1)), ' at ' + startS(o).toFixed(2) + ' s', el('br'),
        inputName(s[0]).replace(/\.[a-z0-9]+$/i, ''), el('br'),
        durs[k].toFixed(2) + ' s · ×' + (exDur / durs[k]).toFixed(2));
      if (hasNum(o, 'score')) cap.append(el('br'), 'score ' + fmtNum(o.score));
      fig.addEventListener('mousemove', (ev) => showTip(occTip(gi, k) + '<br>plays at ×' + (exDur / durs[k]).toFixed(2) +
        ' its own speed, in step with the exemplar', ev));
      fig.addEventListener('mouseleave', hideTip);
      fig.append(c, cap);
      multiples.append(fig);
      minis.push(new Figure(c, s, 86, false));
    });
    const right = el('div');
    right.append(el('div', 'mini-title', 'occurrences, time-normalised'), multiples);
    body.append(stage, right);
    root.append(head, stats, body);
    cardBox.append(root);

    const card = { gi, root, main, minis, view: { azimuth: view0.azimuth, elevation: view0.elevation },
      playing: true, phase: 0, duration: Math.max(exDur, 1e-3), visible: true, dirty: true, drawn: 0 };
    play.addEventListener('click', () => {
      card.playing = !card.playing;
      if (card.playing && card.phase >= 1) card.phase = 0;
      play.textContent = card.playing ? 'Pause' : 'Play';
      card.dirty = true;
    });
    scrub.addEventListener('input', () => { card.phase = scrub.value / 1000; card.dirty = true; });
    card.setPhase = (p) => { card.phase = p; scrub.value = Math.round(p * 1000); };
    card.stop = () => { card.playing = false; play.textContent = 'Play'; };
    card.loop = loop;
    // Drag turns the view of the whole card; a double click resets it.
    let drag = null;
    canvas.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY, a: card.view.azimuth, el: card.view.elevation }; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      card.view.azimuth = drag.a + (e.clientX - drag.x) * 0.012;
      card.view.elevation = Math.max(-0.2, Math.min(1.2, drag.el + (e.clientY - drag.y) * 0.008));
      card.dirty = true;
    });
    canvas.addEventListener('pointerup', () => { drag = null; });
    canvas.addEventListener('dblclick', () => { card.view.azimuth = view0.azimuth; card.view.elevation = view0.elevation; card.dirty = true; });
    cards.push(card);
  });
  if (!groups.length) cardBox.append(el('p', 'empty', 'No groups: nothing recurred for at least λ.'));

  if ('IntersectionObserver' in window) {
    const io = new IntersectionObserver((entries) => {
      for (const e of entries) {
        const c = cards[+e.target.dataset.group];
        c.visible = e.isIntersecting;
        if (c.visible) c.dirty = true;
      }
    }, { rootMargin: '200px' });
    for (const c of cards) io.observe(c.root);
  }

  function drawCard(c) {
    c.main.draw(c.phase, c.view);
    for (const m of c.minis) m.draw(c.phase, c.view);
    c.dirty = false;
    ++c.drawn;
  }

  // ---------------------------------------------------------------- match overview
  const dot = document.getElementById('dotplot');
  const DOT = 600, M = 36;
  const dctx = setupCanvas(dot, DOT, DOT);
  const totalFrames = mine.frames || inputs.reduce((n, i) => n + i.frames, 0) || 1;
  const segs = [];
  {
    const px = (f) => M + (DOT - M - 8) * f / totalFrames;
    const py = (f) => DOT - M - (DOT - M - 8) * f / totalFrames;
    groups.forEach((g, gi) => {
      const occ = occsOf(g).map(globalRange);
      for (let a = 0; a < occ.length; ++a) {
        for (let b = 0; b < occ.length; ++b) {
          if (a !== b) segs.push([px(occ[a][0]), py(occ[b][0]), px(occ[a][1]), py(occ[b][1]), gi, a, b]);
        }
      }
    });
    dot.pxOf = px;
    dot.pyOf = py;
    const pairs = segs.length / 2;
    document.getElementById('dotnote').textContent = pairs
      ? 'Each stroke pairs two occurrences of one group (' + pairs + ' pairs): it runs from their starts to their ends, as the ' +
        'trellis path matching them would. A slope away from 45° shows a tempo difference. Hover for the pair, click to select.'
      : 'No matched pairs.';
  }
  function drawDotplot() {
    const ctx = dctx, px = dot.pxOf, py = dot.pyOf;
    ctx.clearRect(0, 0, DOT, DOT);
    ctx.fillStyle = '#fafbfd';
    ctx.fillRect(M, 8, DOT - M - 8, DOT - M - 8);
    ctx.strokeStyle = '#e3e6ee';
    ctx.lineWidth = 1;
    ctx.font = '10px system-ui, sans-serif';
    ctx.fillStyle = '#687086';
    ctx.textAlign = 'center';
    inputs.forEach((inp, i) => {  // input boundaries, labelled by number where there is room
      const f0 = inp.first_frame || 0, f1 = f0 + inp.frames;
      ctx.beginPath();
      ctx.moveTo(px(f0), 8); ctx.lineTo(px(f0), DOT - M);
      ctx.moveTo(M, py(f0)); ctx.lineTo(DOT - 8, py(f0));
      ctx.stroke();
      if (px(f1) - px(f0) > 14) {
        ctx.fillText(String(i + 1), (px(f0) + px(f1)) / 2, DOT - M + 13);
        ctx.fillText(String(i + 1), M - 10, (py(f0) + py(f1)) / 2 + 3);
      }
    });
    ctx.fillText('input (stream order)', (DOT + M) / 2, DOT - 6);
    ctx.strokeStyle = '#c9ced9';
    ctx.setLineDash([3, 3]);
    ctx.beginPath();
    ctx.moveTo(px(0), py(0)); ctx.lineTo(px(totalFrames), py(totalFrames));
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.lineCap = 'round';
    const pass = (wantSelected) => {
      for (const s of segs) {
        const isSel = s[4] === selected;
        if (isSel !== wantSelected) continue;
        ctx.globalAlpha = selected < 0 || isSel ? 0.9 : 0.15;
        ctx.strokeStyle = groupColor(s[4]);
        ctx.lineWidth = isSel ? 3 : 2;
        ctx.beginPath();
        ctx.moveTo(s[0], s[1]);
        ctx.lineTo(Math.max(s[2], s[0] + 1.5), Math.min(s[3], s[1] - 1.5));  // a dot when the pair is short
        ctx.stroke();
      }
    };
    pass(false);
    pass(true);
    ctx.globalAlpha = 1;
  }
  function nearestSeg(ev) {
    const r = dot.getBoundingClientRect();
    const x = (ev.clientX - r.left) * DOT / r.width, y = (ev.clientY - r.top) * DOT / r.height;
    let best = null, bestD = 7;
    for (const s of segs) {
      const dx = s[2] - s[0], dy = s[3] - s[1], l2 = dx * dx + dy * dy || 1;
      const t = Math.max(0, Math.min(1, ((x - s[0]) * dx + (y - s[1]) * dy) / l2));
      const d = Math.hypot(x - s[0] - t * dx, y - s[1] - t * dy);
      if (d < bestD) { bestD = d; best = s; }
    }
    return best;
  }
  dot.addEventListener('mousemove', (ev) => {
    const s = nearestSeg(ev);
    if (!s) { hideTip(); return; }
    const g = groups[s[4]], occ = occsOf(g), a = occ[s[5]], b = occ[s[6]];
    const where = (o) => esc(inputName(o.input)) + ' ' + startS(o).toFixed(2) + '–' + endS(o).toFixed(2) + ' s';
    showTip('<b>' + esc(groupLabel(g, s[4])) + '</b>' + (g.part ? ' · ' + esc(g.part) : '') + '<br>#' + (s[5] + 1) + ' ' + where(a) +
      '<br>#' + (s[6] + 1) + ' ' + where(b), ev);
  });
  dot.addEventListener('mouseleave', hideTip);
  dot.addEventListener('click', (ev) => { const s = nearestSeg(ev); if (s) select(s[4]); });
  drawDotplot();

  // ---------------------------------------------------------------- run parameters and statistics
  {
    const run = document.getElementById('run');
    const table = (title, obj) => {
      run.append(el('h3', 'sub', title));
      const t = el('table', 'kv');
      for (const [k, v] of Object.entries(obj || {})) {
        const tr = el('tr');
        let value = v;
        if (typeof v === 'number' && /bytes$/.test(k) && !/per_frame/.test(k)) value = fmtBytes(v);
        else if (typeof v === 'number') value = fmtNum(v);
        else if (typeof v === 'object' && v !== null) value = JSON.stringify(v);
        tr.append(el('th', '', k.replace(/_/g, ' ')), el('td', '', String(value)));
        t.append(tr);
      }
      run.append(t);
    };
    table('Parameters', params);
    table('Statistics', mine.stats);
    const extra = {};
    for (const [k, v] of Object.entries(mine)) {
      if (!['inputs', 'params', 'groups', 'stats'].includes(k) && typeof v !== 'object') extra[k] = v;
    }
    table('Document', extra);
  }

  // ---------------------------------------------------------------- animation and self-check
  const check = {
    status: 'pending', groups: groups.length, occurrences: totalOccurrences,
    cards: document.querySelectorAll('.group-card').length, bars: document.querySelectorAll('.occ-bar').length,
    errors: window.motifErrors, resources: 0, ready_ms: 0, canvas: null,
  };
  const checkBox = document.getElementById('motif-selfcheck');
  const scratch = document.createElement('canvas');
  function canvasHash(canvas) {
    // Read back through a copy made for it, so the visible canvas stays on the fast path.
    scratch.width = canvas.width;
    scratch.height = canvas.height;
    const sc = scratch.getContext('2d', { willReadFrequently: true });
    sc.clearRect(0, 0, scratch.width, scratch.height);
    sc.drawImage(canvas, 0, 0);
    const img = sc.getImageData(0, 0, scratch.width, scratch.height).data;
    let h = 2166136261, ink = 0;
    for (let i = 0; i < img.length; i += 4) {
      if (img[i + 3] > 0) ++ink;
      h = Math.imul(h ^ img[i] ^ (img[i + 1] << 8) ^ (img[i + 2] << 16) ^ (img[i + 3] << 24), 16777619);
    }
    return { hash: (h >>> 0).toString(16), ink };
  }
  // Waits for the first visible card to show a new animation frame, then compares its pixels.
  function selfCheck() {
    if (check.status !== 'pending') return;
    selfCheckStep();
    checkBox.textContent = JSON.stringify(check);
    checkBox.dataset.status = check.status;
  }
  function selfCheckStep() {
    check.resources = performance.getEntriesByType('resource').length;
    check.errors = window.motifErrors;
    const sane = check.cards === check.groups && check.bars === check.occurrences && !check.errors.length && !check.resources;
    if (!cards.length) {
      check.status = sane ? 'ok' : 'fail';
    } else {
      const c = cards.find((x) => x.visible && x.drawn > 0);
      if (c) {
        if (!check.canvas) {
          const h = canvasHash(c.main.canvas);
          check.canvas = { group: c.gi, frame_a: c.main.frame, hash_a: h.hash, ink: h.ink, pixels: c.main.canvas.width * c.main.canvas.height };
        } else if (Math.abs(c.main.frame - check.canvas.frame_a) >= 1) {
          const h = canvasHash(c.main.canvas);
          Object.assign(check.canvas, { frame_b: c.main.frame, hash_b: h.hash, changed: h.hash !== check.canvas.hash_a });
          check.status = sane && check.canvas.changed && check.canvas.ink > 0.01 * check.canvas.pixels ? 'ok' : 'fail';
        }
      }
    }
  }

  let last = null;
  function tick(ts) {
    const dt = last === null ? 0 : Math.min(0.25, (ts - last) / 1000);
    last = ts;
    for (const c of cards) {
      if (c.playing && dt > 0) {
        let p = c.phase + dt / c.duration;
        if (p >= 1) {
          if (c.loop.checked) p -= Math.floor(p);
          else { p = 1; c.stop(); }
        }
        c.setPhase(p);
        c.dirty = true;
      }
      if (c.visible && c.dirty) drawCard(c);
    }
    selfCheck();
    requestAnimationFrame(tick);
  }
  // Only what is on screen is drawn (and its poses decoded) before the page is ready; the
  // observer above wakes the rest as they scroll into view.
  for (const c of cards) {
    const r = c.root.getBoundingClientRect();
    c.visible = r.top < window.innerHeight + 200 && r.bottom > -200;
    if (c.visible) drawCard(c);
  }
  check.ready_ms = Math.round(performance.now());  // since navigation start: parsed, decoded, drawn
  selfCheck();
  window.addEventListener('load', () => {
    check.load_ms = Math.round(performance.now());
    checkBox.textContent = JSON.stringify(check);
  });
  requestAnimationFrame(tick);
})();
