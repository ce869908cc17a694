// The parse tree drawn as in the paper's Fig. 3: nonterminals, and terminals with only their
// keyword attributes and labels ("pick_far  stone 4"). Every node can be selected to show all of
// its attributes. An unsolvable request is drawn as the tree of the paths that failed, each failing
// symbol marked with why.
import {clear, fmt, h, s, stepColour} from './dom.js';

const MIN_SLOT = 128;  // horizontal room per leaf, widened for long labels
const LEVEL = 78;    // vertical distance between depths
const NODE_H = 40;

// The tree of a solved sequence with terminals tied to their steps (pre-order = sequence order).
export function treeOfSequence(sequence) {
  const steps = sequence.steps || [];
  let terminal = 0;
  const visit = (node, depth) => {
    const isTerminal = node.kind === 'terminal' || !node.children || node.children.length === 0;
    const out = {source: node, symbol: node.symbol, terminal: isTerminal, depth, children: [], p: node.p};
    if (isTerminal) {
      const index = Number.isInteger(node.step) ? node.step : terminal;
      terminal += 1;
      out.stepIndex = index;
      out.step = steps[index];
      const consumed = node.consumed || (out.step && out.step.consumed) || [];
      out.attributes = consumed.map((c) => (c.keyword ? `${c.keyword} ${c.label ?? c.index ?? ''}`.trim()
                                                      : `via ${c.label || c.index || ''}`.trim()));
    } else {
      out.children = node.children.map((c) => visit(c, depth + 1));
    }
    return out;
  };
  return sequence.tree ? visit(sequence.tree, 0) : null;
}

// "stone 4 · 3.1 σ": the keyword and label tested, and the miss where it was the closest one.
function failureAttributes(f, symbol) {
  const closest = (f.primitive || f.terminal) === symbol;
  const what = [f.keyword ? `${f.keyword} ${f.label ?? f.index ?? ''}`.trim() : null,
    closest && Number.isFinite(f.distance) && f.distance > 0 ? `${fmt(f.distance, 1)} σ` : null].filter(Boolean);
  return what.length ? [what.join(' · ')] : [];
}

// The failing paths of an unsolvable answer merged into one tree; failing symbols carry messages.
export function treeOfFailures(answer) {
  const failures = (answer.failures || []).filter((f) => Array.isArray(f.symbol_path) && f.symbol_path.length);
  if (!failures.length) return null;
  const root = {symbol: failures[0].symbol_path[0], depth: 0, children: [], terminal: false, failures: []};
  for (const f of failures) {
    let node = root;
    if (node.symbol !== f.symbol_path[0]) continue;
    for (const symbol of f.symbol_path.slice(1)) {
      let next = node.children.find((c) => c.symbol === symbol);
      if (!next) {
        next = {symbol, depth: node.depth + 1, children: [], terminal: false, failures: []};
        node.children.push(next);
      }
      node = next;
    }
    // The same check failed for several primitives (pick_near and pick_far): one failing node each.
    const others = [f.terminal, ...(f.primitives || [])].filter((p) => p && p !== node.symbol);
    const parent = f.symbol_path.length > 1 ? findPath(root, f.symbol_path.slice(0, -1)) : null;
    if (parent) {
      for (const p of new Set(others)) {
        if (parent.children.some((c) => c.symbol === p)) continue;
        parent.children.push({symbol: p, depth: parent.depth + 1, children: [], terminal: true, failures: [f], failed: true,
          source: f, attributes: failureAttributes(f, p)});
      }
    }
    node.failures.push(f);
    node.failed = true;
    node.source = f;
    if (f.terminal && f.terminal === node.symbol) node.terminal = true;
    node.attributes = failureAttributes(f, node.symbol);
  }
  const mark = (n) => {
    n.terminal = n.terminal || n.children.length === 0;
    n.children.forEach(mark);
  };
  mark(root);
  return root;
}

function findPath(root, path) {
  let node = root;
  if (node.symbol !== path[0]) return null;
  for (const symbol of path.slice(1)) {
    node = node.children.find((c) => c.symbol === symbol);
    if (!node) return null;
  }
  return node;
}

function labelsOf(n) {
  const lines = [n.symbol];
  if (n.terminal && n.attributes && n.attributes.length) lines.push(n.attributes.join(', '));
  if (!n.terminal && typeof n.p === 'number' && n.p < 1) lines.push(`p ${fmt(n.p, 2)}`);
  return lines;
}

let SLOT = MIN_SLOT;

