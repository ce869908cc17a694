// The web UI in real headless Chromium (Debian's chromium driven by playwright-core): starts the
// real `mpseq serve` with the tic-tac-toe example preloaded, loads "/", runs a request and sees its
// tree, runs an unsolvable one and sees the explanation, plays a whole game on "/tictactoe" by
// clicking and sees each robot move's tree and plot, learns a grammar on "/induce.html" from the
// tic-tac-toe demonstrations (its text, report and a demonstration's tree, sequencing with it, a bad
// terminal's problem at its place, progress and Cancel), checks phone-sized layouts, and fails on any
// console error the page did not expect. Screenshots go to tests/browser/artifacts/.
//
//   node ui_test.mjs [path/to/mpseq]        (default: ../../build/mpseq)
// Exit 0 when every check passed, 1 when one failed, 77 when Chromium or playwright-core is missing
// (run tests/browser/setup.sh).
import {spawn} from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const binary = path.resolve(process.argv[2] || path.join(root, 'build/mpseq'));
const artifacts = path.join(here, 'artifacts');
const CHROMIUM = '/usr/bin/chromium';

let chromium;
try {
  ({chromium} = await import('playwright-core'));
} catch {
  console.log('SKIP: playwright-core is not installed (run tests/browser/setup.sh)');
  process.exit(77);
}
if (!fs.existsSync(CHROMIUM)) {
  console.log(`SKIP: ${CHROMIUM} is missing (run tests/browser/setup.sh)`);
  process.exit(77);
}
if (!fs.existsSync(binary)) {
  console.error(`FAIL: no mpseq binary at ${binary}`);
  process.exit(1);
}
fs.mkdirSync(artifacts, {recursive: true});

const results = [];
const consoleErrors = [];
function check(name, ok, detail = '') {
  results.push({name, ok});
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}${detail ? ' — ' + detail : ''}`);
  return ok;
}

function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.unref();
    srv.on('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const {port} = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

async function waitReady(base, server, ms = 30000) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (server.exitCode !== null) throw new Error(`mpseq serve exited with ${server.exitCode}`);
    try {
      const r = await fetch(`${base}/readyz`);
      if (r.status === 200) return;
    } catch { /* not listening yet */ }
    await new Promise((ok) => setTimeout(ok, 200));
  }
  throw new Error('mpseq serve did not become ready');
}

const port = await freePort();
const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'mpseq-ui-data-'));
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'mpseq-ui-chromium-'));
const base = `http://127.0.0.1:${port}`;
const server = spawn(binary, ['serve', '--port', String(port), '--data-dir', dataDir, '--preload',
  path.join(root, 'examples/tictactoe')], {stdio: ['ignore', 'pipe', 'pipe']});
let serverLog = '';
server.stdout.on('data', (d) => { serverLog += d; });
server.stderr.on('data', (d) => { serverLog += d; });

