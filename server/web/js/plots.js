// Per-dimension plots of a sequence: each step's mean and ±2σ band over its phase, the steps side
// by side, the targets and via-points each step consumed marked where it passes them.
import {clear, fmt, h, s, stepColour} from './dom.js';

const W = 640, H = 150, LEFT = 52, RIGHT = 10, TOP = 22, BOTTOM = 22;

// The dimensions in the library's order when known (x, y, z, gripper), else as the answer lists them.
function dimsOf(sequence, order) {
  for (const st of sequence.steps || []) {
    if (!st.trajectory || !st.trajectory.mean) continue;
    const keys = Object.keys(st.trajectory.mean);
    const known = (order || []).filter((d) => keys.includes(d));
    return known.concat(keys.filter((d) => !known.includes(d)));
  }
  return [];
}

export function renderPlots(container, sequence, {k = 2, dims} = {}) {
  clear(container);
  const steps = (sequence.steps || []).filter((st) => st.trajectory && st.trajectory.phase);
  if (!steps.length) {
    container.append(h('p', {class: 'muted', text: 'No trajectories in the answer.'}));
    return;
  }
  const n = sequence.steps.length;
  for (const dim of dimsOf(sequence, dims || ['x', 'y', 'z', 'gripper'])) {
    let lo = Infinity, hi = -Infinity;
    sequence.steps.forEach((st) => {
      const t = st.trajectory;
      if (!t || !t.mean[dim]) return;
      t.mean[dim].forEach((m, i) => {
        const sd = (t.std && t.std[dim]) ? t.std[dim][i] : 0;
        lo = Math.min(lo, m - k * sd);
        hi = Math.max(hi, m + k * sd);
      });
      for (const c of st.consumed || []) if (c.point && dim in c.point) {
        lo = Math.min(lo, c.point[dim]);
        hi = Math.max(hi, c.point[dim]);
      }
    });
    if (!Number.isFinite(lo)) continue;
    if (hi - lo < 1e-9) {
      lo -= 0.5;
      hi += 0.5;
    }
    const pad = (hi - lo) * 0.06;
    lo -= pad;
    hi += pad;
    const X = (u) => LEFT + (u / n) * (W - LEFT - RIGHT);
    const Y = (v) => TOP + (1 - (v - lo) / (hi - lo)) * (H - TOP - BOTTOM);
    const svg = s('svg', {viewBox: `0 0 ${W} ${H}`, class: 'plot', role: 'img', 'data-dim': dim,
      'aria-label': `${dim} over the sequence`});
    svg.append(s('text', {x: 6, y: 14, class: 'plot-title', text: `${dim}  (mean ± ${k}σ)`}));
    for (const v of [lo + pad, (lo + hi) / 2, hi - pad]) {
      svg.append(s('line', {x1: LEFT, x2: W - RIGHT, y1: Y(v), y2: Y(v), class: 'grid'}));
      svg.append(s('text', {x: LEFT - 4, y: Y(v) + 4, class: 'tick', 'text-anchor': 'end', text: fmt(v, 2)}));
    }
    sequence.steps.forEach((st, i) => {
      const t = st.trajectory;
      svg.append(s('line', {x1: X(i), x2: X(i), y1: TOP - 4, y2: H - BOTTOM, class: 'step-sep'}));
      svg.append(s('text', {x: X(i + 0.5), y: H - 6, class: 'tick', 'text-anchor': 'middle',
        text: (st.terminal || st.primitive || '').slice(0, Math.max(4, Math.floor(60 / n)))}));
      if (!t || !t.mean[dim]) return;
      const colour = stepColour(i);
      const mean = t.mean[dim], sd = (t.std && t.std[dim]) || mean.map(() => 0);
      const upper = t.phase.map((z, j) => `${X(i + z)},${Y(mean[j] + k * sd[j])}`);
      const lower = t.phase.map((z, j) => `${X(i + z)},${Y(mean[j] - k * sd[j])}`).reverse();
      svg.append(s('polygon', {points: upper.concat(lower).join(' '), class: 'band', style: `fill:${colour}`}));
      svg.append(s('polyline', {points: t.phase.map((z, j) => `${X(i + z)},${Y(mean[j])}`).join(' '),
        class: 'mean', style: `stroke:${colour}`}));
      for (const c of st.consumed || []) {
        if (!c.point || !(dim in c.point)) continue;
        svg.append(s('circle', {cx: X(i + (c.phase ?? 1)), cy: Y(c.point[dim]), r: 4, class: 'consumed'},
          s('title', {text: `${c.keyword || 'via-point'} ${c.label ?? ''}: ${dim} = ${fmt(c.point[dim])}`})));
      }
    });
    svg.append(s('line', {x1: X(n), x2: X(n), y1: TOP - 4, y2: H - BOTTOM, class: 'step-sep'}));
    container.append(svg);
  }
}
