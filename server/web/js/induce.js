// The "Learn a grammar" page: demonstrations in the text form (typed, pasted or loaded from a file) go
// to POST /v1/grammars/induce as an asynchronous job (always stored, so its demonstrations can be
// parsed and the grammar sequenced with); the job is polled for its progress until it finishes, fails
// or is cancelled (DELETE).
import {deleteJSON, getJSON, listAll, postJSON} from './api.js';
import {clear, fmt, h} from './dom.js';
import {locate, localProblem, readDemonstrations} from './demonstrations.js';
import {TICTACTOE_DEMONSTRATIONS} from './example_demonstrations.js';
import {renderInduction} from './induce_view.js';
import {renderProblem} from './problem_view.js';

const $ = (id) => document.getElementById(id);
const POLL_MS = 300;
const MAX_FILE_BYTES = 16 << 20;
const RUNNING = new Set(['queued', 'running', 'cancelling']);

let job = null;  // {location, text, read, cancelling} of the job being polled

function setState(state) {
  document.body.dataset.induction = state;
  const busy = RUNNING.has(state) || state === 'submitting';
  $('learn').disabled = busy;
  $('cancel').disabled = !busy || state === 'cancelling' || state === 'submitting';
}

// The job's progress under the form and, while there is no result yet, in the result's place.
function showProgress(answer) {
  const progress = answer.progress || {};
  const figures = [`${progress.proposals ?? 0} proposals`];
  if (Number.isFinite(progress.best_score)) figures.push(`best score ${fmt(progress.best_score, 2)}`);
  const line = () => [h('progress', {'aria-label': 'learning'}), h('strong', {text: answer.status}),
    h('span', {class: 'muted', 'data-proposals': progress.proposals ?? 0, text: ` · ${figures.join(' · ')}`})];
  clear($('induce-progress')).append(...line());
  clear($('induction')).append(h('p', {class: 'progress'}, line()));
}

// Selects a problem's place in the textarea (when the text is still the one that was sent).
function showPlace(where, text) {
  const area = $('demos');
  area.focus();
  if (area.value !== text || !Number.isInteger(where.start)) return;
  area.setSelectionRange(where.start, where.end);
  const line = area.value.slice(0, where.start).split('\n').length - 1;
  const lineHeight = parseFloat(getComputedStyle(area).lineHeight) || 18;
  area.scrollTop = Math.max(0, line * lineHeight - area.clientHeight / 3);
}

function rejected(body, read, text) {
  clear($('induce-progress'));
  renderProblem($('induce-problem'), body, problemOptions(read, text));
  clear($('induction')).append(h('p', {class: 'muted', text: 'Nothing was learned: see the problems under the demonstrations.'}));
  setState('rejected');
}

function problemOptions(read, text) {
  return {locate: (pointer) => locate(pointer, read), onPlace: (where) => showPlace(where, text)};
}

function requestBody(read) {
  const body = {sequences: read.sequences, store: true, wait: false};
  if (Object.keys(read.terminals).length) body.terminals = read.terminals;
  if ($('i-library').value) body.library = $('i-library').value;
  const seed = $('i-seed').value.trim();
  if (seed !== '') body.seed = Number(seed);
  const name = $('i-name').value.trim();
  if (name) body.name = name;
  return body;
}

async function learn(event) {
  event.preventDefault();
  if (job) return;
  const text = $('demos').value;
  const read = readDemonstrations(text);
  clear($('induce-problem'));
  clear($('induce-progress'));
  if (read.problems.length) {
    rejected(localProblem(read), read, text);
    return;
  }
  setState('submitting');
  $('induce-progress').textContent = 'sending…';
  const r = await postJSON('/v1/grammars/induce', requestBody(read));
  if (!r.body || (r.status !== 202 && !(r.status >= 200 && r.status < 300 && r.body.status))) {
    rejected(r.body, read, text);
    return;
  }
  const location = (r.headers && r.headers.get('Location')) || `/v1/grammars/induce/${encodeURIComponent(r.body.id)}`;
  job = {location, text, read};
  await poll(r.body);
}

async function poll(first) {
  let answer = first;
  for (;;) {
    if (!RUNNING.has(answer.status)) break;
    setState(job.cancelling ? 'cancelling' : answer.status);
    showProgress(answer);
    await new Promise((ok) => setTimeout(ok, POLL_MS));
    // A job that ended as Cancel reached it is forgotten by the DELETE (204), its grammar stored.
    const r = job.forgotten ? {status: 404} : await getJSON(job.location);
    if (r.status === 404 && job.cancelling) {
      answer = {status: 'cancelled', late: true};
      break;
    }
    if (r.status !== 200 || !r.body || !r.body.status) {
      clear($('induce-progress'));
      renderProblem($('induce-problem'), r.body);
      job = null;
      setState('lost');
      return;
    }
    answer = r.body;
  }
  const {read, text} = job;
  job = null;
  const report = answer.report || {};
  $('induce-progress').textContent = answer.status === 'finished'
    ? `finished · ${report.proposals ?? '?'} proposals · score ${fmt(report.score, 2)}` : answer.status;
  renderInduction($('induction'), answer, {read, ...problemOptions(read, text)});
  setState(answer.status);
}

async function cancel() {
  if (!job) return;
  const cancelled = job;
  cancelled.cancelling = true;
  setState('cancelling');
  // The poll sees the job end (cancelled, or finished first and then shown as usual).
  const r = await deleteJSON(cancelled.location);
  if (r.status === 204) cancelled.forgotten = true;
}

async function loadFile() {
  const input = $('demo-file');
  const file = input.files && input.files[0];
  if (!file) return;
  if (file.size > MAX_FILE_BYTES) {
    $('file-message').textContent = `${file.name} is larger than 16 MiB`;
  } else {
    const text = await file.text();
    $('demos').value = text;
    const lines = text.split('\n').filter((l) => l.trim()).length;
    $('file-message').textContent = `loaded ${file.name} (${lines} lines)`;
  }
  input.value = '';  // choosing the same file again loads it again
}

async function main() {
  $('demos').value = TICTACTOE_DEMONSTRATIONS;
  $('induce-form').addEventListener('submit', learn);
  $('cancel').addEventListener('click', cancel);
  $('demo-file').addEventListener('change', loadFile);
  $('use-example').addEventListener('click', () => {
    $('demos').value = TICTACTOE_DEMONSTRATIONS;
    $('file-message').textContent = 'the tic-tac-toe demonstrations (examples/tictactoe/moves.sequences)';
  });
  const libraries = await listAll('/v1/libraries');
  for (const item of libraries.items)
    $('i-library').append(h('option', {value: item.id, text: item.name || item.id.slice(0, 12), title: item.id}));
  const preferred = libraries.items.find((i) => i.name === 'tictactoe');
  if (preferred) $('i-library').value = preferred.id;
  setState('idle');
  document.body.dataset.ready = 'true';
}

main();
