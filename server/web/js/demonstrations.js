// Demonstrations in the text form `mpseq induce` reads: one demonstration per line, terminals separated
// by spaces, '#' comments to the end of the line, and '@terminal NAME primitive=P keywords=a,b' lines.
// readDemonstrations turns the text into the body of POST /v1/grammars/induce and remembers where each
// part came from, so that locate() can tell a problem's JSON pointer back as a line and a word.
// Names are checked by the server (one set of rules); only the layout of a line is checked here.

const SPACE = /[^ \t\r]+/g;  // a word: what lies between spaces, tabs (and a Windows line end)

function wordsOf(content, lineStart) {
  const words = [];
  for (const m of content.matchAll(SPACE)) words.push({text: m[0], start: lineStart + m.index, end: lineStart + m.index + m[0].length});
  return words;
}

function readTerminal(words, line, read) {
  const problem = (word, message) => read.problems.push({line, start: word.start, end: word.end, message});
  if (words[0].text !== '@terminal') {
    problem(words[0], `only '@terminal' lines belong among demonstrations, not '${words[0].text}'`);
    return;
  }
  const name = words[1];
  if (!name) {
    problem(words[0], "'@terminal' needs a terminal's name, as in '@terminal pick_far keywords=stone'");
    return;
  }
  if (read.terminalOrigins[name.text]) {
    problem(name, `'${name.text}' is declared twice (first on line ${read.terminalOrigins[name.text].line})`);
    return;
  }
  // Without primitive=, a terminal runs the primitive of its own name (as in the grammar notation).
  const attributes = {primitive: name.text};
  const origin = {line, name};
  for (const word of words.slice(2)) {
    const eq = word.text.indexOf('=');
    const key = eq < 0 ? word.text : word.text.slice(0, eq);
    const value = eq < 0 ? '' : word.text.slice(eq + 1);
    if (eq < 0 || (key !== 'primitive' && key !== 'keywords')) {
      problem(word, `expected 'primitive=NAME' or 'keywords=a,b', found '${word.text}'`);
    } else if (origin[key]) {
      problem(word, `${key} is given twice`);
    } else if (!value) {
      problem(word, key === 'keywords' ? "an empty keyword list; leave 'keywords=' out when there are none"
        : "an empty primitive name; leave 'primitive=' out to run the terminal's own primitive");
    } else {
      origin[key] = word;
      attributes[key] = key === 'keywords' ? value.split(',') : value;
    }
  }
  read.terminals[name.text] = attributes;
  read.terminalOrigins[name.text] = origin;
}

// {sequences, terminals, origins, terminalOrigins, problems}: sequences as arrays of terminal names;
// origins[i] = {line, words: [{text, start, end}]} (offsets into `text`); problems as {line, start, end,
// message}.
export function readDemonstrations(text) {
  const read = {sequences: [], terminals: {}, origins: [], terminalOrigins: {}, problems: []};
  let offset = 0;
  text.split('\n').forEach((raw, index) => {
    const line = index + 1;
    const lineStart = offset;
    offset += raw.length + 1;
    const hash = raw.indexOf('#');
    const words = wordsOf(hash < 0 ? raw : raw.slice(0, hash), lineStart);
    if (!words.length) return;
    if (words[0].text.startsWith('@')) readTerminal(words, line, read);
    else {
      read.sequences.push(words.map((w) => w.text));
      read.origins.push({line, words});
    }
  });
  if (!read.sequences.length && !read.problems.length)
    read.problems.push({line: null, start: 0, end: 0,
      message: 'no demonstrations: write one per line, its terminals separated by spaces'});
  return read;
}

function unescapePointerToken(token) {
  return token.replace(/~1/g, '/').replace(/~0/g, '~');
}

const FIELDS = {library: 'the library', seed: 'the seed', name: 'the name', options: 'the options'};

// Where a problem's JSON pointer (into the body readDemonstrations built) lies in the text:
// {text: 'line 8, word 2 "bad@name"', start, end} (start/end: offsets to select), or null when it
// points at the whole body.
export function locate(pointer, read) {
  if (!pointer) return null;
  const [top, first, second] = String(pointer).split('/').slice(1).map(unescapePointerToken);
  if (top === 'sequences') {
    const origin = read && read.origins[Number(first)];
    if (first === undefined || !origin) return {text: 'the demonstrations'};
    const at = /^\d+$/.test(second ?? '') ? origin.words[Number(second)] : null;
    if (at) return {text: `line ${origin.line}, word ${Number(second) + 1} “${at.text}”`, start: at.start, end: at.end};
    const words = origin.words;
    return {text: `line ${origin.line}`, start: words[0].start, end: words[words.length - 1].end};
  }
  if (top === 'terminals') {
    const origin = read && read.terminalOrigins[first];
    if (first === undefined || !origin) return {text: 'the @terminal lines'};
    const word = origin[second] || origin.name;
    const what = origin[second] ? `${second} of @terminal ${first}` : `@terminal ${first}`;
    return {text: `line ${origin.line}, ${what}`, start: word.start, end: word.end};
  }
  return {text: FIELDS[top] || `“${top}”`};
}

// The local problems of readDemonstrations as a problem+json body (the shape the server answers).
export function localProblem(read) {
  return {title: 'The demonstrations cannot be read',
    errors: read.problems.map((p) => ({message: p.message,
      where: p.line === null ? null : {text: `line ${p.line}`, start: p.start, end: p.end}}))};
}
