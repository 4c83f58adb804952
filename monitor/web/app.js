// The page of `tdswitch-monitor serve`: the live feed (Server-Sent Events from /api/live, merged as
// monitor/live_feed.hpp says) and recorded runs (/api/run) drawn with dygraphs. Everything it plots
// stays in window.tdswitch, where a test reads it.
'use strict';
const token = new URLSearchParams(location.search).get('token');
const url = (path) => token ? path + (path.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token) : path;
const $ = (id) => document.getElementById(id);
const COLUMNS = { td_std: 1, td_mean: 2, success: 3, switch: 4 };  // in a row [episode, td_std, td_mean, success_ratio, on]
const TITLES = { td_std: 'TD std per episode', td_mean: 'TD mean per episode', success: "success ratio (the plant's window)",
                 switch: 'switch (1: learning on)' };
const T = window.tdswitch = { live: { runs: {} }, recorded: null, evaluation: null, paused: false,
                              source: '', agent: '', graphs: {}, plotted: {}, batches: 0 };

function status(text, error) { $('status').textContent = text; $('status').className = error ? 'error' : ''; }
function escape(s) { return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c])); }
function table(head, rows) {
  return '<table><tr>' + head.map((h) => '<th>' + escape(h) + '</th>').join('') + '</tr>' +
    rows.map((r) => '<tr' + (r.cls ? ' class="' + r.cls + '"' : '') + '>' +
      r.cells.map((c) => '<td>' + (c && c.html ? c.html : escape(c)) + '</td>').join('') + '</tr>').join('') + '</table>';
}

// ---- the live feed -----------------------------------------------------------------------------
function merge(full, delta) {  // as monitor/live_feed.cpp merges: arrays appended, processes by role, the rest replaced
  for (const key of Object.keys(delta)) {
    if (key === 'episodes' || key === 'loop') {
      full[key] = full[key] || {};
      for (const k of Object.keys(delta[key])) full[key][k] = (full[key][k] || []).concat(delta[key][k]);
    } else if (key === 'processes') {
      full[key] = Object.assign(full[key] || {}, delta[key]);
    } else if (key === 'changes' || key === 'rates') {
      full[key] = (full[key] || []).concat(delta[key]);
    } else {
      full[key] = delta[key];
    }
  }
}
function connect() {
  const events = new EventSource(url('/api/live'));
  events.addEventListener('snapshot', (e) => { T.live = JSON.parse(e.data); liveChanged(); });
  events.addEventListener('batch', (e) => {
    const batch = JSON.parse(e.data);
    for (const run of Object.keys(batch.runs || {})) {
      T.live.runs[run] = T.live.runs[run] || {};
      merge(T.live.runs[run], batch.runs[run]);
    }
    T.live.seq = batch.seq;
    T.batches++;
    liveChanged();
  });
  events.onerror = () => status('live stream interrupted; reconnecting', true);
}
function liveChanged() {
  fillSources();
  if (T.source.startsWith('live:') && !T.paused) draw();
  if (T.source.startsWith('live:')) status('live, batch ' + (T.live.seq || 0) + (T.paused ? ' (paused)' : ''));
}

// ---- the source and agent choosers ---------------------------------------------------------------
let recordedList = { runs: [], evaluations: [] };
function fillSources() {
  const options = Object.keys(T.live.runs).sort().map((r) => ['live:' + r, 'live: ' + r + (T.live.runs[r].ended ? ' (ended)' : '')]);
  for (const r of recordedList.runs) options.push(['run:' + r.path, 'recorded: ' + r.path + (r.error ? ' (error)' : '')]);
  for (const e of recordedList.evaluations) options.push(['eval:' + e.path, 'evaluation: ' + e.path]);
  const select = $('source');
  const wanted = options.map((o) => o[0]).join('\n');
  if (select.dataset.options !== wanted) {
    select.innerHTML = options.map((o) => '<option value="' + escape(o[0]) + '">' + escape(o[1]) + '</option>').join('');
    select.dataset.options = wanted;
    if (!T.source && options.length) T.source = options[0][0];
    select.value = T.source;
    if (T.source && !T.shown) { T.shown = true; open(T.source); }
  }
}
function agentsOf(data) { return data ? Object.keys(data.episodes || data.agents || {}) : []; }
function fillAgents(agents) {
  const select = $('agent');
  if (select.dataset.options !== agents.join('\n')) {
    select.innerHTML = agents.map((a) => '<option>' + escape(a) + '</option>').join('');
    select.dataset.options = agents.join('\n');
  }
  if (!agents.includes(T.agent)) T.agent = agents.includes('defender') ? 'defender' : (agents[0] || '');
  select.value = T.agent;
}
function open(source) {
  T.source = source;
  T.recorded = null;
  $('evaluation').classList.add('hidden');
  $('episode-panes').classList.remove('hidden');
  if (source.startsWith('run:')) return openRecorded(source.slice(4));
  if (source.startsWith('eval:')) return openEvaluation(source.slice(5));
  draw();
}

