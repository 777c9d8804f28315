// plots: the result plots of each kind, drawn by Chart.js (Debian's
// libjs-chart.js, served as /web/chart.js).  Every axis names its quantity
// and unit; each plot saves as PNG and its data as CSV.  A plot without
// data says why in words instead of drawing empty axes.
import { el, notice } from './ui.js';
import { saveBlob } from './api.js';

const COLORS = ['#0b5cad', '#d1242f', '#1a7f37', '#9a6700', '#8250df', '#bf3989', '#0a7e8c',
                '#57606a', '#fb8500', '#2da44e'];
const color = i => COLORS[i % COLORS.length];

// Chart.js draws no error bars: this plugin draws each point's
// ds.errorBars[j] = {xMin, xMax, yMin, yMax} (any may be missing).
const errorBars = {
  id: 'creepdErrorBars',
  afterDatasetsDraw(chart) {
    const { ctx, scales: { x, y } } = chart;
    chart.data.datasets.forEach((ds, i) => {
      if (!ds.errorBars || !chart.isDatasetVisible(i)) return;
      const meta = chart.getDatasetMeta(i);
      ctx.save();
      ctx.strokeStyle = ds.borderColor;
      ctx.lineWidth = 1;
      meta.data.forEach((pt, j) => {
        const e = ds.errorBars[j];
        if (!e) return;
        const seg = (x0, y0, x1, y1) => { ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke(); };
        if (e.yMin !== undefined && e.yMax !== undefined) {
          const a = y.getPixelForValue(e.yMin), b = y.getPixelForValue(e.yMax);
          seg(pt.x, a, pt.x, b); seg(pt.x - 3, a, pt.x + 3, a); seg(pt.x - 3, b, pt.x + 3, b);
        }
        if (e.xMin !== undefined && e.xMax !== undefined) {
          const a = x.getPixelForValue(e.xMin), b = x.getPixelForValue(e.xMax);
          seg(a, pt.y, b, pt.y); seg(a, pt.y - 3, a, pt.y + 3); seg(b, pt.y - 3, b, pt.y + 3);
        }
      });
      ctx.restore();
    });
  },
};

// A white background, so that the saved PNG is not transparent.
const background = {
  id: 'creepdBackground',
  beforeDraw(chart) {
    const { ctx } = chart;
    ctx.save();
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, chart.width, chart.height);
    ctx.restore();
  },
};

// Log axes label their decades only, as powers of ten.
const SUP = { '-': '⁻', 0: '⁰', 1: '¹', 2: '²', 3: '³', 4: '⁴', 5: '⁵', 6: '⁶', 7: '⁷', 8: '⁸', 9: '⁹' };
function decade(v) {
  const k = Math.log10(v);
  if (Math.abs(k - Math.round(k)) > 1e-9) return '';
  return '10' + String(Math.round(k)).split('').map(c => SUP[c]).join('');
}

const finite = v => typeof v === 'number' && isFinite(v);

// Points {x, y} of two arrays, without nulls (and without values <= 0 on
// a log axis); errors (optional) follow the points they belong to.
function points(xs, ys, { xLog = false, yLog = false, xErr = null, yErr = null } = {}) {
  const data = [], bars = [];
  for (let i = 0; i < Math.min(xs.length, ys.length); i++) {
    const x = xs[i], y = ys[i];
    if (!finite(x) || !finite(y) || (xLog && x <= 0) || (yLog && y <= 0)) continue;
    data.push({ x, y });
    const e = {};
    if (xErr && finite(xErr[i]) && xErr[i] > 0) {
      e.xMin = xLog ? Math.max(x - xErr[i], x / 10) : x - xErr[i];
      e.xMax = x + xErr[i];
    }
    if (yErr && finite(yErr[i]) && yErr[i] > 0) {
      e.yMin = yLog ? Math.max(y - yErr[i], y / 10) : y - yErr[i];
      e.yMax = y + yErr[i];
    }
    bars.push(Object.keys(e).length ? e : null);
  }
  return { data, bars: bars.some(b => b) ? bars : null };
}

