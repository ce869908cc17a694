// The HTTP API of mpseq (docs/api.md), as the UI uses it. Every call resolves to {status, body}; a
// problem+json answer is a body like any other, so callers show its detail.
async function call(method, url, body) {
  const init = {method, headers: {Accept: 'application/json'}};
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(url, init);
  } catch (error) {
    return {status: 0, body: {title: 'Network error', detail: String(error)}};
  }
  const text = await response.text();
  let parsed = null;
  try {
    parsed = text ? JSON.parse(text) : null;
  } catch {
    parsed = {title: 'Not JSON', detail: text.slice(0, 500)};
  }
  return {status: response.status, body: parsed, headers: response.headers};
}

// The parts of a sequence answer the result view draws ("include", docs/api.md § What an answer
// holds): the terminals, each step's consumed points and trajectory (mean and σ), the parse tree.
export const DRAWN_PARTS = ['terminals', 'steps', 'trajectory', 'tree'];

export const getJSON = (url) => call('GET', url);
export const postJSON = (url, body) => call('POST', url, body);
export const deleteJSON = (url) => call('DELETE', url);

// Every item of a paginated collection ({"items": [...], "next": cursor}).
export async function listAll(collection, limit = 100) {
  const items = [];
  let cursor = null;
  for (let page = 0; page < 50; ++page) {
    const url = `${collection}?limit=${limit}` + (cursor ? `&cursor=${encodeURIComponent(cursor)}` : '');
    const r = await getJSON(url);
    if (r.status !== 200 || !r.body) return {status: r.status, items, error: r.body};
    items.push(...(r.body.items || []));
    cursor = r.body.next;
    if (!cursor) break;
  }
  return {status: 200, items};
}

export function problemText(body) {
  if (!body) return 'no answer';
  const parts = [body.title, body.detail].filter(Boolean);
  for (const e of body.errors || []) parts.push(`${e.pointer || '(body)'}: ${e.message}`);
  return parts.join(' — ');
}