// ---- recorded runs -----------------------------------------------------------------------------
async function getJson(path) {
  const res = await fetch(url(path));
  const body = await res.json();
  if (!res.ok) throw new Error(body.error || res.statusText);
  return body;
}
async function openRecorded(path, from, to) {
  const started = performance.now();
  try {
    let q = '/api/run?path=' + encodeURIComponent(path) + '&max=' + (T.maxPoints || 2000);
    if (from !== undefined) q += '&from=' + Math.floor(from) + '&to=' + Math.ceil(to);
    const data = await getJson(q);
    const fetched = performance.now();
    if (from === undefined) T.recorded = { path: path, overview: data, view: data };
    else if (T.recorded && T.recorded.path === path) T.recorded.view = data;
    else return;
    status('recorded ' + path + ': ' + data.episodes + ' episodes' + (data.decimated ? ' (decimated; zoom for every episode)' : ''));
    draw(from === undefined ? null : [from, to]);
    T.recorded.timing = { fetch_ms: fetched - started, draw_ms: performance.now() - fetched };
  } catch (e) {
    T.recorded = { path: path, error: e.message };
    status(e.message, true);
    draw();
  }
}
async function openEvaluation(path) {
  try {
    const e = T.evaluation = await getJson('/api/evaluation?path=' + encodeURIComponent(path));
    $('episode-panes').classList.add('hidden');
    const link = (run) => run ? { html: '<a href="#" data-run="' + escape(run) + '">' + escape(run) + '</a>' } : '-';
    $('evaluation').innerHTML = '<h2>' + escape(path) + ' (' + escape(e.game) + ')</h2>' +
      table(['LLP', 'schedule', 'label', 'seed', 'success', 'learning episodes', 'breaking changes', 'reacted', 'run'],
        e.runs.map((r) => ({ cells: [r.llp, r.schedule, r.label, r.seed, Number(r.success).toFixed(3), r.learning_episodes,
          r.breaking_changes, r.reacted, link(r.run)] }))) +
      '<p>' + e.bad_segments.length + ' bad segments (collapse, shortfall, stuck) marked in their runs.</p>';
    $('evaluation').classList.remove('hidden');
    status('evaluation ' + path + ': ' + e.runs.length + ' runs');
  } catch (err) { status(err.message, true); }
}
$('evaluation').addEventListener('click', (ev) => {
  const run = ev.target.dataset && ev.target.dataset.run;
  if (!run) return;
  ev.preventDefault();
  $('source').value = 'run:' + run;
  open('run:' + run);
});

