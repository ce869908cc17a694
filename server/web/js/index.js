// The sequencer page: the store's grammars and libraries, a grammar as the paper writes it, a
// request form and its result.
import {DRAWN_PARTS, getJSON, listAll, postJSON, problemText} from './api.js';
import {clear, h} from './dom.js';
import {renderGrammar} from './grammar_view.js';
import {renderResult} from './result_view.js';

const $ = (id) => document.getElementById(id);
let layout = null;

function resourceList(ul, items, select, onPick) {
  clear(ul);
  clear(select);
  if (!items.length) ul.append(h('li', {class: 'muted', text: 'none stored'}));
  for (const item of items) {
    const label = item.name || item.id.slice(0, 12);
    select.append(h('option', {value: item.id, text: label}));
    ul.append(h('li', {}, h('button', {type: 'button', class: 'link', 'data-id': item.id, text: label,
      title: item.id, onclick: () => {
        select.value = item.id;
        onPick(item.id);
      }})));
  }
}

async function showGrammar(id) {
  if (!id) return;
  const r = await getJSON(`/v1/grammars/${encodeURIComponent(id)}`);
  if (r.status === 200) renderGrammar($('grammar-view'), r.body);
  else $('grammar-view').textContent = problemText(r.body);
}

function target(point, label) {
  return {point: {x: point.x, y: point.y, z: point.z}, label};
}

function fillScene() {
  if (!layout) return;
  const stone = layout.stones.find((s) => s.label === $('f-stone').value) || layout.stones[0];
  const field = layout.fields.find((f) => f.label === $('f-field').value) || layout.fields[0];
  $('f-targets').value = JSON.stringify({stone: [target(stone.point, stone.label)],
    field: [target(field.point, field.label)]}, null, 1);
  $('f-transition').value = JSON.stringify(layout.home);
  $('f-viapoints').value = '[]';
}

function fillUnsolvable() {
  if (!layout) return;
  // A stone placed off the table, out of reach of both pick primitives.
  const field = layout.fields[4];
  $('f-targets').value = JSON.stringify({stone: [{point: {x: 0.9, y: 0.9, z: 0.02}, label: 'far away'}],
    field: [target(field.point, field.label)]}, null, 1);
  $('f-transition').value = JSON.stringify(layout.home);
}

function parseField(id, name) {
  try {
    return {value: JSON.parse($(id).value || 'null')};
  } catch (e) {
    return {error: `${name} is not JSON: ${e.message}`};
  }
}

async function wait(url) {
  for (let i = 0; i < 200; ++i) {
    const r = await getJSON(url);
    if (r.status !== 200 || !r.body || (r.body.status !== 'running' && r.body.status !== 'queued')) return r;
    await new Promise((ok) => setTimeout(ok, 100));
  }
  return {status: 0, body: {title: 'Timed out', detail: 'the evaluation did not finish'}};
}

async function run(event) {
  event.preventDefault();
  const message = $('form-message');
  const fields = [['f-transition', 'transition'], ['f-targets', 'targets'], ['f-viapoints', 'via-points']]
    .map(([id, name]) => parseField(id, name));
  const bad = fields.find((f) => f.error);
  if (bad) {
    message.textContent = bad.error;
    return;
  }
  const body = {grammar: $('f-grammar').value, library: $('f-library').value, mode: $('f-mode').value,
    seed: Number($('f-seed').value || 0), n: Number($('f-n').value || 1), k: Number($('f-k').value || 1),
    include: DRAWN_PARTS};
  if (fields[0].value) body.transition = fields[0].value;
  if (fields[1].value) body.targets = fields[1].value;
  if (fields[2].value) body.viapoints = fields[2].value;
  message.textContent = 'evaluating…';
  $('run').disabled = true;
  let r = await postJSON('/v1/sequences', body);
  if (r.status === 202 && r.headers && r.headers.get('Location')) r = await wait(r.headers.get('Location'));
  $('run').disabled = false;
  if (r.status >= 200 && r.status < 300 && r.body && r.body.status) {
    message.textContent = '';
    renderResult($('result'), r.body, {layout});
  } else {
    message.textContent = problemText(r.body);
    clear($('result')).append(h('p', {class: 'problem', text: problemText(r.body)}));
  }
}

async function main() {
  $('request-form').addEventListener('submit', run);
  $('fill-scene').addEventListener('click', fillScene);
  $('fill-unsolvable').addEventListener('click', fillUnsolvable);
  $('f-grammar').addEventListener('change', () => showGrammar($('f-grammar').value));
  const [grammars, libraries, lay] = await Promise.all([listAll('/v1/grammars'), listAll('/v1/libraries'),
    getJSON('/v1/tictactoe/layout')]);
  if (lay.status === 200) {
    layout = lay.body;
    for (const st of layout.stones)
      $('f-stone').append(h('option', {value: st.label, text: `${st.label} (${st.part || ''})`}));
    for (const f of layout.fields) $('f-field').append(h('option', {value: f.label, text: f.label}));
    $('f-stone').value = layout.stones[layout.stones.length - 1].label;
    $('f-field').value = '2';
    fillScene();
  }
  resourceList($('grammars'), grammars.items, $('f-grammar'), showGrammar);
  resourceList($('libraries'), libraries.items, $('f-library'), () => {});
  const preferred = (items) => (items.find((i) => i.name === 'tictactoe') || items[0] || {}).id;
  // "/?grammar=ID" (the "Learn a grammar" page's "Sequence with it") selects that grammar.
  const wanted = new URLSearchParams(window.location.search).get('grammar');
  const asked = wanted && grammars.items.find((i) => i.id === wanted || i.name === wanted);
  if (grammars.items.length) {
    $('f-grammar').value = asked ? asked.id : preferred(grammars.items);
    showGrammar($('f-grammar').value);
  }
  if (libraries.items.length) $('f-library').value = preferred(libraries.items);
  document.body.dataset.ready = 'true';
}

main();
