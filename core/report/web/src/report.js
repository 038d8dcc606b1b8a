// The fingerforge report page. Everything it shows comes from window.FF_REPORT, which
// report-data.js (written by the fingerforge program) sets before this script runs: the page
// opens from the file system with no server, so it cannot fetch files, and browsers refuse
// ES modules over file:// — which is why esbuild bundles this module, three.js and uPlot into
// one classic script (docs/report.md).
//
// Units as in the data: lengths in mm, forces in N, angles in degrees, time in s. Poses are
// [x, y, z, qw, qx, qy, qz] of a body frame in the world frame W (z up).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import './report.css';

const R = window.FF_REPORT;
const OUTCOME_COLOUR = { success: '#2a9d3f', misaligned: '#e9a21b', failure: '#c0392b' };
// What every index measures (docs/quality.md): shown beside the values.
const INDEX_MEANING = {
  S: 'success: share of the evaluation set held (simulation failures left out)',
  C: 'coverage: distinct held approaches / distinct approaches (1 mm / 15° / 15° neighbourhoods)',
  R: 'robustness: share of the large-perturbation set held (1 without that set)',
  A: 'alignment: how strongly the fingers force one object pose despite the perturbation (spread of the held poses against doing nothing)',
  W: 'wrench: mean Ferrari–Canny ε of the contacts at hold',
  T: 'stress: 1 − peak bending stress of the fingers / the limit',
  V: 'volume: 1 − volume of both fingers / the limit',
  Q: 'the objective: weighted geometric mean of the indices, (Π qᵢ^wᵢ)^(1/Σwᵢ)',
};

// ---- small DOM helpers -------------------------------------------------------------------
function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}
function section(id, title, ...children) {
  return el('section', { id, class: 'panel' }, el('h2', {}, title), ...children);
}
function table(head, rows) {
  return el('table', {}, el('thead', {}, el('tr', {}, ...head.map((h) => el('th', {}, h)))),
    el('tbody', {}, ...rows.map((r) => el('tr', {}, ...r.map((c) => (c instanceof Node ? el('td', {}, c) : el('td', {}, c)))))));
}
const fmt = (v, d = 3) => (typeof v === 'number' && isFinite(v) ? v.toFixed(d) : String(v ?? '–'));

// ---- header, the answer and the run's details ---------------------------------------------
// A value as a person reads it: numbers to four significant digits (a parameter of 0.158 mm,
// not 0.15800000000000003), lists and named values spelled out, never as JSON.
function plain(v) {
  if (typeof v === 'number') return Number.isInteger(v) ? String(v) : String(Number(v.toPrecision(4)));
  if (Array.isArray(v)) return v.map(plain).join(', ');
  if (v && typeof v === 'object') return Object.entries(v).map(([k, x]) => `${k} = ${plain(x)}`).join(', ');
  return String(v ?? '–');
}
const pct = (share) => (typeof share === 'number' && isFinite(share) ? `${Math.round(100 * share)} %` : '–');

function summaryPanel() {
  const s = R.summary;
  const rows = Object.entries(s.facts).map(([k, v]) => [k, plain(v)]);
  return section('summary', 'The run', el('table', { class: 'facts' },
    el('tbody', {}, ...rows.map(([k, v]) => el('tr', {}, el('th', {}, k), el('td', {}, v))))));
}

// A side's reach as the page writes it: "−3.0 … +3.0 mm".
function span(minus, plus, unit) {
  const d = unit === 'deg' ? 1 : 2;
  const sign = (v, s) => (v > 0 ? s : '');  // no sign on a zero reach
  return `${sign(minus, '−')}${fmt(minus, d)} … ${sign(plus, '+')}${fmt(plus, d)} ${unit === 'deg' ? '°' : unit}`;
}

