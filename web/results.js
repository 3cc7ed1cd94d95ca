// The results pages: per eval run (eval --json) the chapter 4 plots, error against distance
// and against angular speed per axis and the rotation error against both; per eval-touch
// report (eval-touch --json) each condition's contingency table as a heat map (Fig. 5.4).
// Plain canvas drawing; every plot records how many points it drew (data-points).
const $ = (id) => document.getElementById(id);
const AXES = [['X', '#d62728'], ['Y', '#2ca02c'], ['Z', '#1f77b4']];

function lineChart(canvas, title, xLabel, yLabel, series) {
  const ctx = canvas.getContext('2d');
  const W = canvas.width, H = canvas.height, L = 56, R = 12, T = 26, B = 40;
  const all = series.flatMap((s) => s.points);
  canvas.dataset.points = String(all.length);
  ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, W, H);
  ctx.fillStyle = '#222'; ctx.font = '13px sans-serif'; ctx.fillText(title, L, 16);
  if (all.length === 0) { ctx.fillText('no data', W / 2 - 20, H / 2); return; }
  const xs = all.map((p) => p[0]), ys = all.map((p) => p[1]);
  const x0 = Math.min(...xs), x1 = Math.max(...xs) === x0 ? x0 + 1 : Math.max(...xs);
  const y0 = 0, y1 = Math.max(...ys) > 0 ? Math.max(...ys) * 1.1 : 1;
  const px = (x) => L + (x - x0) / (x1 - x0) * (W - L - R), py = (y) => H - B - (y - y0) / (y1 - y0) * (H - T - B);
  ctx.strokeStyle = '#888'; ctx.beginPath(); ctx.moveTo(L, T); ctx.lineTo(L, H - B); ctx.lineTo(W - R, H - B); ctx.stroke();
  ctx.fillStyle = '#444'; ctx.font = '11px sans-serif';
  for (let k = 0; k <= 4; ++k) {
    const y = y0 + (y1 - y0) * k / 4, x = x0 + (x1 - x0) * k / 4;
    ctx.fillText(y.toPrecision(3), 18, py(y) + 4);
    ctx.fillText(x.toPrecision(3), px(x) - 12, H - B + 14);
  }
  ctx.fillText(xLabel, W / 2 - 40, H - 6);
  ctx.save(); ctx.translate(12, H / 2 + 30); ctx.rotate(-Math.PI / 2); ctx.fillText(yLabel, 0, 0); ctx.restore();
  series.forEach((s, k) => {
    ctx.strokeStyle = s.color; ctx.fillStyle = s.color; ctx.lineWidth = 2; ctx.beginPath();
    s.points.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(px(x), py(y)) : ctx.lineTo(px(x), py(y))));
    ctx.stroke();
    s.points.forEach(([x, y]) => { ctx.beginPath(); ctx.arc(px(x), py(y), 3, 0, 2 * Math.PI); ctx.fill(); });
    ctx.fillText(s.name, W - R - 90, T + 12 + 14 * k);
  });
}

function binSeries(bins, pick) {
  return bins.filter((b) => b.n > 0).map((b) => [(b.low + b.high) / 2, pick(b)]);
}

function addCanvas(parent, id) {
  const canvas = document.createElement('canvas');
  canvas.width = 420; canvas.height = 260; canvas.id = id; canvas.className = 'plot';
  parent.appendChild(canvas);
  return canvas;
}

function showRun(parent, run, index) {
  const div = document.createElement('div');
  div.className = 'run';
  const r = run.report;
  const h = document.createElement('h3');
  h.textContent = `${run.file}: ${r.n_matched} of ${r.n_truth} truth samples matched; rotation ${r.angle_deg.mean_abs.toFixed(2)}° mean, ${r.angle_deg.max_abs.toFixed(2)}° max`;
  div.appendChild(h);
  for (const [key, label, unit] of [['vs_distance_mm', 'distance from the camera', 'mm'], ['vs_angular_speed_rad_s', 'angular speed', 'rad/s']]) {
    const bins = r[key] ?? [];
    const name = key === 'vs_distance_mm' ? 'distance' : 'speed';
    lineChart(addCanvas(div, `plot-${name}-${index}`), `Position error against ${label}`, `${label} (${unit})`, 'mean |error| (mm)',
      AXES.map(([axis, color], k) => ({ name: `|${axis}|`, color, points: binSeries(bins, (b) => b.mean_abs[k]) })));
    lineChart(addCanvas(div, `plot-rotation-${name}-${index}`), `Rotation error against ${label}`, `${label} (${unit})`, 'mean angle (°)',
      [{ name: 'rotation', color: '#9467bd', points: binSeries(bins, (b) => b.mean_angle_deg) }]);
  }
  parent.appendChild(div);
}

function showRotationPerRun(parent, runs) {
  // The rotation error over time of every run (eval --json: rotation_error_over_time), the
  // time from each run's first sample.
  const colors = ['#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
  lineChart(addCanvas(parent, 'plot-rotation-runs'), 'Rotation error over time, per run', 'time (s)', 'angle (°)',
    runs.map((run, i) => {
      const rows = run.report.rotation_error_over_time?.rows ?? [];
      const t0 = rows.length > 0 ? rows[0][0] : 0;
      return { name: run.file, color: colors[i % colors.length], points: rows.map(([t, angle]) => [t - t0, angle]) };
    }));
}

function heatTable(parent, condition, id) {
  const table = document.createElement('table');
  table.className = 'heat';
  table.id = id;
  const columns = condition.contingency.columns;
  const head = table.insertRow();
  head.insertCell().textContent = 'instructed \\ detected';
  for (const c of columns) head.insertCell().textContent = String(c);
  let nCells = 0;
  for (const row of condition.contingency.rows) {
    const tr = table.insertRow();
    tr.insertCell().textContent = row.name ?? String(row.instructed);
    const total = row.detected.reduce((a, b) => a + b, 0) || 1;
    row.detected.forEach((count, j) => {
      const td = tr.insertCell();
      td.textContent = String(count);
      const share = count / total;
      const diagonal = columns[j] === row.instructed;
      td.style.background = diagonal ? `rgba(31, 119, 180, ${share})` : `rgba(214, 39, 40, ${share})`;
      if (share > 0.5) td.style.color = 'white';
      ++nCells;
    });
  }
  table.dataset.cells = String(nCells);
  const caption = table.createCaption();
  caption.textContent = `${condition.n_zones} zone${condition.n_zones === 1 ? '' : 's'}: accuracy ${(100 * condition.accuracy).toFixed(1)} % of ${condition.n_trials} trials`;
  parent.appendChild(table);
}

export async function showResults(info) {
  $('results').hidden = false;
  $('results-folder').textContent = info.folder ?? '';
  const results = await (await fetch('/api/results')).json();
  const runs = $('runs');
  results.runs.forEach((run, i) => showRun(runs, run, i));
  if (results.runs.length > 0) showRotationPerRun(runs, results.runs);
  else runs.textContent = 'no eval results in this folder';
  const tables = $('touch-tables');
  let k = 0;
  for (const t of results.touch) {
    const h = document.createElement('h3');
    h.textContent = t.file;
    tables.appendChild(h);
    for (const condition of t.report.conditions ?? []) heatTable(tables, condition, `contingency-${k++}`);
  }
  if (results.touch.length === 0) tables.textContent = 'no eval-touch results in this folder';
  document.body.dataset.resultsReady = 'true';
}
