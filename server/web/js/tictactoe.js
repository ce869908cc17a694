// Play tic-tac-toe against mpseq (the paper's experiment): the person clicks a field; mpseq picks
// a remaining stone at random, the field by stochastic backward induction, and answers with the
// parse tree and the motion of its primitive sequence.
import {DRAWN_PARTS, getJSON, listAll, postJSON, problemText} from './api.js';
import {clear, h} from './dom.js';
import {renderGrammar} from './grammar_view.js';
import {renderResult} from './result_view.js';
import {renderTopView} from './topview.js';

const $ = (id) => document.getElementById(id);
const LINES = [[0, 1, 2], [3, 4, 5], [6, 7, 8], [0, 3, 6], [1, 4, 7], [2, 5, 8], [0, 4, 8], [2, 4, 6]];

const game = {board: '.........', stones: [], layout: null, busy: false, over: false, moves: 0};

function outcome(board) {
  for (const [a, b, c] of LINES)
    if (board[a] !== '.' && board[a] === board[b] && board[b] === board[c]) return board[a] === 'X' ? 'person_won' : 'robot_won';
  return board.includes('.') ? 'ongoing' : 'draw';
}

const ENDINGS = {person_won: 'You won!', robot_won: 'mpseq won.', draw: 'A draw.'};

function setStatus(text) {
  $('game-status').textContent = text;
}

function drawBoard() {
  const el = clear($('board'));
  for (let i = 0; i < 9; ++i) {
    const mark = game.board[i];
    el.append(h('button', {type: 'button', class: `cell cell-${mark === '.' ? 'empty' : mark}`, 'data-field': i,
      'aria-label': `field ${i}${mark === '.' ? '' : ' ' + mark}`, disabled: mark !== '.' || game.over || game.busy,
      onclick: () => play(i)}, [h('span', {class: 'mark', text: mark === '.' ? '' : mark}),
      h('span', {class: 'field-label', text: String(i)})]));
  }
}

function finish(result) {
  game.over = true;
  setStatus(`${ENDINGS[result]} New game?`);
  document.body.dataset.outcome = result;
  drawBoard();
}

async function play(field) {
  if (game.busy || game.over || game.board[field] !== '.') return;
  game.board = game.board.slice(0, field) + 'X' + game.board.slice(field + 1);
  game.moves += 1;
  $('history').append(h('li', {text: `You: field ${field}`}));
  const after = outcome(game.board);
  if (after !== 'ongoing') {
    finish(after);
    return;
  }
  game.busy = true;
  drawBoard();
  setStatus('mpseq is thinking…');
  const seed = Number($('game-seed').value || 0) * 100 + game.moves;
  const r = await postJSON('/v1/tictactoe/move', {board: game.board, seed, stones: game.stones,
    include: DRAWN_PARTS});
  game.busy = false;
  if (r.status !== 200 || !r.body) {
    setStatus(`mpseq could not move: ${problemText(r.body)}`);
    drawBoard();
    return;
  }
  const move = r.body;
  const used = game.layout ? game.layout.stones.map((s) => s.label).filter((l) => !move.stones.includes(l)) : [];
  game.board = move.board;
  game.stones = move.stones;
  $('history').append(h('li', {text: `mpseq: stone ${move.stone} to field ${move.field}`}));
  $('robot-move').className = 'robot-move';
  $('robot-move').textContent = `mpseq picks stone ${move.stone} and places it on field ${move.field}.`;
  renderResult($('result'), move.sequence, {layout: game.layout, board: game.board,
    highlight: {field: move.field, stone: move.stone, used}});
  document.body.dataset.robotMoves = String(Number(document.body.dataset.robotMoves || 0) + 1);
  const result = move.outcome || outcome(game.board);
  if (result !== 'ongoing') finish(result);
  else {
    setStatus('Your move.');
    drawBoard();
  }
}

function newGame() {
  game.board = '.........';
  game.stones = game.layout ? game.layout.stones.map((s) => s.label) : [];
  game.over = false;
  game.busy = false;
  game.moves = 0;
  delete document.body.dataset.outcome;
  document.body.dataset.robotMoves = '0';
  clear($('history'));
  clear($('result'));
  $('robot-move').className = 'robot-move muted';
  $('robot-move').textContent = 'Your move: click a field.';
  if (game.layout) renderTopView($('result'), {layout: game.layout, board: game.board});
  setStatus('Your move.');
  drawBoard();
}

async function main() {
  $('new-game').addEventListener('click', newGame);
  const lay = await getJSON('/v1/tictactoe/layout');
  if (lay.status === 200) game.layout = lay.body;
  newGame();
  const grammars = await listAll('/v1/grammars');
  const named = grammars.items.find((g) => g.name === 'tictactoe');
  if (named) {
    const g = await getJSON(`/v1/grammars/${encodeURIComponent(named.id)}`);
    if (g.status === 200) renderGrammar($('grammar-view'), g.body);
  }
  document.body.dataset.ready = 'true';
}

main();