// The first screen: the fingers on the part in 3D beside what they do — held and aligned
// shares of the evaluation set, and per TCP axis how far the geometry pushes an offset part
// back (predicted, capture.hpp) against how far the sweeps stayed aligned (measured), with
// the reason for every axis the fingers cannot correct.
function answerPanel() {
  const A = R.answer || {};
  const host = el('div', { id: 'viewer-canvas' });
  const controls = el('div', { id: 'viewer-controls' });
  selected = el('div', { id: 'selected-grasp' }, 'selected: none (click a grasp in an alignment plot)');
  const side = el('div', { class: 'answer-side' });
  if (A.grasps != null) {
    side.append(el('div', { class: 'shares' },
      el('div', { class: 'share', id: 'answer-aligned' }, el('b', {}, pct(A.aligned_share)), el('span', {}, 'aligned')),
      el('div', { class: 'share', id: 'answer-held' }, el('b', {}, pct(A.held_share)), el('span', {}, 'held'))),
    el('p', { class: 'small' }, `of the ${A.grasps} grasps of the evaluation set (perturbed as the scenario says); ` +
      `aligned: held and back on the expected pose within the tolerance${A.objective ? `; objective: ${A.objective}` : ''}`));
  }
  const cap = A.capture || [];
  const measured = A.measured || {};
  const axes = cap.length ? cap.map((c) => c.axis) : Object.keys(measured);
  if (axes.length) {
    const rows = axes.map((axis) => {
      const c = cap.find((x) => x.axis === axis);
      const m = measured[axis];
      const unit = c ? c.unit : m.unit;
      const predicted = !c ? '–' : c.correctable ? span(c.reach_minus, c.reach_plus, unit) : 'not corrected';
      const seen = m ? span(m.reach_minus, m.reach_plus, unit) : '–';
      const tr = el('tr', c && !c.correctable ? { class: 'uncorrected' } : {}, el('td', {}, axis), el('td', {}, predicted), el('td', {}, seen));
      if (c && c.reason) tr.title = c.reason;
      return tr;
    });
    side.append(el('h3', {}, 'Pushed back to the nominal pose'),
      el('table', { id: 'capture-table' }, el('thead', {}, el('tr', {}, el('th', {}, 'axis'),
        el('th', {}, 'predicted (geometry)'), el('th', {}, 'measured (sweeps)'))), el('tbody', {}, ...rows)));
  }
  if (R.compare) {  // a compare run's answer: how often the engines agree
    const C = R.compare;
    side.append(el('h3', {}, 'Engines agree'), el('table', { id: 'agree-table' }, el('tbody', {},
      ...Object.entries(C.engines).map(([e, r]) => el('tr', {}, el('td', {}, e), el('td', {}, `${fmt(r.success_pct, 1)} % success`))),
      ...C.pairs.map((p) => el('tr', {}, el('td', {}, p.engines.join(' vs ')), el('td', {}, `same outcome ${fmt(p.same_outcome_pct, 1)} %`))))));
  }
  const reasons = cap.filter((c) => !c.correctable).map((c) => el('li', {}, el('b', {}, `${c.axis}: `), c.reason));
  const sec = el('section', { id: 'answer', class: 'panel' },
    el('div', { class: 'answer-row' }, el('div', { class: 'answer-view', id: 'viewer' }, host, controls), side),
    reasons.length ? el('div', { id: 'uncorrected' }, el('h3', {}, 'Axes these fingers cannot correct'), el('ul', {}, ...reasons)) : '',
    selected,
    el('p', { class: 'small' }, 'Object (blue), fixture (tan), gripper base (grey) and both fingers (orange, the STL files of this run); ' +
      'drag to orbit, scroll to zoom, right-drag to pan.' + (axes.length ? ' Predicted: the capture analysis of the finger surfaces at ' +
      'the nominal grasp; measured: how far each alignment sweep stayed aligned on each side (hover an axis for the analysis\'s ' +
      'reasoning).' : '')));
  requestAnimationFrame(() => {
    try {
      viewer = new Viewer(host, controls);
    } catch (e) {
      host.append(el('p', { class: 'warning' }, 'The 3D view needs WebGL, which this browser does not offer: ' + e.message));
      return;
    }
    const first = R.replay_order[0];
    if (first) viewer.load(first);
    else viewer.render();
    window.ffReport.viewer = viewer;
  });
  return sec;
}

function qualityPanel() {
  const q = R.quality;
  if (!q) return null;
  const names = ['S', 'C', 'R', 'A', 'W', 'T', 'V', 'Q'];
  const cols = q.start ? ['index', 'start', 'best', 'weight', 'what it measures'] : ['index', 'value', 'weight', 'what it measures'];
  const rows = names.map((n) => {
    const pick = (x) => (n === 'Q' ? x.Q : x.indices[n]);
    const w = n === 'Q' ? '' : fmt(q.weights[n], 2);
    return q.start ? [n, fmt(pick(q.start), 4), fmt(pick(q.best), 4), w, INDEX_MEANING[n]]
                   : [n, fmt(pick(q.best), 4), w, INDEX_MEANING[n]];
  });
  const counts = q.counts ? el('p', {}, `evaluation set: ${q.counts.grasps} grasps — ` +
    Object.entries(q.counts.by_reason).map(([k, v]) => `${k} ${v}`).join(', ')) : '';
  const warn = (q.warnings || []).map((w) => el('p', { class: 'warning' }, 'warning: ' + w));
  return section('quality', 'Quality indices', table(cols, rows), counts, ...warn);
}

