// A problem+json answer for people: its title, then each problem with the place it points at (a JSON
// pointer told back as a place by `locate`, which a click selects through `onPlace`), its message and
// the pointer itself.
import {clear, h} from './dom.js';

export function renderProblem(container, body, {locate, onPlace} = {}) {
  clear(container);
  const problem = body || {title: 'No answer'};
  const errors = (problem.errors || []).filter((e) => e && e.message);
  const head = [h('strong', {text: problem.title || 'Error'}),
    problem.status ? h('span', {class: 'muted', text: `  ${problem.status}`}) : null];
  const items = errors.map((e) => {
    const where = e.where !== undefined ? e.where : (locate ? locate(e.pointer) : null);
    const place = !where ? h('span', {class: 'place', text: 'the whole input'})
      : Number.isInteger(where.start) && onPlace
        ? h('button', {type: 'button', class: 'link place', text: where.text, title: 'show it in the text',
          onclick: () => onPlace(where)})
        : h('span', {class: 'place', text: where.text});
    return h('li', {}, [place, ': ', h('span', {class: 'what', text: e.message}),
      e.pointer ? h('code', {class: 'pointer muted', text: `  ${e.pointer}`}) : null]);
  });
  container.append(h('div', {class: 'problem-box', role: 'alert'}, [
    h('p', {class: 'problem-title'}, head),
    items.length ? h('ul', {class: 'problem-list'}, items) : h('p', {text: problem.detail || 'no detail given'}),
  ]));
}
