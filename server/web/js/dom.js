// Small DOM helpers: HTML and SVG elements from a tag, attributes and children.
const SVG_NS = 'http://www.w3.org/2000/svg';

function build(element, attrs, children) {
  for (const [key, value] of Object.entries(attrs || {})) {
    if (value === undefined || value === null || value === false) continue;
    if (key === 'text') element.textContent = value;
    else if (key.startsWith('on') && typeof value === 'function') element.addEventListener(key.slice(2), value);
    else element.setAttribute(key, value === true ? '' : String(value));
  }
  for (const child of [].concat(children || [])) {
    if (child === undefined || child === null || child === false) continue;
    element.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return element;
}

export function h(tag, attrs, children) {
  return build(document.createElement(tag), attrs, children);
}

export function s(tag, attrs, children) {
  return build(document.createElementNS(SVG_NS, tag), attrs, children);
}

export function clear(element) {
  while (element.firstChild) element.removeChild(element.firstChild);
  return element;
}

// A number for people: at most `digits` decimals, no trailing zeros.
export function fmt(value, digits = 3) {
  if (typeof value !== 'number' || !Number.isFinite(value)) return String(value);
  return String(Number(value.toFixed(digits)));
}

export function pointText(point) {
  if (!point || typeof point !== 'object') return '';
  return '{' + Object.entries(point).map(([k, v]) => `${k}: ${fmt(v)}`).join(', ') + '}';
}

// One colour per step of a sequence, the same in the tree, the plots and the top view.
const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2', '#7f7f7f',
  '#bcbd22'];
export function stepColour(index) {
  return PALETTE[index % PALETTE.length];
}
