// The cardinal movements as a row of markers that light up, with their sim time, as the
// engine's events arrive.
import { MOVEMENTS } from './cardinal.js';

export class Timeline {
  constructor(el) {
    this.el = el;
    this.items = new Map();
    for (const [key, label] of MOVEMENTS) {
      const li = document.createElement('li');
      li.dataset.movement = key;
      li.innerHTML = `<span class="name"></span><span class="when"></span>`;
      li.querySelector('.name').textContent = label;
      el.append(li);
      this.items.set(key, li);
    }
  }

  reset() {
    for (const li of this.items.values()) {
      li.classList.remove('on');
      li.querySelector('.when').textContent = '';
      li.title = '';
    }
  }

  light(key, t, detail) {
    const li = this.items.get(key);
    if (!li) return;
    li.classList.add('on');
    li.querySelector('.when').textContent = `${t.toFixed(1)} s`;
    if (detail) li.title = detail;
  }

  lit() { return [...this.items.values()].filter((li) => li.classList.contains('on')).map((li) => li.dataset.movement); }
}
