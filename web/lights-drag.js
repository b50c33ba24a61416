// Lights moved on the image (docs/web.md, "Lights on the image"): a handle over the canvas for each light of
// the scene, dragged with a pointer (mouse, pen or finger) or, focused, moved with the arrow keys. Each move is
// one edit of `lights[i].position` or `lights[i].direction` by key path, as the panel's sliders make; the
// geometry is the library's (phong.project, phong.unproject), so a dragged point light stays under the pointer.
//
// - a point or spot light: its handle is where the light projects (at the image's edge, hollow, when it is
//   outside the image; none behind the eye); dragging moves it in the plane through it parallel to the image
//   plane (its depth from the eye kept).
// - a directional light: its handle is on a ball centred in the image, radius 0.4 of the image's shorter side,
//   at the point of the ball that faces the light (−direction seen from the camera; hollow when that point is
//   on the far side). Dragging moves that point over the ball, a virtual trackball that stays under the
//   pointer: inside the disc the point is on the hemisphere the drag started on, outside it on the rim.
'use strict';

window.PhongPage = window.PhongPage || {};

PhongPage.lightHandles = function ({stage, frame, edit, onDone}) {
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => { const l = Math.hypot(...a); return [a[0] / l, a[1] / l, a[2] / l]; };
  const round = (a) => a.map((x) => Math.round(x * 1e4) / 1e4);
  const kBall = 0.4;   // the directional lights' ball: its radius, of the image's shorter side
  const kEdge = 7;     // a handle outside the image is drawn this far inside its edge (image pixels)
  const kStep = 10;    // an arrow key moves a handle this many image pixels (1 with shift)

  const layer = document.createElement('div');
  layer.className = 'light-handles';
  const lines = document.createElement('canvas');  // a directional light's line from the ball's centre
  lines.className = 'light-lines';
  lines.setAttribute('aria-hidden', 'true');
  stage.append(lines, layer);

  let lights = [];    // the scene's lights as last drawn, with the edits made here since
  let buttons = [];
  let drag = null;

  // The camera's axes in world space: right, up and back (towards the viewer).
  function axes() {
    const c = phong.camera();
    const back = norm(sub(c.position, c.target)), right = norm(cross(c.up, back));
    return {right, up: cross(back, right), back};
  }
  function ball() {
    return {cx: frame.width / 2, cy: frame.height / 2, r: kBall * Math.min(frame.width, frame.height)};
  }

  // Where light `l`'s handle is, in image pixels: {at: [x, y], away} (away: outside the image or on the far
  // side of the ball), or null (a point light behind the eye).
  function handleAt(l) {
    if ((l.type || 'point') === 'directional') {
      const {right, up, back} = axes(), {cx, cy, r} = ball();
      const toward = norm((l.direction || [0, 0, -1]).map((x) => -x));
      return {at: [cx + r * dot(toward, right), cy - r * dot(toward, up)], away: dot(toward, back) < 0};
    }
    const p = phong.project(l.position || [0, 0, 0]);
    if (!p) return null;
    const at = [Math.min(frame.width - kEdge, Math.max(kEdge, p[0])), Math.min(frame.height - kEdge, Math.max(kEdge, p[1]))];
    return {at, away: at[0] !== p[0] || at[1] !== p[1]};
  }

  // Light i moved so that its handle is at image pixel `to`; `start` is the light as the move began.
  function moveTo(i, start, to, farSide) {
    const base = `lights[${i}]`;
    if ((start.type || 'point') === 'directional') {
      const {right, up, back} = axes(), {cx, cy, r} = ball();
      let x = (to[0] - cx) / r, y = -(to[1] - cy) / r, z = 0;
      const s = x * x + y * y;
      if (s > 1) {
        x /= Math.sqrt(s);
        y /= Math.sqrt(s);
      } else {
        z = Math.sqrt(1 - s) * (farSide ? -1 : 1);
      }
      const direction = round([0, 1, 2].map((k) => -(x * right[k] + y * up[k] + z * back[k])));
      lights[i] = {...lights[i], direction};
      edit(base + '.direction', direction);
    } else {
      const p = phong.unproject(to, start.position || [0, 0, 0]);
      if (!p) return;
      const position = round(p);
      lights[i] = {...lights[i], position};
      edit(base + '.position', position);
    }
  }

  const fmt = (v) => v.map((x) => +x.toFixed(2)).join(', ');
  function label(i, l) {
    const type = l.type || 'point';
    const where = type === 'directional' ? `shining along (${fmt(l.direction || [0, 0, -1])})` : `at (${fmt(l.position || [0, 0, 0])})`;
    return `Light ${i}, ${type}, ${where}: drag it, or use the arrow keys, to move it`;
  }

  function imagePixel(ev) {
    const r = frame.getBoundingClientRect();
    return [(ev.clientX - r.left) * frame.width / r.width, (ev.clientY - r.top) * frame.height / r.height];
  }

  function makeButton(i) {
    const b = document.createElement('button');
    b.type = 'button';
    b.className = 'light-handle';
    b.textContent = String(i);
    b.addEventListener('pointerdown', (ev) => {
      const h = handleAt(lights[i]);
      if (!h) return;
      ev.preventDefault();
      ev.stopPropagation();
      b.setPointerCapture(ev.pointerId);
      b.focus();
      drag = {i, pointer: ev.pointerId, from: imagePixel(ev), at: h.at, start: {...lights[i]}, farSide: h.away};
    });
    b.addEventListener('pointermove', (ev) => {
      if (!drag || drag.pointer !== ev.pointerId) return;
      const p = imagePixel(ev);
      moveTo(drag.i, drag.start, [drag.at[0] + p[0] - drag.from[0], drag.at[1] + p[1] - drag.from[1]], drag.farSide);
      place();
    });
    const end = (ev) => {
      if (!drag || drag.pointer !== ev.pointerId) return;
      drag = null;
      onDone();
    };
    b.addEventListener('pointerup', end);
    b.addEventListener('pointercancel', end);
    b.addEventListener('keydown', (ev) => {
      const d = {ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1]}[ev.key];
      if (!d) return;
      ev.preventDefault();
      const h = handleAt(lights[i]);
      if (!h) return;
      const step = ev.shiftKey ? 1 : kStep;
      moveTo(i, {...lights[i]}, [h.at[0] + d[0] * step, h.at[1] + d[1] * step], h.away);
      place();
      onDone();
    });
    return b;
  }

  // The handles where the lights are now (and the directional lights' lines), in CSS pixels over the canvas.
  function place() {
    if (buttons.length !== lights.length) {
      buttons = lights.map((_, i) => makeButton(i));
      layer.replaceChildren(...buttons);
    }
    const k = frame.clientWidth / frame.width;
    if (lines.width !== frame.clientWidth || lines.height !== frame.clientHeight) {  // a resize clears it too
      lines.width = frame.clientWidth;
      lines.height = frame.clientHeight;
    }
    const g = lines.getContext('2d');
    g.clearRect(0, 0, lines.width, lines.height);
    const {cx, cy, r} = ball();
    lights.forEach((l, i) => {
      const b = buttons[i], h = handleAt(l);
      b.hidden = !h;
      b.setAttribute('aria-label', label(i, l));
      b.title = label(i, l);
      if (!h) return;
      b.style.left = h.at[0] * k + 'px';
      b.style.top = h.at[1] * k + 'px';
      b.classList.toggle('away', h.away);
      b.classList.toggle('directional', (l.type || 'point') === 'directional');
      if ((l.type || 'point') === 'directional') {
        g.strokeStyle = 'rgba(255, 220, 120, 0.7)';
        g.setLineDash(h.away ? [4, 4] : []);
        g.beginPath();
        g.moveTo(cx * k, cy * k);
        g.lineTo(h.at[0] * k, h.at[1] * k);
        g.stroke();
        if (drag && drag.i === i || document.activeElement === b) {
          g.setLineDash([2, 6]);
          g.beginPath();
          g.arc(cx * k, cy * k, r * k, 0, 2 * Math.PI);
          g.stroke();
        }
      }
    });
  }

  return {
    // After each frame: the scene's lights (an edit made here and not yet drawn is kept).
    update() {
      let scene;
      try {
        scene = JSON.parse(phong.sceneJson());
      } catch (e) {
        return;
      }
      if (!drag) lights = (scene.lights || []).map((l) => ({...l}));
      place();
    },
  };
};