// ---- the panes ---------------------------------------------------------------------------------
function current() {  // {episodes: {agent: rows}, changes, bad, live run or null}
  if (T.source.startsWith('live:')) {
    const run = T.live.runs[T.source.slice(5)] || {};
    return { episodes: run.episodes || {}, changes: run.changes || [], bad: [], run: run };
  }
  const v = T.recorded && T.recorded.view;
  if (!v) return { episodes: {}, changes: [], bad: [], run: null };
  const rows = {};
  for (const a of Object.keys(v.agents)) rows[a] = v.agents[a];
  return { episodes: rows, changes: v.changes, bad: v.bad_segments, run: null };
}
function marks(data) {  // vertical lines at the changes with their parameters, bad segments shaded
  return (canvas, area, g) => {
    const first = data.changes.length ? data.changes[0].episode : 0;
    canvas.save();
    for (const b of data.bad) {
      const x0 = g.toDomXCoord(b.from), x1 = g.toDomXCoord(b.to + 1);
      canvas.fillStyle = 'rgba(220, 40, 40, 0.15)';
      canvas.fillRect(x0, area.y, x1 - x0, area.h);
      canvas.fillStyle = '#a00';
      canvas.fillText(b.verdict, x0 + 2, area.y + area.h - 4);
    }
    let labelEnd = -1e9, row = 0;
    data.changes.forEach((c) => {
      const x = g.toDomXCoord(c.episode);
      if (x < area.x - 1 || x > area.x + area.w + 1) return;
      if (c.episode !== first || c.joined) {
        canvas.strokeStyle = '#c60';
        canvas.beginPath(); canvas.moveTo(x, area.y); canvas.lineTo(x, area.y + area.h); canvas.stroke();
      }
      const at = Math.max(x, area.x) + 3;
      if (at < labelEnd + 4 && row === 1) return;  // no room for its parameters: the line alone
      row = at < labelEnd + 4 ? 1 : 0;  // staggered: two close changes stay legible
      canvas.fillStyle = '#c60';
      const text = Object.keys(c.environment).map((k) => k + '=' + (+c.environment[k]).toPrecision(3)).join(' ');
      canvas.fillText(text, at, area.y + 10 + 11 * row);
      if (row === 0) labelEnd = at + canvas.measureText(text).width;
    });
    canvas.restore();
  };
}
const short = (v) => (Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-2 && v !== 0)) ? v.toExponential(1) : String(+v.toPrecision(3));
function makeGraph(id, labels, extra) {
  const g = new Dygraph($(id), [[0, null]], Object.assign({ labels: labels, connectSeparatedPoints: true, legend: 'onmouseover',
    labelsSeparateLines: false, animatedZooms: false, interactionModel: Dygraph.defaultInteractionModel,
    axes: { y: { axisLabelWidth: 60, axisLabelFormatter: short }, y2: { axisLabelWidth: 40, axisLabelFormatter: short } } },
  extra || {}));
  T.graphs[id] = g;
  return g;
}
function setup() {
  const episodePanes = Object.keys(COLUMNS).map((id) => makeGraph(id, ['episode', id], {
    stepPlot: id === 'switch', valueRange: id === 'switch' ? [-0.1, 1.1] : (id === 'success' ? [-0.02, 1.02] : null),
    zoomCallback: (lo, hi) => zoomed(lo, hi) }));
  Dygraph.synchronize(episodePanes, { zoom: true, range: false, selection: true });
  const timePanes = ['period', 'lateness', 'misses', 'rates'].map((id) => makeGraph(id, ['t', id]));
  Dygraph.synchronize(timePanes, { zoom: true, range: false, selection: true });
}
let zoomTimer = null;
function zoomed(lo, hi) {  // a recorded run shown decimated: the zoomed window at full resolution
  if (!T.recorded || !T.recorded.overview || !T.recorded.overview.decimated) return;
  clearTimeout(zoomTimer);
  const o = T.recorded.overview;
  zoomTimer = setTimeout(() => {
    if (lo <= 1 && hi >= o.episodes) { T.recorded.view = o; draw(); } else openRecorded(T.recorded.path, Math.max(1, lo), hi);
  }, 150);
}
function paneAgent(id, agents) {  // territory: the defender's TD panes, the invader's win ratio
  return id === 'success' && agents.includes('invader') ? 'invader' : T.agent;
}
function draw(window_) {
  const data = current();
  const agents = Object.keys(data.episodes);
  fillAgents(agents);
  for (const id of Object.keys(COLUMNS)) {
    const agent = paneAgent(id, agents);
    const rows = (data.episodes[agent] || []).map((r) => [r[0], r[COLUMNS[id]]]);
    T.plotted[id] = { agent: agent, rows: rows };
    const title = id === 'success' && agent === 'invader' ? "invader's win ratio" : TITLES[id];
    $('title-' + id).textContent = title + ': ' + (agent || 'no agent');
    const options = { file: rows.length ? rows : [[0, null]], labels: ['episode', agent + ' ' + id], underlayCallback: marks(data) };
    if (window_) options.dateWindow = window_;
    T.graphs[id].updateOptions(options);
  }
  drawInfo(data.run);
  drawTime(data.run);
}
function joinByTime(series, column) {  // {role: rows} -> rows [t, role1, role2, ...] with nulls
  const roles = Object.keys(series).sort();
  const rows = [];
  roles.forEach((role, i) => series[role].forEach((r) => {
    const row = [r[0]].concat(roles.map(() => null));
    row[1 + i] = r[column];
    rows.push(row);
  }));
  rows.sort((a, b) => a[0] - b[0]);
  return { roles: roles, rows: rows };
}
function drawTime(run) {
  const loop = (run && run.loop) || {};
  const two = (column, name) => {
    const p50 = joinByTime(loop, column), p99 = joinByTime(loop, column + 1);
    const rows = p50.rows.map((r, k) => r.concat(p99.rows[k].slice(1)));
    return { rows: rows, labels: ['t'].concat(p50.roles.map((r) => r + ' p50'), p99.roles.map((r) => r + ' p99')) };
  };
  const panes = { period: two(1), lateness: two(3) };
  const misses = joinByTime(loop, 5);
  panes.misses = { rows: misses.rows, labels: ['t'].concat(misses.roles) };
  panes.rates = { rows: (run && run.rates) || [], labels: ['t', 'episodes/s', 'exchanges/s'],
                  series: { 'episodes/s': { axis: 'y2' } } };
  $('time-panes').classList.toggle('hidden', !run);  // a recorded run has no loop timing
  for (const id of Object.keys(panes)) {
    const p = panes[id];
    T.plotted[id] = p;
    const empty = !p.rows.length || p.labels.length < 2;
    $(id).parentNode.classList.toggle('hidden', empty);  // lockstep has no loop timing, real time no rates
    if (!empty) T.graphs[id].resize();
    T.graphs[id].updateOptions({ file: empty ? [[0, null]] : p.rows, labels: empty ? ['t', id] : p.labels, series: p.series || {} });
  }
}
function drawInfo(run) {
  if (!run) { $('participants').innerHTML = $('processes').innerHTML = $('mismatches').innerHTML = ''; return; }
  $('participants').innerHTML = '<b>participants</b>' + table(['role', 'executable', 'host', 'pid', 'alive'],
    (run.participants || []).map((p) => ({ cls: p.alive ? '' : 'gone', cells: [p.role, p.process || '?', p.host || '?', p.pid || '?', p.alive ? 'yes' : 'no'] })));
  const causes = ['invalid', 'wrong_run', 'stale', 'future', 'duplicate', 'unknown_agent', 'foreign_writer'];
  const procs = run.processes || {};
  $('processes').innerHTML = '<b>processes (LoopStats)</b>' + table(['role', 'period ms', 'rate/s', 'lateness p99 ms', 'misses', 'dropped by cause'],
    Object.keys(procs).sort().map((role) => {
      const p = procs[role];
      const dropped = causes.filter((c) => p.dropped && p.dropped[c]).map((c) => c + ' ' + p.dropped[c]).join(', ') || 'none';
      return { cells: [role, p.nominal_period_ms ? p.nominal_period_ms.toFixed(1) : 'lockstep', p.rate_per_s.toFixed(1),
        p.lateness_p99_ms.toFixed(3), p.misses, dropped] };
    }));
  const m = run.mismatches || [];
  $('mismatches').innerHTML = '<b>QoS mismatches</b>' + (m.length ? table(['topic', 'writer', 'offers', 'reader', 'requests'],
    m.map((x) => ({ cells: [x.topic, x.writer, x.offered, x.reader, x.requested] }))) : '<p>none</p>');
}

$('source').addEventListener('change', (e) => open(e.target.value));
$('agent').addEventListener('change', (e) => { T.agent = e.target.value; draw(); });
$('pause').addEventListener('click', () => {
  T.paused = !T.paused;
  $('pause').textContent = T.paused ? 'resume' : 'pause';
  if (!T.paused) draw();
  liveChanged();
});

setup();
connect();
getJson('/api/runs').then((list) => { recordedList = list; fillSources(); }).catch(() => {});
