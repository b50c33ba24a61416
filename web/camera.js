// The camera moved on the image (docs/web.md, "Camera"): orbit, pan and zoom with the mouse, with touch and
// with the keyboard, all through Pointer Events (a mouse, a pen and each finger are pointers alike). Every
// move is an edit of `camera.position` (and `camera.target` for a pan) by key path.
//
//   one pointer dragged       orbit: 0.008 rad per CSS pixel, about the camera's up vector and its right axis
//   shift- or right-drag      pan: 0.002 of the eye's distance to the target per CSS pixel
//   two fingers               pinch: the eye's distance to the target × (the fingers' distance at the start /
//                             now), so halving it doubles the distance; their midpoint pans as a drag does
//   wheel, + and −            zoom: × exp(deltaY / 1000); × 0.9 and / 0.9
//   arrow keys                orbit by 0.09 rad
// A tap or click that does not move explains the pixel under it.
'use strict';

window.PhongPage = window.PhongPage || {};

PhongPage.cameraControls = function ({frame, edit, status, onTap}) {
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => mul(a, 1 / Math.hypot(...a));
  const round = (a) => a.map((x) => Math.round(x * 1e4) / 1e4);
  const kOrbit = 0.008, kPan = 0.002, kKeyOrbit = 0.09, kTapSlop = 4;

  // A scene without a camera is framed automatically: the first move writes that camera into the scene.
  function cameraForEditing() {
    try {
      const scene = JSON.parse(phong.sceneJson());
      if (scene.camera && (scene.camera.worldFromCamera || scene.camera.intrinsics)) {
        status('this camera is given as a pose: it is not orbited', true);
        return null;
      }
      if (!phong.hasCamera()) phong.set('camera', phong.camera());
      return phong.camera();
    } catch (e) {
      status(e.message, true);
      return null;
    }
  }

  // The eye turned about the target: `yaw` about the camera's up vector, `pitch` up or down (short of the pole).
  function orbited(cam, yaw, pitch) {
    const offset = sub(cam.position, cam.target), r = Math.hypot(...offset);
    const up = norm(cam.up);
    const h = dot(offset, up);
    let flat = sub(offset, mul(up, h));
    if (Math.hypot(...flat) < 1e-6 * r) flat = Math.abs(up[0]) < 0.9 ? cross(up, [1, 0, 0]) : cross(up, [0, 0, 1]);
    const back = norm(flat), right = cross(up, back);
    const phi = Math.max(-1.55, Math.min(1.55, Math.asin(Math.max(-1, Math.min(1, h / r))) + pitch));
    const horizontal = add(mul(back, Math.cos(yaw)), mul(right, Math.sin(yaw)));
    return add(cam.target, add(mul(horizontal, Math.cos(phi) * r), mul(up, Math.sin(phi) * r)));
  }
  // The camera moved sideways by (dx, dy) CSS pixels of a drag (the scene follows the pointer), and its
  // distance to the target multiplied by `factor`.
  function panned(cam, dx, dy, factor) {
    const offset = sub(cam.position, cam.target);
    const back = norm(offset), right = norm(cross(cam.up, back)), up = cross(back, right);
    const r = Math.hypot(...offset) * kPan;
    const target = add(cam.target, add(mul(right, -dx * r), mul(up, dy * r)));
    return {position: round(add(target, mul(offset, factor))), target: round(target)};
  }

  // ---- pointers: one drags (orbit or pan), two pinch ------------------------------------------------------
  const pointers = new Map();  // pointerId → {x, y} now
  let gesture = null;          // {kind: 'drag' | 'pinch' | 'done', ...}

  const distance = (a, b) => Math.hypot(a.x - b.x, a.y - b.y);
  const midpoint = (a, b) => ({x: (a.x + b.x) / 2, y: (a.y + b.y) / 2});

  function onPointerDown(ev) {
    frame.setPointerCapture(ev.pointerId);
    pointers.set(ev.pointerId, {x: ev.clientX, y: ev.clientY});
    if (pointers.size === 1) {
      gesture = {kind: 'drag', x: ev.clientX, y: ev.clientY, moved: false, pan: ev.shiftKey || ev.button === 2, cam: null};
    } else if (pointers.size === 2) {
      // A second finger: the drag the first began becomes a pinch, from the camera as the drag left it (its
      // last edit may not be drawn yet: edits are drawn once per animation frame).
      const [a, b] = [...pointers.values()];
      const cam = cameraForEditing();
      gesture = cam ? {kind: 'pinch', d0: Math.max(1, distance(a, b)), m0: midpoint(a, b), cam: {...cam, ...lastEdit}}
                    : {kind: 'done'};
    } else {
      gesture = {kind: 'done'};  // three fingers: nothing
    }
  }
  let lastEdit = null;  // the camera keys this gesture set last: {position[, target]}

  function onPointerMove(ev) {
    if (!pointers.has(ev.pointerId) || !gesture) return;
    pointers.set(ev.pointerId, {x: ev.clientX, y: ev.clientY});
    if (gesture.kind === 'drag') {
      const dx = ev.clientX - gesture.x, dy = ev.clientY - gesture.y;
      if (!gesture.moved && Math.hypot(dx, dy) < kTapSlop) return;
      if (!gesture.moved) {
        gesture.moved = true;
        gesture.cam = cameraForEditing();
      }
      const cam = gesture.cam;
      if (!cam) return;
      if (gesture.pan) {
        const p = panned(cam, dx, dy, 1);
        move(p.position, p.target);
      } else {
        move(round(orbited(cam, -dx * kOrbit, dy * kOrbit)), null);
      }
    } else if (gesture.kind === 'pinch') {
      const [a, b] = [...pointers.values()];
      const m = midpoint(a, b);
      const p = panned(gesture.cam, m.x - gesture.m0.x, m.y - gesture.m0.y, gesture.d0 / Math.max(1, distance(a, b)));
      move(p.position, p.target);
    }
  }
  function move(position, target) {
    edit('camera.position', position);
    if (target) edit('camera.target', target);
    lastEdit = target ? {position, target} : {position};
  }
  function onPointerUp(ev) {
    if (!pointers.has(ev.pointerId)) return;
    pointers.delete(ev.pointerId);
    if (gesture && gesture.kind === 'drag' && !gesture.moved && ev.type === 'pointerup') onTap(ev);
    // One finger lifted from a pinch: the other does nothing until it is lifted too.
    if (pointers.size) {
      gesture = {kind: 'done'};
    } else {
      gesture = null;
      lastEdit = null;
    }
  }

  function zoom(factor) {
    const cam = cameraForEditing();
    if (cam) edit('camera.position', round(add(cam.target, mul(sub(cam.position, cam.target), factor))));
  }
  function onKey(ev) {
    if (ev.key === '+' || ev.key === '=') zoom(0.9);
    else if (ev.key === '-') zoom(1 / 0.9);
    else if (ev.key.startsWith('Arrow')) {
      const cam = cameraForEditing();
      if (!cam) return;
      const yaw = ev.key === 'ArrowLeft' ? kKeyOrbit : ev.key === 'ArrowRight' ? -kKeyOrbit : 0;
      const pitch = ev.key === 'ArrowUp' ? kKeyOrbit : ev.key === 'ArrowDown' ? -kKeyOrbit : 0;
      edit('camera.position', round(orbited(cam, yaw, pitch)));
    } else return false;
    ev.preventDefault();
    return true;
  }

  frame.addEventListener('pointerdown', onPointerDown);
  frame.addEventListener('pointermove', onPointerMove);
  frame.addEventListener('pointerup', onPointerUp);
  frame.addEventListener('pointercancel', onPointerUp);
  frame.addEventListener('contextmenu', (e) => e.preventDefault());
  frame.addEventListener('wheel', (e) => {
    e.preventDefault();
    zoom(Math.exp(e.deltaY * 0.001));
  }, {passive: false});
  return {onKey};
};