// ---- plots (uPlot) -----------------------------------------------------------------------
const plots = {};
function plotBox(id, title) {
  const box = el('div', { class: 'plot', id });
  return [el('h3', {}, title), box];
}
function plotWidth() { return Math.min(860, document.body.clientWidth - 60); }

function convergencePanel() {
  if (!R.convergence || !R.convergence.length) return null;
  const [h, box] = plotBox('plot-convergence', 'Q per evaluation and best so far');
  const k = R.convergence.map((e) => e.k + 1);
  let best = -Infinity;
  const q = R.convergence.map((e) => e.Q);
  const b = q.map((v) => (best = Math.max(best, v)));
  const sec = section('convergence', 'Convergence', h, box);
  requestAnimationFrame(() => {
    plots.convergence = new uPlot({
      width: plotWidth(), height: 260,
      scales: { x: { time: false } },
      axes: [{ label: 'evaluation' }, { label: 'Q' }],
      series: [{ label: 'evaluation' },
        { label: 'Q of the design', stroke: '#8aa0c8', points: { show: true } },
        { label: 'best so far', stroke: '#1f4e9c', width: 2 }],
    }, [k, q, b], box);
  });
  return sec;
}

// Rates in a centred window of ±5 samples, as the SVG plot and the paper's Figures 7/10 show them.
function windowRates(outcomes) {
  const out = { success: [], misaligned: [], failure: [] };
  for (let i = 0; i < outcomes.length; ++i) {
    const lo = Math.max(0, i - 5), hi = Math.min(outcomes.length - 1, i + 5);
    const c = { success: 0, misaligned: 0, failure: 0 };
    for (let j = lo; j <= hi; ++j) c[outcomes[j]]++;
    for (const k of Object.keys(out)) out[k].push((100 * c[k]) / (hi - lo + 1));
  }
  return out;
}

// An x range 4 % wider than the data on each side: the sweep's end points stay clickable.
function padded(u, min, max) {
  const pad = 0.04 * (max - min || 1);
  return [min - pad, max + pad];
}

// One plot per sweep axis: the outcome rates (lines) and every grasp as a point (success at
// the top band, misaligned in the middle, failure at the bottom); hover names the grasp, a
// click opens it in the viewer.
function alignmentPanel() {
  const A = R.alignment;
  if (!A || !A.axes.length) return null;
  const sec = section('alignment', 'Alignment sweeps',
    el('p', {}, `Each grasp offsets the nominal one along one TCP axis (strict classification: ${A.note}). ` +
      'Lines: outcome rates in a window of ±5 samples. Points: single grasps — hover for the record, click to open it in the viewer ' +
      '(grasps with a recorded replay are ringed).'));
  const band = { success: 97, misaligned: 50, failure: 3 };
  for (const ax of A.axes) {
    const [h, box] = plotBox('plot-align-' + ax.axis, `${ax.axis} (${ax.unit}): ${ax.samples.length} grasps`);
    const tip = el('div', { class: 'tip', id: 'tip-' + ax.axis }, 'hover a grasp');
    sec.append(h, box, tip);
    const xs = ax.samples.map((s) => s.offset);
    const rates = windowRates(ax.samples.map((s) => s.outcome));
    const pts = (o) => ax.samples.map((s) => (s.outcome === o ? band[o] : null));
    const replayPts = ax.samples.map((s) => (s.replay ? band[s.outcome] : null));
    requestAnimationFrame(() => {
      const u = new uPlot({
        width: plotWidth(), height: 240,
        scales: { x: { time: false, range: padded }, y: { range: [0, 100] } },
        axes: [{ label: `offset (${ax.unit})` }, { label: '% of grasps' }],
        cursor: { points: { show: false } },
        legend: { show: true },
        series: [{ label: 'offset' },
          { label: 'success %', stroke: OUTCOME_COLOUR.success, width: 2, points: { show: false } },
          { label: 'misaligned %', stroke: OUTCOME_COLOUR.misaligned, width: 2, points: { show: false } },
          { label: 'failure %', stroke: OUTCOME_COLOUR.failure, width: 2, points: { show: false } },
          ...['success', 'misaligned', 'failure'].map((o) => ({
            label: o, stroke: OUTCOME_COLOUR[o], paths: () => null, points: { show: true, size: 7, fill: OUTCOME_COLOUR[o] } })),
          { label: 'replay recorded', stroke: '#222', paths: () => null, points: { show: true, size: 13, width: 1.5, fill: 'transparent' } }],
        hooks: {
          setCursor: [(u) => {
            const i = u.cursor.idx;
            if (i == null) return;
            tip.textContent = describeSample(ax, ax.samples[i]);
          }],
        },
      }, [xs, rates.success, rates.misaligned, rates.failure, pts('success'), pts('misaligned'), pts('failure'), replayPts], box);
      u.over.addEventListener('click', () => {
        if (u.cursor.idx != null) openSample(ax, u.cursor.idx);
      });
      plots['align-' + ax.axis] = u;
    });
  }
  return sec;
}

