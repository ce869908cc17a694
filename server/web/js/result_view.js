// The answer of a sequence request: status, the parse tree (Fig. 3 style, every node's attributes
// on click or all at once), per-dimension plots and the top-down view; an unsolvable answer shows
// its explanation on the tree of the paths that failed.
import {clear, fmt, h} from './dom.js';
import {nodeDetails, renderTree, treeOfFailures, treeOfSequence} from './tree.js';
import {renderPlots} from './plots.js';
import {renderTopView} from './topview.js';

function allNodes(root) {
  const out = [];
  const walk = (n) => {
    out.push(n);
    n.children.forEach(walk);
  };
  if (root) walk(root);
  return out;
}

// A tree in its card: the drawing, the selected node's attributes and every node's attributes.
export function treeSection(root, caption) {
  const details = h('div', {class: 'node-details'},
    h('p', {class: 'muted', text: 'Select a node to see all of its attributes.'}));
  const holder = h('div', {class: 'tree-holder'});
  renderTree(holder, root, {
    caption,
    onSelect: (n) => {
      clear(details);
      details.append(nodeDetails(n));
    },
  });
  const everything = h('details', {class: 'all-attributes'}, [h('summary', {text: 'All attributes of every node'}),
    ...allNodes(root).map((n) => h('div', {class: 'node-block'}, [h('h4', {text: n.symbol}), nodeDetails(n)]))]);
  return h('section', {class: 'card tree-card'}, [h('h3', {text: caption}), holder, details, everything]);
}

export function renderResult(container, answer, {layout, board, highlight} = {}) {
  clear(container);
  if (!answer) return;
  const status = answer.status || 'error';
  const head = h('div', {class: `status status-${status}`}, [
    h('strong', {text: status}),
    answer.stats ? h('span', {class: 'muted', text: `  ${answer.stats.evaluations ?? '?'} evaluations, ` +
      `${answer.stats.backtracks ?? 0} backtracks` +
      (Number.isFinite(answer.stats.elapsed_ms) ? `, ${fmt(answer.stats.elapsed_ms, 2)} ms` : '')}) : null,
    Number.isFinite(answer.seed) ? h('span', {class: 'muted', text: `  seed ${answer.seed}`}) : null,
  ]);
  container.append(head);
  if (status !== 'solved' || !(answer.sequences || []).length) {
    container.append(h('div', {class: 'explanation', role: 'status'}, [
      h('strong', {text: status === 'budget_exhausted' ? 'Stopped by a bound: ' : 'Not solvable: '}),
      answer.reason || answer.detail || 'no reason given']));
    const failed = treeOfFailures(answer);
    if (failed) container.append(treeSection(failed, 'Where the derivations failed'));
    const list = (answer.failures || []).filter((f) => f.message);
    if (list.length)
      container.append(h('ol', {class: 'failures'}, list.map((f) => h('li', {text: f.message}))));
    return;
  }
  const sequences = answer.sequences;
  const body = h('div', {class: 'sequence-body'});
  const show = (i) => {
    clear(body);
    const seq = sequences[i];
    body.append(h('p', {class: 'terminals'}, [h('span', {class: 'muted', text: 'sequence: '}),
      h('code', {text: (seq.terminals || []).join(' ')}),
      h('span', {class: 'muted', text: `  probability ${fmt(seq.probability ?? 0, 4)}`})]));
    body.append(treeSection(treeOfSequence(seq), 'Parse tree'));
    const plots = h('div', {class: 'plots'});
    const top = h('div', {class: 'topview-holder'});
    body.append(h('div', {class: 'motion'}, [
      h('section', {class: 'card'}, [h('h3', {text: 'Each step over phase'}), plots]),
      h('section', {class: 'card'}, [h('h3', {text: 'Path over the layout'}), top])]));
    renderPlots(plots, seq);
    renderTopView(top, {layout, sequence: seq, board, highlight});
  };
  if (sequences.length > 1) {
    const tabs = h('div', {class: 'tabs', role: 'tablist'});
    sequences.forEach((seq, i) => tabs.append(h('button', {type: 'button', role: 'tab', class: i ? '' : 'active',
      text: `#${i + 1} (${fmt(seq.probability ?? 0, 3)})`, onclick: (e) => {
        tabs.querySelectorAll('button').forEach((b) => b.classList.remove('active'));
        e.currentTarget.classList.add('active');
        show(i);
      }})));
    container.append(tabs);
  }
  container.append(body);
  show(0);
}
