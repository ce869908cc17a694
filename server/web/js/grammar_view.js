// A grammar as the paper writes it (eq. 4): one line per nonterminal, alternatives separated by
// '|', each with its probability; nonterminals in capitals-style bold, terminals with keywords noted.
import {clear, h} from './dom.js';

export function probabilityText(p) {
  const text = Number(p).toFixed(2);
  return Number(text) === Number(p) ? text : String(Number(p));
}

export function renderGrammar(container, grammar) {
  clear(container);
  if (!grammar || !Array.isArray(grammar.rules)) {
    container.append(h('p', {class: 'muted', text: 'No grammar selected.'}));
    return;
  }
  const nonterminals = new Set(grammar.rules.map((r) => r.lhs));
  const order = [];
  const byLhs = new Map();
  for (const r of grammar.rules) {
    if (!byLhs.has(r.lhs)) {
      byLhs.set(r.lhs, []);
      order.push(r.lhs);
    }
    byLhs.get(r.lhs).push(r);
  }
  const symbol = (name) => h('span', {class: nonterminals.has(name) ? 'nt' : 't', text: name});
  const lines = order.map((lhs) => {
    const parts = [symbol(lhs), h('span', {class: 'arrow', text: ' → '})];
    byLhs.get(lhs).forEach((r, i) => {
      if (i) parts.push(h('span', {class: 'bar', text: ' | '}));
      r.rhs.forEach((x, j) => {
        if (j) parts.push(' ');
        parts.push(symbol(x));
      });
      parts.push(h('span', {class: 'prob', text: ` (${probabilityText(r.p ?? 1)})`}));
    });
    return h('div', {class: 'rule', 'data-lhs': lhs}, parts);
  });
  const start = (grammar.start || []).join(', ');
  const terminals = Object.entries(grammar.terminals || {}).filter(([, t]) => (t.keywords || []).length ||
    (t.primitive && t.primitive !== undefined));
  container.append(h('div', {class: 'grammar'}, [
    h('div', {class: 'grammar-head'}, [h('strong', {text: grammar.name || '(unnamed)'}),
      start ? h('span', {class: 'muted', text: `  start: ${start}`}) : null]),
    ...lines,
    terminals.length ? h('div', {class: 'keywords'}, terminals.map(([name, t]) => h('div', {}, [
      symbol(name), (t.primitive && t.primitive !== name) ? ` runs ${t.primitive}` : '',
      (t.keywords || []).length ? h('span', {class: 'muted', text: `  keywords = [${t.keywords.join(', ')}]`}) : '']))) : null,
  ]));
}