function describeSample(ax, s) {
  const reason = s.reason ? ` (${s.reason})` : '';
  const err = s.outcome === 'failure' ? '' : `, pose error ${fmt(s.error_mm)} mm / ${fmt(s.error_deg)}°`;
  return `${ax.axis} = ${fmt(s.offset, 3)} ${ax.unit}: ${s.outcome}${reason}${err}${s.replay ? ' — replay recorded' : ''}`;
}

function openSample(ax, i) {
  const s = ax.samples[i];
  selected.textContent = 'selected: ' + describeSample(ax, s);
  selected.dataset.axis = ax.axis;
  selected.dataset.index = String(i);
  if (s.replay) {
    viewer.load(s.replay);
    document.getElementById('viewer').scrollIntoView({ behavior: 'instant', block: 'nearest' });
  } else {
    selected.append(el('div', { class: 'hint' },
      'No replay was recorded for this grasp during the run. Record it and rebuild this report with: ',
      el('code', {}, `fingerforge report ${R.summary.dir} --replay ${ax.axis}=${s.offset}`)));
  }
}
let selected;  // the "selected grasp" line under the viewer

function comparePanel() {
  const C = R.compare;
  if (!C) return null;
  const engines = Object.keys(C.engines);
  const sec = section('compare', 'Engines compared',
    table(['engine', 'narrow phase', 'success %', 'misaligned %', 'failure %', 'ms per grasp'],
      engines.map((e) => {
        const r = C.engines[e];
        return [e, r.contact_handling, fmt(r.success_pct, 1), fmt(r.misaligned_pct, 1), fmt(r.failure_pct, 1), fmt(r.ms_per_grasp, 1)];
      })));
  const outcomes = ['success', 'misaligned', 'failure'];
  for (const p of C.pairs) {
    const [a, b] = p.engines;
    sec.append(el('h3', {}, `${a} vs ${b}: same outcome ${fmt(p.same_outcome_pct, 1)} %`),
      el('p', {}, `both held: ${p.both_held} grasps; final object pose difference median ${fmt(p.pose_difference_mm.median)} mm / ` +
        `${fmt(p.pose_difference_deg.median)}°, 95th percentile ${fmt(p.pose_difference_mm.p95)} mm / ${fmt(p.pose_difference_deg.p95)}°`),
      table([`${a} \\ ${b}`, ...outcomes], outcomes.map((x) => [x, ...outcomes.map((y) => String(p.confusion[x][y]))])));
  }
  // success rate against offset per engine (alignment experiment)
  if (C.samples && C.samples.length) {
    // sweeps only: the evaluation experiment's grasps have no offset to plot against
    const axes = [...new Set(C.samples.filter((s) => s.axis !== 'evaluation').map((s) => s.axis))];
    const colours = ['#1f4e9c', '#c0392b', '#2a9d3f', '#8e44ad'];
    for (const axis of axes) {
      const ss = C.samples.filter((s) => s.axis === axis);
      const [h, box] = plotBox('plot-compare-' + axis, `success rate against ${axis} offset (${ss[0].unit}), per engine`);
      sec.append(h, box);
      const data = [ss.map((s) => s.offset), ...engines.map((e) => windowRates(ss.map((s) => s.outcomes[e])).success)];
      requestAnimationFrame(() => {
        plots['compare-' + axis] = new uPlot({
          width: plotWidth(), height: 220, scales: { x: { time: false, range: padded }, y: { range: [0, 100] } },
          axes: [{ label: `offset (${ss[0].unit})` }, { label: 'success %' }],
          series: [{ label: 'offset' }, ...engines.map((e, i) => ({ label: e, stroke: colours[i % 4], width: 2 }))],
        }, data, box);
      });
    }
  }
  return sec;
}

