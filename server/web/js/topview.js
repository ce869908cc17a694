// A top-down x–y view: the tic-tac-toe layout (fields, the robot's stone pile, home), the path of
// each step's mean, and the points it consumed.
import {clear, fmt, h, s, stepColour} from './dom.js';

const W = 420, H = 420, M = 24;

export function renderTopView(container, {layout, sequence, board, highlight} = {}) {
  clear(container);
  const pts = [];
  if (layout) {
    for (const f of layout.fields) pts.push(f.point);
    for (const st of layout.stones) pts.push(st.point);
    if (layout.home) pts.push(layout.home);
  }
  const steps = (sequence && sequence.steps) || [];
  for (const st of steps) {
    const t = st.trajectory;
    if (t && t.mean && t.mean.x && t.mean.y) t.mean.x.forEach((x, i) => pts.push({x, y: t.mean.y[i]}));
    for (const c of st.consumed || []) if (c.point) pts.push(c.point);
  }
  const xy = pts.filter((p) => p && Number.isFinite(p.x) && Number.isFinite(p.y));
  if (!xy.length) {
    container.append(h('p', {class: 'muted', text: 'Nothing to draw in x–y.'}));
    return;
  }
  let x0 = Math.min(...xy.map((p) => p.x)) - 0.06, x1 = Math.max(...xy.map((p) => p.x)) + 0.06;
  let y0 = Math.min(...xy.map((p) => p.y)) - 0.06, y1 = Math.max(...xy.map((p) => p.y)) + 0.06;
  const span = Math.max(x1 - x0, y1 - y0);
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  x0 = cx - span / 2;
  y1 = cy + span / 2;
  const scale = (W - 2 * M) / span;
  const X = (x) => M + (x - x0) * scale;
  const Y = (y) => M + (y1 - y) * scale;
  const svg = s('svg', {viewBox: `0 0 ${W} ${H}`, class: 'topview', role: 'img', 'aria-label': 'top-down x–y view'});
  svg.append(s('text', {x: 6, y: 14, class: 'plot-title', text: 'top view: x →, y ↑'}));
  if (layout) {
    const half = 0.045 * scale;
    layout.fields.forEach((f, i) => {
      const mark = board ? board[i] : '.';
      const chosen = highlight && String(highlight.field) === f.label;
      svg.append(s('rect', {x: X(f.point.x) - half, y: Y(f.point.y) - half, width: 2 * half, height: 2 * half,
        class: 'field' + (chosen ? ' chosen' : ''), 'data-field': f.label}));
      svg.append(s('text', {x: X(f.point.x) - half + 3, y: Y(f.point.y) - half + 11, class: 'label', text: f.label}));
      if (mark === 'X' || mark === 'O')
        svg.append(s('text', {x: X(f.point.x), y: Y(f.point.y) + 8, class: `mark mark-${mark}`, 'text-anchor': 'middle',
          text: mark}));
    });
    for (const st of layout.stones) {
      const chosen = highlight && highlight.stone === st.label;
      const used = highlight && highlight.used && highlight.used.includes(st.label);
      svg.append(s('circle', {cx: X(st.point.x), cy: Y(st.point.y), r: 0.018 * scale,
        class: `stone ${st.part || ''}` + (chosen ? ' chosen' : '') + (used ? ' used' : ''), 'data-stone': st.label}));
      svg.append(s('text', {x: X(st.point.x) + 0.026 * scale, y: Y(st.point.y) + 4, class: 'label',
        text: `stone ${st.label}${st.part ? ' (' + st.part + ')' : ''}`}));
    }
    if (layout.home) {
      const hx = X(layout.home.x), hy = Y(layout.home.y);
      svg.append(s('path', {d: `M${hx},${hy - 8} L${hx + 8},${hy + 6} L${hx - 8},${hy + 6} Z`, class: 'home'}));
      svg.append(s('text', {x: hx + 11, y: hy + 5, class: 'label', text: 'home'}));
    }
  }
  steps.forEach((st, i) => {
    const t = st.trajectory;
    if (!t || !t.mean || !t.mean.x || !t.mean.y) return;
    svg.append(s('polyline', {points: t.mean.x.map((x, j) => `${X(x)},${Y(t.mean.y[j])}`).join(' '), class: 'path',
      style: `stroke:${stepColour(i)}`}, s('title', {text: st.terminal || st.primitive})));
    for (const c of st.consumed || []) {
      if (!c.point || !Number.isFinite(c.point.x) || !Number.isFinite(c.point.y)) continue;
      svg.append(s('circle', {cx: X(c.point.x), cy: Y(c.point.y), r: 7, class: 'consumed-ring',
        style: `stroke:${stepColour(i)}`}, s('title', {text: `${c.keyword || 'via-point'} ${c.label ?? ''} ` +
        `(${fmt(c.point.x)}, ${fmt(c.point.y)})`})));
    }
  });
  container.append(svg);
  if (steps.length) {
    container.append(h('ul', {class: 'legend'}, steps.map((st, i) => h('li', {}, [
      h('span', {class: 'swatch', style: `background:${stepColour(i)}`}), st.terminal || st.primitive]))));
  }
}
