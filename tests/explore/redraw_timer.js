id => {
  // In the page: the time from the next mouse release or key press until every fast view has been redrawn:
  // number `id` shows a new text and the force-deflection line (the last fast view the server sends, its source
  // named `rt-curve`) has new data, and the browser has then painted a frame (checked by requestAnimationFrame,
  // every ~16 ms). The elements are found through Bokeh's shadow roots. Sets window.__redraw, a promise of
  // [ms to the number, ms to all views]. Read by tests/explore/test_browser.py and benchmarks/bench_explore.py.
  const holder = (root) => {  // the document or shadow root holding the element (its text is replaced, the root stays)
    if (root.getElementById(id)) return root;
    for (const el of root.querySelectorAll('*')) { if (el.shadowRoot) { const r = holder(el.shadowRoot); if (r) return r; } }
    return null;
  };
  const root = holder(document), find = () => root.getElementById(id);
  const curve = Bokeh.documents[0].get_model_by_name('rt-curve');
  window.__redraw = new Promise(resolve => {
    const start = (e) => {
      const t0 = performance.now(), old = find().innerText, oldCurve = curve.data;
      let number = null;
      document.removeEventListener('mouseup', start, true); document.removeEventListener('keydown', start, true);
      const tick = () => {
        const el = find();
        if (number === null && el && el.innerText !== old) number = performance.now() - t0;
        if (number !== null && curve.data !== oldCurve) requestAnimationFrame(() => resolve([number, performance.now() - t0]));
        else requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    };
    document.addEventListener('mouseup', start, true); document.addEventListener('keydown', start, true);
  });
}
