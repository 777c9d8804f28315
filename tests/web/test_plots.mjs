// test_plots: the plot builders of web/plots.js on results that lack what a
// plot needs (node, no browser): an empty sweep (every angle failed), a
// sweep without any transition, a landscape without snapshots or exact
// steady state, a fit without laws.  Each gives words, never an exception
// or a plot without points.
import assert from 'node:assert/strict';
import { sweepPlots, landscapePlots, fluxFitPlots } from '../../web/plots.js';

const failed = { angles: [{ theta_deg: 22, perturbation_m: 0, state: 'failed', error: { code: 'x' } },
                          { theta_deg: 26, perturbation_m: 0, state: 'failed', error: { code: 'x' } }] };
let s = sweepPlots(failed);
assert.equal(s.specs.length, 0);
assert.match(s.message, /Every angle failed \(2\)/);
assert.match(sweepPlots({}).message, /no angles/);

// One static angle: profiles, but no z_c, so no collapse points and no mu_c.
const bins = 4, nul = Array(bins).fill(null);
const profile = { z_m: [0.001, 0.002, 0.003, 0.004], u_x_m_s: [1e-9, 2e-9, -1e-9, 3e-9], u_x_m_s_err: nul,
                  mu: [0.3, 0.31, 0.32, 0.33], mu_err: nul, mu_grain: nul, packing_fraction: [0.6, 0.6, 0.59, 0.5],
                  packing_fraction_err: nul, inertial_number: nul, inertial_number_err: nul };
const still = { angles: [{ theta_deg: 20, perturbation_m: 0, state: 'done', profile, z_c_m: null, u_x_c_m_s: null,
                           mu_c: null, surface_u_x_m_s: 1e-9 }, failed.angles[0]],
                collapse: { perturbation_m: 0, beta: null, points: [], creep_fit: { k: null }, flow_fit: {} },
                repose_angle_deg: null };
s = sweepPlots(still);
assert.match(s.message, /1 of 2 angles failed/);
const byId = Object.fromEntries(s.specs.map(p => [p.id, p]));
const points = id => byId[id].datasets.filter(d => d && d.data.length).length;
assert.equal(points('sweep-ux'), 1);              // the non-positive u_x is dropped on the log axis
assert.equal(byId['sweep-ux'].datasets[0].data.length, 3);
assert.equal(points('sweep-I'), 0);                // no inertial number: the plot says so
assert.match(byId['sweep-I'].empty, /No angle/);
assert.equal(points('sweep-collapse'), 0);
assert.match(byId['sweep-collapse'].empty, /no collapse/);
assert.equal(points('sweep-muc'), 0);
assert.match(byId['sweep-muc'].empty, /no μ_c/);
for (const p of s.specs) {
  assert.match(p.x.label, /\(.+\)$/, p.id);
  assert.match(p.y.label, /\(.+\)$/, p.id);
}

// One angle with a mu_c: the repose line still has a length on both plots.
const one = { angles: [{ ...still.angles[0], theta_deg: 26, z_c_m: 0.002, u_x_c_m_s: 1e-6, mu_c: 0.43,
                         surface_u_x_m_s: 0.3 }], repose_angle_deg: 26 };
const oneById = Object.fromEntries(sweepPlots(one).specs.map(p => [p.id, p]));
for (const id of ['sweep-muc', 'sweep-surface']) {
  const ref = oneById[id].datasets.find(d => /repose angle/.test(d.label));
  assert.ok(ref && ref.data[0].x === 26 && ref.data[1].x === 26 && ref.data[0].y < ref.data[1].y, id);
}

// A landscape result with only a final profile and no S_c (linear law).
const land = landscapePlots({ final: { t_yr: 1, x_m: [0, 1], z_m: [1, 0], x_face_m: [0, 0.5, 1], S: [0, 1, 0],
                                       q_m2_per_yr: [0, 1, 0] }, flux_law: { type: 'linear' } });
assert.deepEqual(land.map(p => p.datasets.filter(d => d.data.length).length), [1, 1, 1]);
assert.equal(landscapePlots({}).every(p => p.datasets.every(d => d.data.length === 0)), true);

// A fit with no laws and no data.
assert.equal(fluxFitPlots({}, {})[0].datasets.every(d => d.data.length === 0), true);
console.log('test_plots: ok');