let context;
let failed = false;
try {
  await waitReady(base, server);
  context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, viewport: {width: 1280, height: 800},
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  // page.expectedErrors: console errors a step provokes on purpose (the browser logs every 4xx answer).
  const watch = (page, name) => {
    page.expectedErrors = [];
    page.on('console', (m) => {
      if (m.type() === 'error' && !page.expectedErrors.some((re) => re.test(m.text())))
        consoleErrors.push(`${name}: ${m.text()}`);
    });
    page.on('pageerror', (e) => consoleErrors.push(`${name}: uncaught ${e.message}`));
    page.on('requestfailed', (r) => consoleErrors.push(`${name}: request failed ${r.url()}`));
    // What each sequence request asked for ("include"): the parts the page draws.
    page.included = [];
    page.on('request', (r) => {
      if (r.method() === 'POST' && /\/v1\/(sequences|tictactoe\/move)$/.test(new URL(r.url()).pathname))
        page.included.push(JSON.stringify(JSON.parse(r.postData() || '{}').include));
    });
    return page;
  };
  const drawn = JSON.stringify(['terminals', 'steps', 'trajectory', 'tree']);

  // --- "/": the store, the grammar, a request and its tree ---
  const page = watch(await context.newPage(), 'index');
  await page.goto(`${base}/`);
  await page.waitForSelector('body[data-ready="true"]', {timeout: 20000});
  const grammars = await page.locator('#grammars li').allTextContents();
  check('index lists the preloaded grammar', grammars.some((t) => t.includes('tictactoe')), grammars.join(', '));
  const libraries = await page.locator('#libraries li').allTextContents();
  check('index lists the preloaded library', libraries.some((t) => t.includes('tictactoe')), libraries.join(', '));
  const grammarText = await page.locator('#grammar-view').innerText();
  check('grammar shown as the paper writes it, with probabilities',
    /MOVE\s*→\s*pick_near TO \(0\.40\)\s*\|\s*pick_far TO \(0\.60\)/.test(grammarText), grammarText.split('\n')[1]);
  await page.selectOption('#f-stone', '4');
  await page.selectOption('#f-field', '2');
  await page.click('#fill-scene');
  await page.click('#run');
  await page.waitForSelector('#result svg.tree', {timeout: 20000});
  const treeText = await page.locator('#result svg.tree').textContent();
  check('the tree shows nonterminals', ['START', 'MOVE', 'TO'].every((t) => treeText.includes(t)), treeText);
  check('the tree shows pick_far with "stone 4"', treeText.includes('pick_far') && treeText.includes('stone 4'));
  check('the tree shows the place with "field 2"', treeText.includes('place_right') && treeText.includes('field 2'));
  const plots = await page.locator('#result svg.plot').count();
  check('one plot per dimension', plots === 4, `${plots} plots`);
  check('a top-down view', (await page.locator('#result svg.topview polyline.path').count()) === 5);
  await page.locator('#result svg.tree g.node[data-symbol="pick_far"]').click();
  const details = await page.locator('#result .node-details').innerText();
  check('selecting a node shows all its attributes', details.includes('consumed stone') && details.includes('phase'),
    details.slice(0, 120));
  await page.screenshot({path: path.join(artifacts, 'index-solved-1280x800.png'), fullPage: true});
  check('the request asks for the parts the page draws', page.included.length > 0 &&
    page.included.every((i) => i === drawn), page.included.join(' '));

  await page.click('#fill-unsolvable');
  await page.click('#run');
  await page.waitForSelector('#result .explanation', {timeout: 20000});
  const why = await page.locator('#result .explanation').innerText();
  check('an unsolvable request shows its explanation', /not solvable/i.test(why) && why.length > 20, why);
  check('the explanation is drawn on a tree', (await page.locator('#result svg.tree g.node.failed').count()) > 0);
  await page.screenshot({path: path.join(artifacts, 'index-unsolvable-1280x800.png'), fullPage: true});

  // --- "/tictactoe": a whole game by clicking ---
  const game = watch(await context.newPage(), 'tictactoe');
  await game.goto(`${base}/tictactoe`);
  await game.waitForSelector('body[data-ready="true"]', {timeout: 20000});
  const preference = [4, 0, 2, 6, 8, 1, 3, 5, 7];
  let robotMoves = 0;
  for (let turn = 0; turn < 5; ++turn) {
    if (await game.locator('body[data-outcome]').count()) break;
    let clicked = -1;
    for (const f of preference) {
      const cell = game.locator(`#board button[data-field="${f}"]`);
      if (await cell.isEnabled()) {
        await cell.click();
        clicked = f;
        break;
      }
    }
    if (!check(`turn ${turn + 1}: the person can click a free field`, clicked >= 0)) break;
    await game.waitForFunction((n) => document.body.dataset.outcome || Number(document.body.dataset.robotMoves) > n,
      robotMoves, {timeout: 20000});
    const moves = Number(await game.evaluate(() => document.body.dataset.robotMoves));
    if (moves > robotMoves) {
      robotMoves = moves;
      const said = await game.locator('#robot-move').innerText();
      const m = /stone (\d+) and places it on field (\d)/.exec(said);
      check(`robot move ${moves}: names its stone and field`, Boolean(m), said);
      const tree = await game.locator('#result svg.tree').textContent();
      check(`robot move ${moves}: shows the tree with stone and field labels`,
        Boolean(m) && tree.includes(`stone ${m[1]}`) && tree.includes(`field ${m[2]}`), tree);
      check(`robot move ${moves}: shows the motion plots`, (await game.locator('#result svg.plot').count()) === 4);
      const cell = m ? await game.locator(`#board button[data-field="${m[2]}"]`).innerText() : '';
      check(`robot move ${moves}: its O is on the board`, cell.includes('O'));
      await game.screenshot({path: path.join(artifacts, `tictactoe-move-${moves}-1280x800.png`), fullPage: true});
    }
  }
  check('every move asks for the parts the page draws', game.included.length === robotMoves &&
    game.included.every((i) => i === drawn), game.included.join(' '));
  const outcome = await game.evaluate(() => document.body.dataset.outcome || '');
  check('the game ends with a result', ['robot_won', 'draw', 'person_won'].includes(outcome), outcome);
  check('an optimal robot does not lose', outcome !== 'person_won');
  const status = await game.locator('#game-status').innerText();
  check('the result is shown', /won|draw/i.test(status), status);
  await game.screenshot({path: path.join(artifacts, 'tictactoe-end-1280x800.png'), fullPage: true});

  // --- "/induce.html": learn a grammar from demonstrations, see it, parse one, sequence with it ---
  const learn = watch(await context.newPage(), 'induce');
  await learn.goto(`${base}/induce.html`);
  await learn.waitForSelector('body[data-ready="true"]', {timeout: 20000});
  const example = fs.readFileSync(path.join(root, 'examples/tictactoe/moves.sequences'), 'utf8');
  check('learn: the demonstrations start as examples/tictactoe/moves.sequences',
    (await learn.locator('#demos').inputValue()) === example);
  const uploaded = 'a b c\na b b c\n';
  await learn.setInputFiles('#demo-file', {name: 'tiny.txt', mimeType: 'text/plain', buffer: Buffer.from(uploaded)});
  await learn.waitForFunction((t) => document.getElementById('demos').value === t, uploaded, {timeout: 5000});
  check('learn: a loaded .txt file fills the demonstrations', true,
    await learn.locator('#file-message').innerText());
  await learn.click('#use-example');
  await learn.click('#learn');
  await learn.waitForSelector('body[data-induction="finished"]', {timeout: 60000});
  const learnedText = await learn.locator('#grammar-text').innerText();
  check('learn: the grammar text has START and pick_far', learnedText.includes('START ->') && learnedText.includes('pick_far'),
    learnedText.split('\n').slice(0, 4).join(' / '));
  const figure = (key) => learn.locator(`.report [data-key="${key}"] .value`).innerText();
  check('learn: the report counts 24 demonstrations', (await figure('demonstrations')) === '24');
  check('learn: the report counts 4 distinct ones', (await figure('distinct')) === '4');
  check('learn: the report shows the score', /^-?\d/.test(await figure('score')), await figure('score'));
  await learn.waitForSelector('#demo-tree svg.tree g.node', {timeout: 20000});
  const demos = await learn.locator('#demo-select option').allTextContents();
  check('learn: one choice per distinct demonstration', demos.length === 4, demos.join(' | '));
  await learn.selectOption('#demo-select', '2');
  const chosen = demos[2].split(/\s+×/)[0].trim();
  await learn.waitForFunction((t) => {
    const holder = document.getElementById('demo-tree');
    return holder.dataset.terminals === t && holder.querySelector('svg.tree g.node');
  }, chosen, {timeout: 20000});
  const demoTree = await learn.locator('#demo-tree svg.tree').textContent();
  const demoNodes = await learn.locator('#demo-tree svg.tree g.node').count();
  check('learn: choosing a demonstration draws its parse tree',
    demoNodes >= 6 && demoTree.includes('START') && chosen.split(' ').every((t) => demoTree.includes(t)),
    `${demoNodes} nodes for "${chosen}"`);
  await learn.screenshot({path: path.join(artifacts, 'induce-finished-1280x800.png'), fullPage: true});

  const learnedId = await learn.evaluate(() => new URLSearchParams(
    new URL(document.getElementById('sequence-with-it').href).search).get('grammar'));
  await learn.click('#sequence-with-it');
  await learn.waitForSelector('body[data-ready="true"]', {timeout: 20000});
  check('learn: "Sequence with it" opens the sequencer with the learned grammar',
    new URL(learn.url()).pathname === '/' && (await learn.locator('#f-grammar').inputValue()) === learnedId, learn.url());
  await learn.click('#run');
  await learn.waitForSelector('#result svg.tree', {timeout: 20000});
  const sequencedTree = await learn.locator('#result svg.tree').textContent();
  check('learn: the learned grammar sequences the tic-tac-toe scene',
    sequencedTree.includes('PICK') && sequencedTree.includes('PLACE'), sequencedTree);

  await learn.goto(`${base}/induce.html`);
  await learn.waitForSelector('body[data-ready="true"]', {timeout: 20000});
  const bad = example.replace('pick_near close place_left open home', 'pick_near bad@name place_left open home');
  const badLine = bad.split('\n').findIndex((l) => l.includes('bad@name')) + 1;
  await learn.fill('#demos', bad);
  learn.expectedErrors = [/status of 422/];
  await learn.click('#learn');
  await learn.waitForSelector('body[data-induction="rejected"] #induce-problem .problem-box', {timeout: 20000});
  learn.expectedErrors = [];
  const problem = await learn.locator('#induce-problem').innerText();
  check('learn: a bad terminal is shown with its line and word',
    problem.includes(`line ${badLine}, word 2 “bad@name”`) && /character other than/.test(problem) &&
    problem.includes('/sequences/3/1'), problem.replace(/\s+/g, ' '));
  await learn.locator('#induce-problem button.place').first().click();
  const selected = await learn.evaluate(() => {
    const area = document.getElementById('demos');
    return area.value.slice(area.selectionStart, area.selectionEnd);
  });
  check('learn: clicking the place selects the bad terminal', selected === 'bad@name', selected);
  await learn.screenshot({path: path.join(artifacts, 'induce-problem-1280x800.png'), fullPage: true});
  await learn.fill('#demos', 'a b c\n@termnal a keywords=x\n');
  await learn.click('#learn');
  await learn.waitForFunction(() => /only '@terminal' lines/.test(document.getElementById('induce-problem').innerText));
  check('learn: a malformed line is told before anything is sent',
    (await learn.locator('#induce-problem').innerText()).includes('line 2'));

  // A search long enough to watch (100 distinct noisy demonstrations: about 15 s on 2 cores):
  // progress while it runs, then Cancel.
  let x = 12345;
  const next = (n) => ((x = (x * 1103515245 + 12345) % 2147483648) >> 16) % n;
  const noisy = Array.from({length: 100}, () => Array.from({length: 3 + next(10)}, () => 'abcdefgh'[next(8)]).join(' '));
  await learn.fill('#demos', noisy.join('\n'));
  await learn.selectOption('#i-library', '');  // its primitives are not a to h
  await learn.click('#learn');
  await learn.waitForFunction(() => {
    const p = document.querySelector('#induce-progress [data-proposals]');
    return (p && Number(p.dataset.proposals) > 0) || !/^(submitting|queued|running)$/.test(document.body.dataset.induction);
  }, null, {timeout: 30000});
  const progress = await learn.locator('#induce-progress').innerText();
  check('learn: progress shows proposals and the best score while it runs',
    /queued|running/.test(progress) && /\d+ proposals/.test(progress) && /best score -?\d/.test(progress), progress);
  await learn.click('#cancel');
  await learn.waitForSelector('body[data-induction="cancelled"], body[data-induction="finished"]', {timeout: 30000});
  check('learn: Cancel stops the search', (await learn.evaluate(() => document.body.dataset.induction)) === 'cancelled' &&
    (await learn.locator('#induction').innerText()).includes('cancelled'));
  await learn.close();

  // --- phone-sized screens ---
  for (const [name, url] of [['index', '/'], ['tictactoe', '/tictactoe'], ['induce', '/induce.html']]) {
    const phone = watch(await context.newPage(), `${name}-phone`);
    await phone.setViewportSize({width: 390, height: 844});
    await phone.goto(`${base}${url}`);
    await phone.waitForSelector('body[data-ready="true"]', {timeout: 20000});
    if (name === 'tictactoe') {
      await phone.locator('#board button[data-field="4"]').click();
      await phone.waitForFunction(() => Number(document.body.dataset.robotMoves) > 0, null, {timeout: 20000});
    } else if (name === 'induce') {
      await phone.click('#learn');
      await phone.waitForSelector('#demo-tree svg.tree', {timeout: 60000});
    } else {
      await phone.click('#run');
      await phone.waitForSelector('#result svg.tree', {timeout: 20000});
    }
    const overflow = await phone.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    check(`${name} fits a phone-sized screen (no sideways scrolling)`, overflow <= 1, `${overflow}px too wide`);
    await phone.screenshot({path: path.join(artifacts, `${name}-phone-390x844.png`), fullPage: true});
    await phone.close();
  }
} catch (error) {
  failed = true;
  check('the browser session ran to the end', false, String(error && error.stack || error));
  console.log(serverLog.split('\n').slice(-20).join('\n'));
} finally {
  check('no console errors', consoleErrors.length === 0, consoleErrors.join(' | '));
  if (context) await context.close().catch(() => {});
  server.kill('SIGTERM');
  await new Promise((ok) => { if (server.exitCode !== null) ok(); else server.on('exit', ok); setTimeout(ok, 5000); });
  fs.rmSync(dataDir, {recursive: true, force: true});
  fs.rmSync(profile, {recursive: true, force: true});
}
const passed = results.filter((r) => r.ok).length;
const bad = results.length - passed;
console.log(`${passed} passed, ${bad} failed`);
process.exit(bad || failed ? 1 : 0);
