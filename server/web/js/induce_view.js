// The end of an induction job (GET /v1/grammars/induce/{id}): the search's report, the learned grammar
// (as the paper writes it and in the notation), the parse tree of each distinct demonstration under it
// (POST /v1/grammars/{id}/parse) and a way to sequence with it; a failed job shows its problem with
// the places it points at, a cancelled one says so.
import {postJSON, problemText} from './api.js';
import {clear, fmt, h} from './dom.js';
import {renderGrammar} from './grammar_view.js';
import {renderProblem} from './problem_view.js';
import {treeSection} from './result_view.js';
import {treeOfSequence} from './tree.js';

// [report key, label, decimals]
const FIGURES = [['demonstrations', 'demonstrations'], ['distinct', 'distinct'], ['rules', 'rules'],
  ['nonterminals', 'nonterminals'], ['score', 'score', 2], ['log_likelihood', 'log-likelihood', 2],
  ['description_length', 'description length', 2], ['proposals', 'proposals'], ['accepted', 'accepted'],
  ['stopped', 'stopped'], ['seconds', 'seconds', 3]];

function reportFigures(report) {
  const figures = FIGURES.filter(([key]) => key in report);
  if (report.connectibility && 'unconnectible' in report) figures.push(['unconnectible', 'refused: not connectible']);
  return h('dl', {class: 'report'}, figures.map(([key, label, digits]) => h('div', {class: 'figure', 'data-key': key}, [
    h('dd', {class: 'value', text: typeof report[key] === 'number' ? fmt(report[key], digits ?? 3) : String(report[key])}),
    h('dt', {class: 'label', text: label})])));
}

// The distinct demonstrations in the order they first appear, with how often and where.
function distinctDemonstrations(read) {
  const byText = new Map();
  (read ? read.sequences : []).forEach((terminals, i) => {
    const key = terminals.join(' ');
    if (!byText.has(key)) byText.set(key, {terminals, count: 0, line: read.origins[i].line});
    byText.get(key).count += 1;
  });
  return [...byText.values()];
}

function demonstrationTrees(grammarId, read) {
  const demos = distinctDemonstrations(read);
  const select = h('select', {id: 'demo-select', 'aria-label': 'demonstration'},
    demos.map((d, i) => h('option', {value: i, text: `${d.terminals.join(' ')}   ×${d.count} (line ${d.line})`})));
  const said = h('p', {class: 'terminals', role: 'status'});
  const holder = h('div', {id: 'demo-tree'});
  let asked = 0;
  const show = async () => {
    const ask = ++asked;
    const demo = demos[Number(select.value)];
    if (!demo) return;
    said.textContent = 'parsing…';
    const r = await postJSON(`/v1/grammars/${encodeURIComponent(grammarId)}/parse`, {sequence: demo.terminals});
    if (ask !== asked) return;  // a later choice is on its way
    clear(holder);
    if (r.status !== 200 || !r.body) {
      said.textContent = '';
      renderProblem(holder, r.body);
      return;
    }
    const tree = r.body.best && r.body.best.tree;
    said.textContent = tree ? `probability ${fmt(r.body.probability ?? 0, 4)} under the learned grammar`
      : 'the learned grammar does not derive it';
    if (tree) holder.append(treeSection(treeOfSequence({tree}), 'Parse tree of the demonstration'));
    holder.dataset.terminals = demo.terminals.join(' ');
  };
  select.addEventListener('change', show);
  show();
  return h('section', {class: 'demos'}, [h('h3', {text: 'A demonstration under the learned grammar'}),
    h('label', {class: 'wide'}, ['demonstration', select]), said, holder]);
}

function finished(container, answer, read) {
  const report = answer.report || {};
  const grammar = answer.grammar || {};
  container.append(h('div', {class: 'status status-solved'}, [h('strong', {text: 'finished'}),
    h('span', {class: 'muted', text: `  stopped: ${report.stopped ?? '?'}, ${report.proposals ?? '?'} proposals` +
      (Number.isFinite(report.seconds) ? ` in ${fmt(report.seconds, 3)} s` : '')})]));
  container.append(reportFigures(report));
  const id = grammar.id;
  container.append(h('div', {class: 'actions stored'}, [
    answer.stored && id
      ? h('a', {class: 'button primary', id: 'sequence-with-it', href: `/?grammar=${encodeURIComponent(id)}`,
        text: 'Sequence with it'})
      : null,
    h('span', {class: 'muted', text: answer.stored && id ? `stored as ${grammar.name || '(unnamed)'} · ${id.slice(0, 12)}…`
      : 'not stored'})]));
  const paper = h('div', {class: 'grammar-holder'});
  renderGrammar(paper, grammar);
  container.append(h('section', {}, [h('h3', {text: 'The learned grammar'}), paper,
    h('details', {class: 'notation-box', open: true}, [h('summary', {text: 'In the notation (mpseq induce writes this)'}),
      h('pre', {class: 'notation', id: 'grammar-text', text: answer.text || ''})])]));
  if (answer.stored && id) container.append(demonstrationTrees(id, read));
}

// `read`: the demonstrations the job was given (readDemonstrations); `locate`/`onPlace` tell a failed
// job's pointers as places in the text.
export function renderInduction(container, answer, {read, locate, onPlace} = {}) {
  clear(container);
  if (!answer) return;
  if (answer.status === 'finished') finished(container, answer, read);
  else if (answer.status === 'cancelled')
    container.append(h('div', {class: 'status'}, [h('strong', {text: 'cancelled'}),
      h('span', {class: 'muted', text: answer.late
        ? '  too late: the search had just finished and its report is gone, but its grammar was stored (see the Sequencer\'s store)'
        : '  the search was stopped before it finished; nothing was stored'})]));
  else if (answer.status === 'failed') {
    const box = h('div');
    renderProblem(box, answer.error || {title: 'The induction failed'}, {locate, onPlace});
    container.append(h('div', {class: 'status status-unsolvable'}, h('strong', {text: 'failed'})), box);
  } else {
    container.append(h('p', {class: 'problem', text: problemText(answer)}));
  }
}