// ---- the 3D viewer -----------------------------------------------------------------------
function decodeBase64(b64) {
  const s = atob(b64);
  const bytes = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) bytes[i] = s.charCodeAt(i);
  return bytes.buffer;
}

class Viewer {
  constructor(host, controls) {
    this.host = host;
    this.controlsBox = controls;
    this.frame = 0;
    this.playing = false;
    this.replay = null;
    this.framesShown = 0;  // frames drawn while playing (the browser test reads it)
    const w = host.clientWidth || 540, h = 420;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.renderer.setSize(w, h);
    host.append(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color('#f4f5f7');
    this.camera = new THREE.PerspectiveCamera(40, w / h, 0.5, 5000);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new THREE.HemisphereLight('#ffffff', '#8892a0', 2.2));
    const sun = new THREE.DirectionalLight('#ffffff', 1.6);
    sun.position.set(150, -200, 300);
    this.scene.add(sun);
    this.orbit = new OrbitControls(this.camera, this.renderer.domElement);
    this.orbit.addEventListener('change', () => this.render());
    this.bodies = this.buildBodies();
    this.contacts = new THREE.Group();
    this.scene.add(this.contacts);
    this.frameCamera();
    this.buildControls();
  }

  buildBodies() {
    const loader = new STLLoader();
    const bodies = [];
    for (const b of R.scene.bodies) {
      const group = new THREE.Group();
      if (b.stl) {
        const geometry = loader.parse(decodeBase64(b.stl));
        geometry.computeVertexNormals();
        const material = new THREE.MeshStandardMaterial({ color: b.colour, roughness: 0.6, metalness: 0.05,
          transparent: b.opacity < 1, opacity: b.opacity });
        group.add(new THREE.Mesh(geometry, material));
      }
      this.scene.add(group);
      bodies.push(group);
    }
    if (R.scene.ground_plane) {
      const grid = new THREE.GridHelper(400, 40, '#9aa3ad', '#c9ced4');
      grid.rotation.x = Math.PI / 2;
      this.scene.add(grid);
    }
    return bodies;
  }