function layout(root) {
  let widest = 0;
  const measure = (n) => {
    widest = Math.max(widest, ...labelsOf(n).map((l, i) => textWidth(l, i ? 12 : 14) + 26));
    n.children.forEach(measure);
  };
  measure(root);
  SLOT = Math.max(MIN_SLOT, Math.min(260, widest));
  let next = 0;
  let depth = 0;
  const place = (n) => {
    depth = Math.max(depth, n.depth);
    if (!n.children.length) {
      n.x = next * SLOT + SLOT / 2;
      next += 1;
    } else {
      n.children.forEach(place);
      n.x = (n.children[0].x + n.children[n.children.length - 1].x) / 2;
    }
    n.y = n.depth * LEVEL + NODE_H / 2 + 6;
  };
  place(root);
  return {width: Math.max(next, 1) * SLOT, height: (depth + 1) * LEVEL};
}

function textWidth(text, size) {
  return text.length * size * 0.6;
}

// Draws `root` into `container`; `onSelect(node)` is called when a node is clicked.
export function renderTree(container, root, {onSelect, caption} = {}) {
  clear(container);
  if (!root) {
    container.append(h('p', {class: 'muted', text: 'No parse tree.'}));
    return;
  }
  const size = layout(root);
  // Scales down to the container, but not below 60 % (then it scrolls sideways in its own box).
  const svg = s('svg', {viewBox: `0 0 ${size.width} ${size.height}`, class: 'tree', role: 'img',
    'aria-label': caption || 'parse tree',
    style: `width:100%;max-width:${size.width}px;min-width:${Math.round(size.width * 0.6)}px`});
  const edges = s('g', {class: 'edges'});
  const nodes = s('g', {class: 'nodes'});
  svg.append(edges, nodes);
  let selected = null;
  const draw = (n) => {
    for (const c of n.children) {
      edges.append(s('path', {d: `M${n.x},${n.y + NODE_H / 2} C${n.x},${(n.y + c.y) / 2} ${c.x},${(n.y + c.y) / 2} ${c.x},${c.y - NODE_H / 2}`,
        class: c.failed ? 'edge failed' : 'edge'}));
      draw(c);
    }
    const lines = labelsOf(n);
    const width = Math.min(SLOT - 8, Math.max(64, ...lines.map((l, i) => textWidth(l, i ? 12 : 14) + 18)));
    const classes = ['node', n.terminal ? 'terminal' : 'nonterminal'];
    if (n.failed) classes.push('failed');
    const g = s('g', {class: classes.join(' '), transform: `translate(${n.x},${n.y})`, tabindex: 0,
      'data-symbol': n.symbol});
    const colour = n.terminal && Number.isInteger(n.stepIndex) ? stepColour(n.stepIndex) : null;
    g.append(s('rect', {x: -width / 2, y: -NODE_H / 2, width, height: NODE_H, rx: n.terminal ? 6 : 18,
      style: colour ? `stroke:${colour}` : null}));
    const first = lines.length > 1 ? -4 : 5;
    lines.forEach((line, i) => g.append(s('text', {y: first + i * 15, class: i ? 'attr' : 'symbol', text: line})));
    const choose = () => {
      if (selected) selected.classList.remove('selected');
      selected = g;
      g.classList.add('selected');
      if (onSelect) onSelect(n);
    };
    g.addEventListener('click', choose);
    g.addEventListener('keydown', (e) => {
      if (e.key === 'Enter' || e.key === ' ') {
        e.preventDefault();
        choose();
      }
    });
    nodes.append(g);
  };
  draw(root);
  container.append(h('div', {class: 'tree-scroll'}, svg));
}

// Every attribute of a node, for the details panel.
export function nodeDetails(n) {
  const rows = [];
  const add = (k, v) => rows.push(h('tr', {}, [h('th', {text: k}), h('td', {}, v)]));
  const source = n.source || {};
  add('symbol', n.symbol);
  add('kind', n.failed ? 'failed here' : n.terminal ? 'terminal' : 'nonterminal');
  for (const [key, value] of Object.entries(source)) {
    if (key === 'children' || key === 'symbol' || key === 'kind') continue;
    add(key, h('code', {text: typeof value === 'object' ? JSON.stringify(value) : String(value)}));
  }
  if (n.step) {
    const st = n.step;
    if (st.primitive && !('primitive' in source)) add('primitive', st.primitive);
    if (st.start) add('start', h('code', {text: JSON.stringify(st.start)}));
    if (st.end) add('end', h('code', {text: JSON.stringify(st.end)}));
    for (const c of st.consumed || [])
      add(c.keyword ? `consumed ${c.keyword}` : 'consumed via-point',
        h('code', {text: `label ${c.label ?? ''} at phase ${fmt(c.phase)}` +
          (Number.isFinite(c.distance) ? `, ${fmt(c.distance, 2)} σ` : '') + ` ${JSON.stringify(c.point)}`}));
  }
  for (const f of n.failures || []) if (f.message) add('why', h('span', {class: 'why', text: f.message}));
  return h('table', {class: 'details'}, rows);
}