export function line(label, xs, ys, i, opts = {}) {
  const { data, bars } = points(xs, ys, opts);
  return { label, data, showLine: true, borderColor: color(i), backgroundColor: color(i),
           borderWidth: opts.width || 1.5, borderDash: opts.dash || [], pointRadius: opts.pointRadius ?? 0,
           errorBars: bars };
}

export function markers(label, xs, ys, i, opts = {}) {
  const { data, bars } = points(xs, ys, opts);
  return { label, data, showLine: false, borderColor: opts.edge || color(i), backgroundColor: color(i),
           pointRadius: opts.radius || 3, pointStyle: opts.style || 'circle', borderWidth: opts.edge ? 2 : 1,
           errorBars: bars };
}

// A reference line through two points (a threshold, a marked position).
export function reference(label, x0, y0, x1, y1, i) {
  return { label, data: [{ x: x0, y: y0 }, { x: x1, y: y1 }], showLine: true, borderColor: color(i),
           backgroundColor: color(i), borderDash: [6, 4], borderWidth: 1.5, pointRadius: 0 };
}

function csvOf(chart) {
  const rows = ['series,x,y,x_min,x_max,y_min,y_max'];
  const q = s => '"' + String(s).replace(/"/g, '""') + '"';
  for (const ds of chart.data.datasets) {
    ds.data.forEach((p, j) => {
      const e = (ds.errorBars && ds.errorBars[j]) || {};
      rows.push([q(ds.label), p.x, p.y, e.xMin ?? '', e.xMax ?? '', e.yMin ?? '', e.yMax ?? ''].join(','));
    });
  }
  return rows.join('\n') + '\n';
}

// A plot card: spec = {id, title, x: {label, log}, y: {label, log}, datasets, empty}.
// With no dataset holding a point, the card says spec.empty instead.
export function plot(spec) {
  const fig = el('figure', { class: 'plot', 'data-plot': spec.id },
    el('figcaption', { id: 'cap-' + spec.id }, spec.title));
  const datasets = spec.datasets.filter(d => d && d.data.length);
  if (!datasets.length) {
    fig.append(el('div', { class: 'nodata', role: 'note' }, spec.empty || 'No data to plot.'));
    return { fig, chart: null };
  }
  const canvas = el('canvas', { role: 'img', 'aria-labelledby': 'cap-' + spec.id,
    'aria-label': `${spec.title}: ${spec.y.label} against ${spec.x.label}` });
  fig.append(el('div', { class: 'canvas' }, canvas));
  const axis = a => ({ type: a.log ? 'logarithmic' : 'linear', title: { display: true, text: a.label },
                       ticks: a.log ? { callback: decade, maxRotation: 0 } : {} });
  const chart = new Chart(canvas, {
    type: 'scatter',
    data: { datasets },
    options: {
      responsive: true, maintainAspectRatio: false, animation: false,
      scales: { x: axis(spec.x), y: axis(spec.y) },
      plugins: { legend: { position: 'bottom', labels: { boxWidth: 14 } }, title: { display: false } },
    },
    plugins: [background, errorBars],
  });
  const base = spec.id;
  fig.append(el('div', { class: 'tools' },
    el('button', { type: 'button', onclick: () => canvas.toBlob(b => saveBlob(b, base + '.png')) }, 'Save PNG'),
    el('button', { type: 'button', onclick: () => saveBlob(new Blob([csvOf(chart)], { type: 'text/csv' }), base + '.csv') },
      'Save CSV')));
  return { fig, chart };
}

const range = xs => { const f = xs.filter(finite); return [Math.min(...f), Math.max(...f)]; };
const linspace = (a, b, n) => Array.from({ length: n }, (_, i) => a + (b - a) * i / (n - 1));

// ---- landscape ----------------------------------------------------------

export function landscapePlots(r) {
  const specs = [];
  const fin = r.final || {};
  const snaps = Array.isArray(r.snapshots) ? r.snapshots : [];
  const exact = r.steady_state_exact;
  const fc = r.field_comparison;
  let i = 0;
  const z = snaps.map(s => line(`t = ${s.t_yr} yr`, s.x_m || [], s.z_m || [], i++));
  z.push(line(`final, t = ${fin.t_yr} yr`, fin.x_m || [], fin.z_m || [], i++, { width: 2.5 }));
  if (exact) z.push(line('exact steady state', exact.x_m || [], exact.z_m || [], i++, { dash: [6, 4], width: 2 }));
  if (fc) z.push(markers(`observed (RMSE ${fc.rmse_z_m.toPrecision(3)} m, ${fc.points} points)`,
                         fc.x_m || [], fc.z_obs_m || [], i++, { radius: 4, style: 'rectRot' }));
  specs.push({ id: 'landscape-z', title: 'Elevation z(x)' + (fc ? ` · field RMSE ${fc.rmse_z_m.toPrecision(3)} m` : ''),
               x: { label: 'x (m)' }, y: { label: 'z (m)' }, datasets: z,
               empty: 'The result has no profile.' });

  const S = [line(`final S, t = ${fin.t_yr} yr`, fin.x_face_m || [], fin.S || [], 0, { width: 2 })];
  const Sc = r.flux_law && r.flux_law.S_c;
  const [x0, x1] = range(fin.x_face_m || []);
  const [s0, s1] = range(fin.S || []);
  if (finite(Sc) && finite(x0)) S.push(reference(`S_c = ${Sc}`, x0, Sc, x1, Sc, 1));
  if (finite(r.x_c_m) && finite(s0)) S.push(reference(`x_c = ${r.x_c_m.toPrecision(4)} m`, r.x_c_m, Math.min(0, s0), r.x_c_m,
                                                   Math.max(s1, finite(Sc) ? Sc : s1), 2));
  specs.push({ id: 'landscape-S', title: 'Gradient S(x)', x: { label: 'x (m)' },
               y: { label: 'S = −dz/dx (m/m)' }, datasets: S, empty: 'The result has no gradient.' });

  i = 0;
  const q = snaps.map(s => line(`t = ${s.t_yr} yr`, s.x_face_m || [], s.q_m2_per_yr || [], i++));
  q.push(line(`final, t = ${fin.t_yr} yr`, fin.x_face_m || [], fin.q_m2_per_yr || [], i++, { width: 2.5 }));
  specs.push({ id: 'landscape-q', title: 'Flux q(x)', x: { label: 'x (m)' }, y: { label: 'q (m²/yr)' },
               datasets: q, empty: 'The result has no flux.' });
  return specs;
}

// ---- dem_sweep ----------------------------------------------------------

const angleLabel = a => `${a.theta_deg}°` + (a.perturbation_m ? ` A=${a.perturbation_m} m` : '');

function profilePlot(id, title, angles, key, xLabel, { xLog = false, errKey = null, second = null } = {}) {
  const ds = [];
  angles.forEach((a, i) => {
    const p = a.profile;
    ds.push(line(angleLabel(a) + (second ? ` ${key}` : ''), p[key] || [], p.z_m || [], i,
                 { xLog, xErr: errKey ? p[errKey] : null, pointRadius: 2 }));
    if (second) ds.push(line(angleLabel(a) + ` ${second}`, p[second] || [], p.z_m || [], i, { xLog, dash: [5, 3] }));
  });
  return { id, title, x: { label: xLabel, log: xLog }, y: { label: 'z (m)' }, datasets: ds,
           empty: 'No angle has this profile.' };
}

export function sweepPlots(r) {
  const all = Array.isArray(r.angles) ? r.angles : [];
  const angles = all.filter(a => a.state !== 'failed' && a.profile);
  if (!angles.length) return { specs: [], message: all.length
    ? `Every angle failed (${all.length}): there is nothing to plot.` : 'The sweep has no angles.' };
  const specs = [];
  // u_x(z) on a log axis, z_c marked with its error.
  const u = profilePlot('sweep-ux', 'Velocity u_x(z) per angle, z_c marked', angles, 'u_x_m_s', 'u_x (m/s)',
                        { xLog: true, errKey: 'u_x_m_s_err' });
  angles.forEach((a, i) => {
    if (finite(a.z_c_m) && finite(a.u_x_c_m_s) && a.u_x_c_m_s > 0)
      u.datasets.push(markers(`z_c ${angleLabel(a)} = ${a.z_c_m.toPrecision(3)} m`, [a.u_x_c_m_s], [a.z_c_m], i,
                              { radius: 9, style: 'crossRot', yErr: [a.z_c_err_m], xLog: true, edge: '#000' }));
  });
  specs.push(u);
  specs.push(profilePlot('sweep-mu', 'Friction μ(z) and μ_grain(z) (dashed)', angles, 'mu', 'μ, μ_grain (–)',
                         { errKey: 'mu_err', second: 'mu_grain' }));
  specs.push(profilePlot('sweep-phi', 'Packing fraction φ(z)', angles, 'packing_fraction', 'packing fraction φ (–)',
                         { errKey: 'packing_fraction_err' }));
  specs.push(profilePlot('sweep-I', 'Inertial number I(z)', angles, 'inertial_number', 'inertial number I (–)',
                         { xLog: true, errKey: 'inertial_number_err' }));
  specs.push(collapsePlot(r));
  specs.push(...thetaPlots(r, angles));
  return { specs, message: all.length > angles.length
    ? `${all.length - angles.length} of ${all.length} angles failed; the plots show the others.` : null };
}

function collapsePlot(r) {
  const groups = Array.isArray(r.collapse_by_perturbation) && r.collapse_by_perturbation.length
    ? r.collapse_by_perturbation : (r.collapse ? [r.collapse] : []);
  const ds = [];
  const notes = [];
  groups.forEach((c, i) => {
    const pts = Array.isArray(c.points) ? c.points : [];
    const amp = c.perturbation_m ? `A=${c.perturbation_m} m` : 'A=0';
    ds.push(markers(`points ${amp}`, pts.map(p => p[0]), pts.map(p => p[1]), 2 * i, { yLog: true, radius: 2 }));
    const xs = pts.map(p => p[0]).filter(finite);
    const k = c.creep_fit && c.creep_fit.k;
    if (finite(k) && xs.length) {
      const x = linspace(Math.min(...xs, 0.9), 1, 40);
      ds.push(line(`exp(k(x−1)), k = ${k.toPrecision(3)} ${amp}`, x, x.map(v => Math.exp(k * (v - 1))), 2 * i + 1,
                   { yLog: true, width: 2 }));
    }
    const f = c.flow_fit || {};
    if (finite(f.beta) && finite(f.log_A) && xs.length && Math.max(...xs) > f.x_lo) {
      const x = linspace(f.x_lo, Math.max(...xs), 40);
      ds.push(line(`A(x−1)^β, β = ${f.beta.toPrecision(3)} ± ${finite(f.beta_err) ? f.beta_err.toPrecision(2) : '–'} ${amp}`,
                   x, x.map(v => Math.exp(f.log_A) * Math.pow(v - 1, f.beta)), 2 * i + 1, { yLog: true, width: 2, dash: [6, 3] }));
    }
    notes.push(finite(c.beta) ? `β = ${c.beta.toPrecision(3)} ± ${finite(c.beta_err) ? c.beta_err.toPrecision(2) : '–'} (${amp})`
                              : `no flow branch fitted (${amp})`);
  });
  return { id: 'sweep-collapse', title: 'Collapse u/u_c against μ/μ_c · ' + (notes.join('; ') || 'no collapse'),
           x: { label: 'μ/μ_c (–)' }, y: { label: 'u_x/u_x(z_c) (–)', log: true }, datasets: ds,
           empty: 'No angle found a transition z_c, so there is no collapse to plot.' };
}

function thetaPlots(r, angles) {
  const amps = [...new Set(angles.map(a => a.perturbation_m || 0))];
  const repose = r.repose_angle_deg ?? (r.collapse && r.collapse.repose && r.collapse.repose.theta_deg);
  const mu = [], surf = [];
  amps.forEach((A, i) => {
    const as = angles.filter(a => (a.perturbation_m || 0) === A).sort((p, q) => p.theta_deg - q.theta_deg);
    const lab = `A = ${A} m`;
    mu.push(line('μ_c ' + lab, as.map(a => a.theta_deg), as.map(a => a.mu_c), i,
                 { yErr: as.map(a => a.mu_c_err), pointRadius: 4 }));
    surf.push(line('surface u_x ' + lab, as.map(a => a.theta_deg), as.map(a => a.surface_u_x_m_s), i,
                   { yLog: true, pointRadius: 4 }));
  });
  const thetas = angles.map(a => a.theta_deg);
  // The repose line spans the values; a single value gets a span around it
  // (a line from a value to itself would not show).
  const add = (ds, ys, log) => {
    const f = ys.filter(v => finite(v) && (!log || v > 0));
    if (!finite(repose) || !f.length) return;
    let lo = Math.min(...f), hi = Math.max(...f);
    if (lo === hi) [lo, hi] = log ? [lo / 10, hi * 10] : [lo - Math.max(Math.abs(lo) * 0.1, 0.01), hi + Math.max(Math.abs(hi) * 0.1, 0.01)];
    ds.push(reference(`repose angle ${repose}°`, repose, lo, repose, hi, amps.length));
  };
  add(mu, angles.map(a => a.mu_c), false);
  add(surf, angles.map(a => a.surface_u_x_m_s), true);
  return [
    { id: 'sweep-muc', title: 'μ_c against θ' + (finite(repose) ? `, repose angle ${repose}°` : ''),
      x: { label: 'θ (deg)' }, y: { label: 'μ_c (–)' }, datasets: mu,
      empty: `No angle found a transition, so there is no μ_c (angles ${thetas.join(', ')}°).` },
    { id: 'sweep-surface', title: 'Surface velocity against θ', x: { label: 'θ (deg)' },
      y: { label: 'surface u_x (m/s)', log: true }, datasets: surf, empty: 'No angle has a surface velocity.' },
  ];
}

// ---- flux_fit -----------------------------------------------------------

export function fluxFitPlots(r, params) {
  const S = (params && params.S) || [], q = (params && params.q) || [], err = params && params.q_err;
  const ds = [markers(`data (${S.length} points)`, S, q, 0, { yErr: err, radius: 4 })];
  const laws = Object.entries(r.fits || {});
  const c = r.curves || {};
  laws.forEach(([name, f], i) => {
    if (f.ok && Array.isArray(c[name])) ds.push(line(`${name} fit`, c.S || [], c[name], i + 1, { width: 2 }));
  });
  return [{ id: 'flux-fit', title: 'Flux against gradient: data and fitted laws', x: { label: 'S (m/m)' },
            y: { label: 'q_s (m²/yr)' }, datasets: ds, empty: 'The fit has no data points.' }];
}

export function fluxFitTable(r) {
  const rows = Object.entries(r.fits || {}).map(([name, f]) => {
    const ps = (f.param_names || Object.keys(f.params || {})).map(p => {
      const v = f.params && f.params[p], s = f.sigma && f.sigma[p];
      const fixed = (f.fixed || []).includes(p) ? ' (fixed)' : '';
      return `${p} = ${finite(v) ? v.toPrecision(4) : '–'}` + (finite(s) ? ` ± ${s.toPrecision(2)}` : '') + fixed;
    }).join(', ');
    return el('tr', {}, el('td', {}, name), el('td', {}, f.ok ? ps : (f.message || 'failed')),
      el('td', {}, finite(f.reduced_chi2) ? f.reduced_chi2.toPrecision(3) : '–'),
      el('td', {}, f.identifiable === false ? 'not identifiable' : (f.converged ? 'converged' : (f.message || ''))));
  });
  if (!rows.length) return notice('The fit has no laws.');
  return el('table', { class: 'params', id: 'fit-params' },
    el('thead', {}, el('tr', {}, ['law', 'parameters ± 1σ', 'χ²/dof', 'status'].map(h => el('th', { scope: 'col' }, h)))),
    el('tbody', {}, rows));
}