  frameCamera() {
    const p = R.scene.X_WB_start;
    this.setPoses(p);
    const box = new THREE.Box3();
    for (const b of this.bodies) box.expandByObject(b);
    const c = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3()).length() || 100;
    this.sceneSize = size;
    this.orbit.target.copy(c);
    this.camera.position.set(c.x + size * 0.9, c.y - size * 1.1, c.z + size * 0.6);
    this.camera.lookAt(c);
    this.orbit.update();
  }

  setPoses(X_WB) {
    X_WB.forEach((x, i) => {
      const b = this.bodies[i];
      if (!b) return;
      b.position.set(x[0], x[1], x[2]);
      b.quaternion.set(x[4], x[5], x[6], x[3]);
    });
  }

  buildControls() {
    const box = this.controlsBox;
    this.select = el('select', { id: 'replay-select', onchange: () => this.load(this.select.value) });
    for (const id of R.replay_order) this.select.append(el('option', { value: id }, R.replays[id].label));
    this.playButton = el('button', { id: 'play', onclick: () => (this.playing ? this.pause() : this.play()) }, 'play');
    this.scrub = el('input', { id: 'scrub', type: 'range', min: '0', max: '0', value: '0',
      oninput: () => { this.pause(); this.show(Number(this.scrub.value)); } });
    this.label = el('span', { id: 'frame-label' }, '');
    this.showContacts = el('input', { type: 'checkbox', id: 'show-contacts', checked: 'checked', onchange: () => this.show(this.frame) });
    this.info = el('div', { id: 'replay-info' });
    box.append(el('div', { class: 'controls' }, el('label', {}, 'replay ', this.select), this.playButton, this.scrub, this.label,
      el('label', {}, this.showContacts, ' contacts and forces on the object')), this.info);
  }

  load(id) {
    const r = R.replays[id];
    if (!r) return;
    this.pause();
    this.replay = r;
    this.replayId = id;
    this.select.value = id;
    this.scrub.max = String(r.frames.length - 1);
    // force arrows: the largest force of the replay is drawn 30 % of the scene's size long
    let fmax = 1e-9;
    for (const f of r.frames) for (const c of f.contacts) fmax = Math.max(fmax, Math.hypot(c[3], c[4], c[5]));
    this.mmPerN = (0.3 * this.sceneSize) / fmax;
    const rec = r.record;
    if (!r.frames.length) {  // a trajectory file always has the placed world; guard all the same
      this.info.textContent = `${r.label}: no frames recorded`;
      return;
    }
    this.info.textContent = `${r.label}: ${rec.outcome}${rec.reason ? ' (' + rec.reason + ')' : ''}` +
      (rec.outcome !== 'failure' ? `, pose error ${fmt(rec.pose_error_mm)} mm / ${fmt(rec.pose_error_deg)}°` : '') +
      ` — ${r.frames.length} frames over ${fmt(r.frames[r.frames.length - 1].t_s, 2)} s simulated; arrows: force on the object, ` +
      `${fmt(this.mmPerN, 2)} mm per N`;
    this.show(0);
  }

  show(k) {
    if (!this.replay) return;
    const f = this.replay.frames[Math.max(0, Math.min(k, this.replay.frames.length - 1))];
    this.frame = k;
    this.scrub.value = String(k);
    this.label.textContent = `t = ${fmt(f.t_s, 3)} s, ${f.phase} (frame ${k + 1} of ${this.replay.frames.length})`;
    this.setPoses(f.X_WB);
    this.contacts.clear();
    if (this.showContacts.checked) {
      for (const c of f.contacts) {
        const p = new THREE.Vector3(c[0], c[1], c[2]);
        const force = new THREE.Vector3(c[3], c[4], c[5]);
        const colour = c[6] === 0 ? '#2060d0' : '#d03020';  // fixture contacts blue, finger contacts red
        // drawn over everything (no depth test): contacts sit between bodies, where the
        // bodies' own surfaces would hide them
        const dot = new THREE.Mesh(new THREE.SphereGeometry(0.008 * this.sceneSize, 8, 6),
          new THREE.MeshBasicMaterial({ color: colour, depthTest: false }));
        dot.position.copy(p);
        dot.renderOrder = 10;
        this.contacts.add(dot);
        const len = force.length() * this.mmPerN;
        if (len > 0.01 * this.sceneSize) {
          const arrow = new THREE.ArrowHelper(force.clone().normalize(), p, len, colour, 0.2 * len, 0.1 * len);
          arrow.line.material.depthTest = false;
          arrow.cone.material.depthTest = false;
          arrow.renderOrder = 10;
          arrow.line.renderOrder = 10;
          arrow.cone.renderOrder = 10;
          this.contacts.add(arrow);
        }
      }
    }
    this.render();
  }

  play() {
    if (!this.replay) return;
    if (this.frame >= this.replay.frames.length - 1) this.frame = 0;
    this.playing = true;
    this.playButton.textContent = 'pause';
    let last = performance.now();
    const step = (now) => {
      if (!this.playing) return;
      // real time: advance by the simulated time that has passed on the wall clock
      const frames = this.replay.frames;
      let k = this.frame;
      const t = frames[k].t_s + (now - last) / 1000;
      last = now;
      while (k < frames.length - 1 && frames[k + 1].t_s <= t) ++k;
      if (k === this.frame && k < frames.length - 1) ++k;
      this.show(k);
      this.framesShown++;
      if (k >= frames.length - 1) return this.pause();
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  pause() {
    this.playing = false;
    this.playButton.textContent = 'play';
  }

  render() { this.renderer.render(this.scene, this.camera); }
}

let viewer;

// ---- the page ----------------------------------------------------------------------------
function main() {
  const app = document.getElementById('app');
  app.append(el('header', {}, el('h1', {}, `fingerforge — ${R.summary.scenario}`), el('p', {}, R.summary.headline)));
  for (const p of [answerPanel(), qualityPanel(), convergencePanel(), alignmentPanel(), comparePanel(), summaryPanel()])
    if (p) app.append(p);
  window.ffReport = { plots, data: R, openSample: (axis, i) => openSample(R.alignment.axes.find((a) => a.axis === axis), i) };
}

main();
