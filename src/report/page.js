// guideway's report page: plots and the animation on <canvas>, no library, no network.
// What it drew is exposed as window.guidewayReport (the browser test reads it).
(function () {
  "use strict";
  var R = (window.guidewayReport = { ready: false, errors: [], plots: {}, animation: null });
  window.addEventListener("error", function (e) { R.errors.push(String(e.message)); });
  var D = JSON.parse(document.getElementById("guideway-data").textContent);
  var app = document.getElementById("app");
  var PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
    "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];

  function el(tag, attrs, kids) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) {
      if (k === "text") e.textContent = attrs[k];
      else if (k.slice(0, 2) === "on") e.addEventListener(k.slice(2), attrs[k]);
      else e.setAttribute(k, attrs[k]);
    }
    (kids || []).forEach(function (c) { if (c) e.appendChild(c); });
    return e;
  }
  function fmt(v) {
    if (v === null || v === undefined || !isFinite(v)) return "–";
    var a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(3);
    return String(+v.toPrecision(5));
  }
  // Ticks at 1, 2, 5 x 10^k.
  function ticks(lo, hi, n) {
    var span = hi - lo;
    if (!(span > 0)) return [lo];
    var raw = span / n, p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
    var step = (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
    var out = [];
    for (var t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push(Math.abs(t) < step * 1e-9 ? 0 : t);
    return out;
  }
  function canvas(w, h) {
    var c = el("canvas"), r = window.devicePixelRatio || 1;
    c.width = Math.round(w * r); c.height = Math.round(h * r);
    c.style.width = w + "px"; c.style.height = h + "px";
    var g = c.getContext("2d"); g.setTransform(r, 0, 0, r, 0, 0);
    return { c: c, g: g, w: w, h: h };
  }

  // An x-y plot: traces [{name, x, y, color, visible, envelope, markers}], horizontal limits,
  // vertical marks. Wheel: zoom x about the cursor (shift: y); drag: pan; double click: reset.
  function Plot(parent, o) {
    var self = this, W = Math.max(600, Math.min(1060, parent.clientWidth || 1060)), H = 330;
    var M = { l: 78, r: 16, t: 26, b: 44 };
    var cv = canvas(W, H), g = cv.g;
    var box = el("div", { class: "plot", id: "plot-" + o.id });
    box.appendChild(el("div", { class: "bar" }, [el("b", { text: o.title }),
      el("button", { text: "reset zoom", onclick: function () { self.reset(); } }),
      el("span", { class: "note", text: "wheel: zoom time (shift: values) · drag: pan · double click: reset" })]));
    box.appendChild(cv.c);
    var legend = el("div", { class: "legend" });
    box.appendChild(legend);
    parent.appendChild(box);
    o.traces.forEach(function (t, i) {
      t.color = t.envelope ? "#000" : PALETTE[i % PALETTE.length];
      var cb = el("input", { type: "checkbox" });
      cb.checked = t.visible !== false;
      cb.addEventListener("change", function () { t.visible = cb.checked; self.fitY(); self.draw(); expose(); });
      legend.appendChild(el("label", {}, [cb, el("span", { class: "sw", style: "background:" + t.color }), document.createTextNode(t.name + (t.unit ? " [" + t.unit + "]" : ""))]));
    });
    var xr = [Infinity, -Infinity];
    o.traces.forEach(function (t) { t.x.forEach(function (x) { if (x < xr[0]) xr[0] = x; if (x > xr[1]) xr[1] = x; }); });
    (o.marks || []).forEach(function (m) { xr[0] = Math.min(xr[0], m[0]); xr[1] = Math.max(xr[1], m[0]); });
    if (!isFinite(xr[0])) xr = [0, 1];
    if (xr[0] === xr[1]) xr = [xr[0] - 1, xr[1] + 1];
    var v = { x0: xr[0], x1: xr[1], y0: 0, y1: 1 };
    this.fitY = function () {
      var lo = Infinity, hi = -Infinity;
      o.traces.forEach(function (t) {
        if (t.visible === false) return;
        for (var i = 0; i < t.x.length; i++) if (t.x[i] >= v.x0 && t.x[i] <= v.x1 && t.y[i] !== null) {
          if (t.y[i] < lo) lo = t.y[i]; if (t.y[i] > hi) hi = t.y[i];
        }
      });
      (o.limits || []).forEach(function (l) { lo = Math.min(lo, l); hi = Math.max(hi, l); });
      if (!isFinite(lo)) { lo = 0; hi = 1; }
      if (lo === hi) { var d = Math.abs(lo) * 0.1 || 1; lo -= d; hi += d; }
      var pad = (hi - lo) * 0.05; v.y0 = lo - pad; v.y1 = hi + pad;
    };
    this.reset = function () { v.x0 = xr[0]; v.x1 = xr[1]; self.fitY(); self.draw(); expose(); };
    var X = function (x) { return M.l + (x - v.x0) / (v.x1 - v.x0) * (W - M.l - M.r); };
    var Y = function (y) { return H - M.b - (y - v.y0) / (v.y1 - v.y0) * (H - M.t - M.b); };
    this.draw = function () {
      g.clearRect(0, 0, W, H);
      g.font = "11px system-ui, sans-serif"; g.strokeStyle = "#eee"; g.fillStyle = "#444"; g.lineWidth = 1;
      g.textAlign = "center"; g.textBaseline = "top";
      ticks(v.x0, v.x1, 8).forEach(function (t) { var x = X(t); g.beginPath(); g.moveTo(x, M.t); g.lineTo(x, H - M.b); g.stroke(); g.fillText(fmt(t), x, H - M.b + 4); });
      g.textAlign = "right"; g.textBaseline = "middle";
      ticks(v.y0, v.y1, 6).forEach(function (t) { var y = Y(t); g.beginPath(); g.moveTo(M.l, y); g.lineTo(W - M.r, y); g.stroke(); g.fillText(fmt(t), M.l - 4, y); });
      g.textAlign = "center"; g.textBaseline = "bottom"; g.fillText(o.xLabel, M.l + (W - M.l - M.r) / 2, H - 4);
      g.save(); g.translate(12, M.t + (H - M.t - M.b) / 2); g.rotate(-Math.PI / 2); g.textBaseline = "top"; g.fillText(o.yLabel, 0, 0); g.restore();
      g.save(); g.beginPath(); g.rect(M.l, M.t, W - M.l - M.r, H - M.t - M.b); g.clip();
      (o.limits || []).forEach(function (l) { g.strokeStyle = "#c00"; g.setLineDash([6, 4]); g.beginPath(); g.moveTo(M.l, Y(l)); g.lineTo(W - M.r, Y(l)); g.stroke(); g.setLineDash([]); g.fillStyle = "#c00"; g.textAlign = "left"; g.fillText("limit " + fmt(l), M.l + 4, Y(l) - 2); });
      (o.marks || []).forEach(function (m) { g.strokeStyle = "#999"; g.setLineDash([2, 3]); g.beginPath(); g.moveTo(X(m[0]), M.t); g.lineTo(X(m[0]), H - M.b); g.stroke(); g.setLineDash([]); g.fillStyle = "#777"; g.textAlign = "center"; g.fillText(m[1], X(m[0]), M.t); });
      o.traces.forEach(function (t) {
        if (t.visible === false) return;
        g.strokeStyle = t.color; g.fillStyle = t.color; g.lineWidth = t.envelope ? 2.5 : 1.3; g.beginPath();
        var pen = false;
        for (var i = 0; i < t.x.length; i++) {
          if (t.y[i] === null) { pen = false; continue; }
          var px = X(t.x[i]), py = Y(t.y[i]);
          if (pen) g.lineTo(px, py); else g.moveTo(px, py);
          pen = true;
        }
        g.stroke();
        if (o.markers) for (var j = 0; j < t.x.length; j++) if (t.y[j] !== null) { g.beginPath(); g.arc(X(t.x[j]), Y(t.y[j]), 2.5, 0, 7); g.fill(); }
      });
      g.restore();
      g.strokeStyle = "#888"; g.strokeRect(M.l, M.t, W - M.l - M.r, H - M.t - M.b);
    };
    function expose() {
      R.plots[o.id] = { title: o.title, xLabel: o.xLabel, yLabel: o.yLabel, view: [v.x0, v.x1, v.y0, v.y1], limits: o.limits || [], marks: (o.marks || []).length,
        traces: o.traces.map(function (t) { return { name: t.name, unit: t.unit || "", points: t.x.length, visible: t.visible !== false }; }) };
    }
    cv.c.addEventListener("wheel", function (e) {
      e.preventDefault();
      var f = e.deltaY > 0 ? 1.25 : 0.8, r = cv.c.getBoundingClientRect();
      if (e.shiftKey) { var yc = v.y0 + (H - M.b - (e.clientY - r.top)) / (H - M.t - M.b) * (v.y1 - v.y0); v.y0 = yc + (v.y0 - yc) * f; v.y1 = yc + (v.y1 - yc) * f; }
      else { var xc = v.x0 + (e.clientX - r.left - M.l) / (W - M.l - M.r) * (v.x1 - v.x0); v.x0 = xc + (v.x0 - xc) * f; v.x1 = xc + (v.x1 - xc) * f; self.fitY(); }
      self.draw(); expose();
    }, { passive: false });
    var drag = null;
    cv.c.addEventListener("pointerdown", function (e) { drag = { x: e.clientX, y: e.clientY, v: { x0: v.x0, x1: v.x1, y0: v.y0, y1: v.y1 } }; cv.c.setPointerCapture(e.pointerId); });
    cv.c.addEventListener("pointermove", function (e) {
      if (!drag) return;
      var dx = (e.clientX - drag.x) / (W - M.l - M.r) * (drag.v.x1 - drag.v.x0), dy = (e.clientY - drag.y) / (H - M.t - M.b) * (drag.v.y1 - drag.v.y0);
      v.x0 = drag.v.x0 - dx; v.x1 = drag.v.x1 - dx; v.y0 = drag.v.y0 + dy; v.y1 = drag.v.y1 + dy; self.draw();
    });
    cv.c.addEventListener("pointerup", function () { drag = null; expose(); });
    cv.c.addEventListener("dblclick", function () { self.reset(); });
    this.zoom = function (x0, x1) { v.x0 = x0; v.x1 = x1; self.fitY(); self.draw(); expose(); };
    self.fitY(); self.draw(); expose();
  }

  function summaryTable(rows) {
    var t = el("table", { class: "summary" });
    t.appendChild(el("tr", {}, ["channel", "unit", "min", "max", "rms"].map(function (h) { return el("th", { text: h }); })));
    rows.forEach(function (r) {
      t.appendChild(el("tr", {}, [el("td", { text: r[0] }), el("td", { text: r[1] }), el("td", { text: fmt(r[2]) }), el("td", { text: fmt(r[3]) }), el("td", { text: fmt(r[4]) })]));
    });
    return t;
  }

  // The side view: spans w(x) = sum q_k sin(k pi xi / L), nodes at their place along the
  // vehicle (x + s(t)), stacked by level, displaced by their motion times the exaggeration.
  function Animation(parent, A) {
    var W = Math.max(600, Math.min(1060, parent.clientWidth || 1060)), H = 340, LV = 55, BASE = H - 70;
    var cv = canvas(W, H), g = cv.g, n = A.t.length, f = 0, playing = false, last = null, acc = 0, drawn = 0;
    var rate = 30; // frames per second of wall time at 1x
    var nodes = A.nodes.map(function (nd) { return { name: nd.name, x: nd.x, level: nd.level, track: nd.track, d: nd.d || [] }; });
    // Nodes at one place and level (a quarter car's wheel on its road) are drawn side by side.
    var ext0 = Math.min.apply(null, nodes.map(function (q) { return q.x; }).concat([0]));
    var ext1 = Math.max.apply(null, nodes.map(function (q) { return q.x; }).concat([0]));
    var lines = A.lines.filter(function (l) { return l.spans.length > 0; });
    var lmin = Infinity, lmax = -Infinity;
    lines.forEach(function (l) { l.spans.forEach(function (s) { lmin = Math.min(lmin, s.x0); lmax = Math.max(lmax, s.x0 + s.length); }); });
    var travel = Math.abs(A.s[n - 1] - A.s[0]);
    var follow = !isFinite(lmin);
    var viewW = follow ? Math.max(3 * (ext1 - ext0), travel / 8) || 1 : (lmax - lmin) + (ext1 - ext0) + 0.1 * (lmax - lmin);
    var seen = {};
    nodes.forEach(function (q) { var k = q.x + "/" + q.level; q.dx = (seen[k] = (seen[k] || 0) + 1) - 1; });
    var bump = 0.03 * viewW;
    // Largest motion drawn: spans' deflection, track nodes' displacement, other nodes' change.
    var maxdev = 0;
    lines.forEach(function (l) { l.spans.forEach(function (s) { for (var i = 0; i < n; i++) { var a = 0; s.q.forEach(function (q) { if (q) a += Math.abs(q[i]); }); maxdev = Math.max(maxdev, a); } }); });
    nodes.forEach(function (q) { for (var i = 0; i < q.d.length; i++) maxdev = Math.max(maxdev, Math.abs(q.track ? q.d[i] : q.d[i] - q.d[0])); });
    var pxPerUnit = (W - 40) / viewW;
    var auto = maxdev > 0 ? 40 / maxdev : 1; // px per length unit, vertically
    var expo = 0;
    var box = el("div", { class: "anim", id: "animation" });
    var play = el("button", { text: "play", onclick: function () { playing ? pause() : start(); } });
    var scrub = el("input", { type: "range", min: 0, max: n - 1, value: 0 });
    scrub.addEventListener("input", function () { seek(+scrub.value); });
    var ex = el("input", { type: "range", min: -2, max: 2, step: 0.1, value: 0 });
    var exl = el("span");
    ex.addEventListener("input", function () { expo = +ex.value; draw(); });
    var sp = el("select", {}, [0.25, 0.5, 1, 2, 4].map(function (s) { var o = el("option", { value: s, text: s + "×" }); if (s === 1) o.selected = true; return o; }));
    var tl = el("span");
    box.appendChild(el("div", { class: "bar" }, [play, scrub, tl]));
    box.appendChild(el("div", { class: "bar" }, [el("span", { text: "vertical exaggeration" }), ex, exl, el("span", { text: "speed" }), sp]));
    box.appendChild(cv.c);
    parent.appendChild(box);
    function k() { return auto * Math.pow(10, expo); }
    function draw() {
      var s = A.s[f], x0 = follow ? s + (ext0 + ext1) / 2 - viewW / 2 : Math.min(lmin, ext0 + A.s[0]) - 0.05 * (lmax - lmin);
      var PX = function (x) { return 20 + (x - x0) * pxPerUnit; };
      var K = k();
      g.clearRect(0, 0, W, H);
      g.lineWidth = 1; g.strokeStyle = "#bbb"; g.beginPath(); g.moveTo(0, BASE); g.lineTo(W, BASE); g.stroke();
      lines.forEach(function (l, li) {
        g.strokeStyle = PALETTE[li % PALETTE.length]; g.lineWidth = 2.5; g.beginPath();
        l.spans.forEach(function (sp, si) {
          for (var j = 0; j <= 40; j++) {
            var xi = sp.length * j / 40, w = 0;
            sp.q.forEach(function (q, m) { if (q) w += q[f] * Math.sin((m + 1) * Math.PI * xi / sp.length); });
            var px = PX(sp.x0 + xi), py = BASE - K * w;
            if (j === 0 && si === 0) g.moveTo(px, py); else g.lineTo(px, py);
          }
        });
        g.stroke();
        g.fillStyle = "#555";
        l.spans.forEach(function (sp) { [sp.x0, sp.x0 + sp.length].forEach(function (x) { var px = PX(x); g.beginPath(); g.moveTo(px, BASE + 2); g.lineTo(px - 6, BASE + 12); g.lineTo(px + 6, BASE + 12); g.fill(); }); });
      });
      // The road under each track node: its trace over the run.
      g.strokeStyle = "#999"; g.lineWidth = 1;
      if (follow) nodes.forEach(function (q) {
        if (!q.track) return;
        g.beginPath();
        for (var i = 0; i < n; i++) { var px = PX(q.x + A.s[i]), py = BASE - K * q.d[i]; if (i) g.lineTo(px, py); else g.moveTo(px, py); }
        g.stroke();
      });
      var pos = nodes.map(function (q) {
        var d = q.d.length ? (q.track ? q.d[f] : q.d[f] - q.d[0]) : 0;
        return [PX(q.x + s) + q.dx * bump * pxPerUnit, BASE - q.level * LV - K * d];
      });
      g.strokeStyle = "#333"; g.lineWidth = 1.5;
      A.edges.forEach(function (e) { g.beginPath(); g.moveTo(pos[e[0]][0], pos[e[0]][1]); g.lineTo(pos[e[1]][0], pos[e[1]][1]); g.stroke(); });
      g.font = "10px system-ui, sans-serif"; g.textAlign = "left";
      pos.forEach(function (p, i) { g.fillStyle = nodes[i].track ? "#888" : "#1f77b4"; g.beginPath(); g.arc(p[0], p[1], nodes[i].track ? 3 : 5, 0, 7); g.fill(); g.fillStyle = "#333"; if (!nodes[i].track) g.fillText(nodes[i].name, p[0] + 6, p[1] - 6); });
      g.fillStyle = "#333"; g.font = "11px system-ui, sans-serif";
      g.fillText("side view, motion in " + A.comp + " (" + A.motionUnit + ") exaggerated " + fmtEx(K / pxPerUnit) + "× against the horizontal scale", 8, 14);
      tl.textContent = "t = " + fmt(A.t[f]) + " s, s = " + fmt(s) + " " + A.lengthUnit + " (frame " + (f + 1) + " / " + n + ")";
      exl.textContent = fmtEx(K / pxPerUnit) + "×";
      scrub.value = f; drawn++;
      R.animation = { frames: n, frame: f, playing: playing, drawn: drawn, every: A.every, nodes: nodes.length, spans: lines.reduce(function (a, l) { return a + l.spans.length; }, 0), play: start, pause: pause, seek: seek };
    }
    function fmtEx(x) { return x >= 10 ? String(Math.round(x)) : String(+x.toPrecision(2)); }
    function tick(ts) {
      if (!playing) return;
      if (last !== null) acc += (ts - last) / 1000 * rate * (+sp.value);
      last = ts;
      if (acc >= 1) { var st = Math.floor(acc); acc -= st; f = Math.min(n - 1, f + st); draw(); if (f === n - 1) { pause(); return; } }
      requestAnimationFrame(tick);
    }
    function start() { if (f >= n - 1) f = 0; playing = true; last = null; acc = 0; play.textContent = "pause"; draw(); requestAnimationFrame(tick); }
    function pause() { playing = false; play.textContent = "play"; draw(); }
    function seek(i) { f = Math.max(0, Math.min(n - 1, i | 0)); draw(); }
    draw();
  }

  document.title = D.title;
  app.appendChild(el("h1", { text: D.title }));
  if (D.kind === "run") {
    app.appendChild(el("p", { class: "note", text: D.samples + " samples × " + D.channels.length + " channels, units " + D.units +
      ". Histories of more than " + D.maxPoints + " samples are drawn from " + D.maxPoints / 2 +
      " equal buckets of consecutive samples, each giving its minimum and maximum at their own times (peaks kept); the table uses every sample." }));
    if (D.animation) {
      app.appendChild(el("h2", { text: "Animation" }));
      var note = D.animation.every > 1 ? "every " + D.animation.every + "th output sample" : "every output sample";
      app.appendChild(el("p", { class: "note", text: "Frames: " + note + ". Vehicle nodes sit at their attachment points along the vehicle, stacked by their distance (in elements) from the track; spans drawn from their modal coordinates." }));
      Animation(app, D.animation);
    }
    app.appendChild(el("h2", { text: "Summary" }));
    app.appendChild(summaryTable(D.summaryRows));
    if (D.summaryText) app.appendChild(el("pre", { text: D.summaryText }));
    app.appendChild(el("h2", { text: "Time histories" }));
    D.plots.forEach(function (p) {
      var unit = p.id.slice(0, 5) === "unit:" ? p.id.slice(5) : "";
      var traces = p.channels.map(function (j) {
        var c = D.channels[j];
        return { name: c.name, unit: unit ? "" : c.unit, x: c.t, y: c.v, visible: p.shown.indexOf(j) >= 0 };
      });
      if (p.id === "comfort") app.appendChild(el("h2", { text: "Ride comfort" }));
      new Plot(app, { id: p.id, title: p.title, xLabel: "time [s]", yLabel: unit ? "[" + unit + "]" : "value", traces: traces });
    });
  } else {
    app.appendChild(el("p", { class: "note", text: D.cases + " cases; parameters " + D.params.join(", ") + ". One trace per combination of the other parameters; the envelope is the largest value at each x." }));
    D.plots.forEach(function (p) {
      new Plot(app, { id: p.id, title: p.title, xLabel: p.xLabel, yLabel: p.yLabel, traces: p.traces, limits: p.limits, marks: p.marks, markers: true });
    });
    if (D.summaryText) app.appendChild(el("pre", { text: D.summaryText }));
  }
  R.ready = true;
})();
