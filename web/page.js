// The page's panel and views (docs/web.md): every control is an edit of the scene file by key path, made
// through window.phong (phong-api.js) like any script's; nothing here computes a colour.
'use strict';

(function () {
  const $ = (id) => document.getElementById(id);
  // Mesh files are parsed in a worker (parse-worker.js), so size costs memory, not time: the file is held by
  // the page, its module and the worker's module at once (docs/web.md, "Files").
  const kMaxDropBytes = 256 << 20;

  // The course scenes (scenes/course/README.md says what each shows) and a few meshes.
  const PRESETS = [
    {file: 'scenes/demo.json', name: 'Demo', caption: 'Flat, Gouraud and Phong shading of one coarse sphere; glossy plastic, matte, a tight highlight (M_sh = 200), two coloured point lights with attenuation.'},
    {file: 'scenes/course/terms-emission.json', name: 'Term: emission', caption: 'M_e alone: the sphere glows a flat orange whatever the light; the floor, with no emission, is black.'},
    {file: 'scenes/course/terms-global-ambient.json', name: 'Term: global ambient', caption: 'I_ga = G_a M_a alone: flat, the same everywhere, no shape and no attenuation.'},
    {file: 'scenes/course/terms-light-ambient.json', name: 'Term: light ambient', caption: 'I_la = L_a M_a alone: flat on each surface but multiplied by att, so the floor darkens away from the light.'},
    {file: 'scenes/course/terms-diffuse.json', name: 'Term: diffuse', caption: 'L_d M_d (N · L) alone: shape from the angle to the light, coloured by the material.'},
    {file: 'scenes/course/terms-specular.json', name: 'Term: specular', caption: 'L_s M_s (R · E)^M_sh alone: only the highlight, in the light\'s colour.'},
    {file: 'scenes/course/terms-all.json', name: 'All terms', caption: 'The sum of the five terms, clamped to [0, 1] once.'},
    {file: 'scenes/course/attenuation.json', name: 'Attenuation', caption: 'att = 1 / (k_c + k_l |LV| + k_q |LV|²): spheres at increasing distances from a point light above a floor.'},
    {file: 'scenes/course/shininess.json', name: 'Shininess', caption: 'M_sh, the exponent of (R · E): the highlight shrinks and sharpens as it grows.'},
    {file: 'scenes/course/phong-vs-blinn.json', name: 'Phong vs Blinn-Phong', caption: 'Phong (R · E) or Blinn-Phong (N · H): Blinn-Phong\'s highlight is larger at the same exponent.'},
    {file: 'scenes/course/shading.json', name: 'Flat, Gouraud, Phong', caption: 'A coarse and a fine sphere: Gouraud misses the coarse one\'s highlight (its vertices miss it), Phong finds it.'},
    {file: 'scenes/course/interpolation.json', name: 'Interpolation', caption: 'A floor at a grazing angle: linear interpolation in screen space smears the light pool, perspective-correct puts it under the light.'},
    {file: 'scenes/course/textures.json', name: 'Textures', caption: 'A checkerboard diffuse map on a floor, a sphere and a cube: nearest, bilinear and trilinear filtering.'},
    {mesh: 'meshes/suzanne.obj', name: 'Mesh: Suzanne (OBJ)', caption: 'Blender\'s Suzanne: framed and lit by a three-point rig, as `phong render suzanne.obj` does.'},
    {mesh: 'meshes/teapot.obj', name: 'Mesh: teapot (OBJ)', caption: 'The Newell teapot; its file has no normals, so they are generated (render.normals).'},
    {mesh: 'meshes/spot_triangulated.obj', name: 'Mesh: Spot (OBJ)', caption: 'Keenan Crane\'s Spot the cow.'},
    {mesh: 'meshes/Spider_binary.stl', name: 'Mesh: spider (STL)', caption: 'A binary STL: facet normals only.'},
    {mesh: 'meshes/cube_binary.ply', name: 'Mesh: cube (PLY)', caption: 'The smallest binary PLY: a cube.'},
  ];

  let view = 'image';
  let probe = null;           // the pixel explained, [x, y]
  const pending = new Map();  // edits not yet drawn: key → value (the latest per key)
  let scheduled = false;
  let ownEdit = false;        // the panel's own edit: no need to rebuild it
  let urlTimer = 0, explainTimer = 0;

  function status(text, error = false) {
    $('status').textContent = text;
    $('status').classList.toggle('error', error);
  }
  // The frame's size and time, and what loading the scene dropped or repaired (degenerate triangles...).
  function frameStatus() {
    const p = phong.pixels();
    const warnings = phong.warnings().trim().replace(/\n/g, '; ');
    if (p) status(`${p.width}×${p.height} · ${phong.frameMs().toFixed(1)} ms per frame (${phong.simd()})` + (warnings ? ' · ' + warnings : ''));
  }

  // ---- edits: coalesced to one frame per animation frame -------------------------------------------------

  function edit(key, value) {
    pending.set(key, value);
    if (!scheduled) {
      scheduled = true;
      requestAnimationFrame(flush);
    }
  }
  function flush() {
    scheduled = false;
    const edits = [...pending];
    pending.clear();
    ownEdit = true;
    try {
      for (const [key, value] of edits) phong.set(key, value);
      frameStatus();
    } catch (e) {
      status(e.message, true);
      buildPanel();  // back to what the scene holds
    } finally {
      ownEdit = false;
    }
  }

  // ---- the views ---------------------------------------------------------------------------------------

  function paint(id, image) {
    const c = $(id);
    c.width = image.width;
    c.height = image.height;
    c.getContext('2d').putImageData(image, 0, 0);
  }
  // Gouraud left of the wipe, Phong right of it, the frame's own size.
  let wiped = null;  // [gouraud, phong] ImageData of the scene as it is
  function paintWipe() {
    const [g, p] = wiped;
    const out = new ImageData(g.width, g.height);
    const split = Math.round(Number($('wipe').value) * g.width);
    for (let y = 0; y < g.height; ++y) {
      const row = y * g.width * 4;
      out.data.set(g.data.subarray(row, row + split * 4), row);
      out.data.set(p.data.subarray(row + split * 4, row + g.width * 4), row + split * 4);
    }
    for (let y = 0; y < g.height; ++y) out.data.set([255, 255, 255, 255], (y * g.width + Math.min(split, g.width - 1)) * 4);
    paint('frame', out);
  }
  function showView() {
    $('side-by-side').hidden = view !== 'shading';
    $('drop').hidden = view === 'shading';
    $('wipe').hidden = $('wipe-label').hidden = view !== 'wipe';
    try {
      if (view === 'shading') {
        for (const s of ['flat', 'gouraud', 'phong']) paint('side-' + s, phong.variant('shading', s));
      } else if (view === 'wipe') {
        wiped = [phong.variant('shading', 'gouraud'), phong.variant('shading', 'phong')];
        paintWipe();
      } else if (view !== 'image') {
        paint('frame', phong.term(view));
      }
    } catch (e) {
      status(e.message, true);
    }
  }

  // ---- explaining a pixel --------------------------------------------------------------------------------

  function explainAt(x, y) {
    probe = [x, y];
    $('probe-x').value = x;
    $('probe-y').value = y;
    let json;
    try {
      json = phong.explain(x, y);
    } catch (e) {
      $('explanation').textContent = e.message;
      drawVectors(null);
      return;
    }
    $('explanation').textContent = $('explain-json').checked ? JSON.stringify(json, null, 1) : phong.explainText(x, y);
    drawVectors(json);
  }

  // N, L, R (or H) and E at the point the model was evaluated at, projected onto the image.
  function drawVectors(e) {
    const v = $('vectors'), frame = $('frame');
    v.width = frame.width;
    v.height = frame.height;
    v.style.width = frame.clientWidth + 'px';
    v.style.height = frame.clientHeight + 'px';
    const g = v.getContext('2d');
    g.clearRect(0, 0, v.width, v.height);
    if (!e || e.background || !e.P || !e.N) return;
    const at = phong.project(e.P);
    if (!at) return;
    const eye = phong.camera().position;
    const scale = 0.2 * Math.hypot(eye[0] - e.P[0], eye[1] - e.P[1], eye[2] - e.P[2]);
    const arrow = (dir, colour, label) => {
      const tip = phong.project([e.P[0] + scale * dir[0], e.P[1] + scale * dir[1], e.P[2] + scale * dir[2]]);
      if (!tip) return;
      g.strokeStyle = g.fillStyle = colour;
      g.lineWidth = 2;
      g.beginPath();
      g.moveTo(at[0], at[1]);
      g.lineTo(tip[0], tip[1]);
      g.stroke();
      const a = Math.atan2(tip[1] - at[1], tip[0] - at[0]);
      g.beginPath();
      g.moveTo(tip[0], tip[1]);
      g.lineTo(tip[0] - 8 * Math.cos(a - 0.4), tip[1] - 8 * Math.sin(a - 0.4));
      g.lineTo(tip[0] - 8 * Math.cos(a + 0.4), tip[1] - 8 * Math.sin(a + 0.4));
      g.fill();
      g.font = '13px sans-serif';
      g.fillText(label, tip[0] + 4, tip[1] - 4);
    };
    arrow(e.N, '#ffffff', 'N');
    if (e.E) arrow(e.E, '#5ad1f0', 'E');
    (e.lights || []).forEach((l, i) => {
      const n = (e.lights.length > 1 ? String(i) : '');
      if (l.L) arrow(l.L, '#f0d25a', 'L' + n);
      if (l.R) arrow(l.R, '#f05ad8', 'R' + n);
      if (l.H) arrow(l.H, '#f05ad8', 'H' + n);
    });
  }

  function canvasPixel(ev) {
    const c = $('frame'), r = c.getBoundingClientRect();
    return [Math.min(c.width - 1, Math.max(0, Math.floor((ev.clientX - r.left) * c.width / r.width))),
            Math.min(c.height - 1, Math.max(0, Math.floor((ev.clientY - r.top) * c.height / r.height)))];
  }

  // Vectors for the panel's defaults.
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const norm = (a) => mul(a, 1 / Math.hypot(...a));
  const round = (a) => a.map((x) => Math.round(x * 1e4) / 1e4);

  // ---- the panel: built from the scene file ---------------------------------------------------------------

  let uid = 0;
  function row(parent, labelText, input, shown) {
    const r = document.createElement('div');
    r.className = 'row';
    const id = 'c' + ++uid;
    input.id = id;
    const label = document.createElement('label');
    label.htmlFor = id;
    label.textContent = labelText;
    r.append(label, input);
    r.append(shown || document.createElement('span'));
    parent.append(r);
    return r;
  }
  function fieldset(parent, title) {
    const f = document.createElement('fieldset');
    const l = document.createElement('legend');
    l.textContent = title;
    f.append(l);
    parent.append(f);
    return f;
  }
  function select(parent, label, key, options, value, onValue = (v) => edit(key, v)) {
    const s = document.createElement('select');
    for (const o of options) s.add(new Option(o, o, false, o === value));
    s.addEventListener('change', () => onValue(s.value));
    row(parent, label, s);
  }
  function checkbox(parent, label, key, value) {
    const c = document.createElement('input');
    c.type = 'checkbox';
    c.checked = value;
    c.addEventListener('change', () => edit(key, c.checked));
    row(parent, label, c);
  }
  function slider(parent, label, key, value, min, max, step, onValue = (v) => edit(key, v)) {
    const s = document.createElement('input');
    s.type = 'range';
    Object.assign(s, {min, max, step});
    s.value = value;
    const n = document.createElement('input');
    n.type = 'number';
    Object.assign(n, {min, step});
    n.value = value;
    n.setAttribute('aria-label', label + ' (number)');
    s.addEventListener('input', () => {
      n.value = s.value;
      onValue(Number(s.value));
    });
    n.addEventListener('change', () => {
      s.value = n.value;
      onValue(Number(n.value));
    });
    row(parent, label, s, n);
  }
  function number(parent, label, key, value, min, step) {
    const n = document.createElement('input');
    n.type = 'number';
    Object.assign(n, {min, step});
    n.value = value;
    n.addEventListener('change', () => edit(key, Number(n.value)));
    row(parent, label, n);
  }
  const toHex = (c) => '#' + c.map((x) => Math.round(Math.max(0, Math.min(1, x)) * 255).toString(16).padStart(2, '0')).join('');
  const fromHex = (h) => [1, 3, 5].map((i) => Math.round(parseInt(h.slice(i, i + 2), 16) / 255 * 1e4) / 1e4);
  function colour(parent, label, key, value) {
    const c = document.createElement('input');
    c.type = 'color';
    c.value = toHex(value);
    const shown = document.createElement('output');
    shown.textContent = value.map((x) => +x.toFixed(3)).join(' ');
    c.addEventListener('input', () => {
      const v = fromHex(c.value);
      shown.textContent = v.join(' ');
      edit(key, v);
    });
    row(parent, label, c, shown);
  }
  function vector(parent, label, key, value, range) {
    const v = value.slice();
    ['x', 'y', 'z'].forEach((axis, i) =>
      slider(parent, `${label} ${axis}`, key, v[i], -range, range, 0.05, (x) => {
        v[i] = x;
        edit(key, v.slice());
      }));
  }
  function button(parent, text, onClick) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = text;
    b.addEventListener('click', onClick);
    parent.append(b);
    return b;
  }
  const key = (name) => (/^[A-Za-z_][A-Za-z0-9_-]*$/.test(name) ? '.' + name : `[${JSON.stringify(name)}]`);

  function lightDefaults(type, old) {
    const l = {type, ambient: old.ambient || [0, 0, 0], diffuse: old.diffuse || [1, 1, 1], specular: old.specular || [1, 1, 1]};
    if (type === 'directional') l.direction = old.direction || [0, 0, -1];
    else {
      l.position = old.position || [0, 0, 5];
      for (const k of ['constantAttenuation', 'linearAttenuation', 'quadraticAttenuation']) if (k in old) l[k] = old[k];
    }
    if (type === 'spot') {
      l.spotDirection = old.spotDirection || mul(norm(l.position), -1);
      l.spotCutoff = old.spotCutoff ?? 30;
      l.spotExponent = old.spotExponent ?? 0;
    }
    return l;
  }

  function buildPanel() {
    const form = $('controls');
    form.replaceChildren();
    let scene;
    try {
      scene = JSON.parse(phong.sceneJson());
    } catch (e) {
      return;
    }
    const render = scene.render || {};
    const r = fieldset(form, 'Rendering');
    select(r, 'Shading', 'shading', ['flat', 'gouraud', 'phong'], render.shading || 'phong');
    // The models as the library lists them (phong/lighting_models.h); another model shows its own parameters
    // in the materials below, so the panel is built again.
    const models = phong.lightingModels();
    select(r, 'Lighting model', 'lighting', models.map((m) => m.name), render.lighting || 'phong', (v) => {
      edit('lighting', v);
      requestAnimationFrame(() => requestAnimationFrame(buildPanel));
    });
    select(r, 'Interpolation', 'interpolation', ['perspective', 'screen'], render.interpolation || 'perspective');
    select(r, 'Viewer', 'viewer', ['local', 'infinite'], render.viewer || 'local');
    select(r, 'Normals', 'normals', ['auto', 'file', 'average', 'area', 'angle'], render.normals || 'auto');
    checkbox(r, 'Normalise N_X', 'normalize', render.normalize ?? true);
    select(r, 'Culling', 'cull', ['back', 'front', 'none'], render.cull || 'back');
    checkbox(r, 'Two-sided', 'twoSided', render.twoSided ?? false);
    select(r, 'Samples', 'render.samples', ['1', '2', '4', '8', '16'], String(render.samples || 1));
    const overrides = (scene.objects || []).filter((o) => o && o.shading).length;
    if (overrides) {
      const p = document.createElement('p');
      p.className = 'hint';
      p.textContent = `${overrides} object(s) set their own shading; choosing one here applies it to every object.`;
      r.append(p);
    }

    const image = scene.image || {};
    const im = fieldset(form, 'Image');
    number(im, 'Width', 'width', image.width || 640, 1, 1);
    number(im, 'Height', 'height', image.height || 480, 1, 1);
    colour(im, 'Background', 'image.background', image.background || [0, 0, 0]);
    colour(im, 'Global ambient G_a', 'globalAmbient', scene.globalAmbient || [0.2, 0.2, 0.2]);

    const cam = fieldset(form, 'Camera');
    const camera = phong.camera();
    slider(cam, 'Field of view', 'camera.fovy', camera.fovy, 5, 120, 1, (v) => {
      if (!phong.hasCamera()) phong.set('camera', phong.camera());
      edit('camera.fovy', v);
    });
    const hint = document.createElement('p');
    hint.className = 'hint';
    hint.textContent = 'Drag the image to orbit, shift-drag to pan, wheel to zoom; two fingers pinch to zoom and pan (or focus it: arrow keys, + and −). Drag the numbered handles to move the lights (or focus one: arrow keys).';
    cam.append(hint);

    const lights = scene.lights || [];
    lights.forEach((l, i) => {
      const f = fieldset(form, `Light ${i}`);
      const base = `lights[${i}]`;
      const type = l.type || 'point';
      const s = document.createElement('select');
      for (const t of ['point', 'directional', 'spot']) s.add(new Option(t, t, false, t === type));
      s.addEventListener('change', () => {
        edit(base, lightDefaults(s.value, l));
        requestAnimationFrame(() => requestAnimationFrame(buildPanel));
      });
      row(f, 'Type', s);
      if (type === 'directional') vector(f, 'Direction', base + '.direction', l.direction || [0, 0, -1], 2);
      else vector(f, 'Position', base + '.position', l.position || [0, 0, 0], 12);
      colour(f, 'Ambient L_a', base + '.ambient', l.ambient || [0, 0, 0]);
      colour(f, 'Diffuse L_d', base + '.diffuse', l.diffuse || [1, 1, 1]);
      colour(f, 'Specular L_s', base + '.specular', l.specular || [1, 1, 1]);
      if (type !== 'directional') {
        number(f, 'k_c', base + '.constantAttenuation', l.constantAttenuation ?? 1, 0, 0.01);
        number(f, 'k_l', base + '.linearAttenuation', l.linearAttenuation ?? 0, 0, 0.01);
        number(f, 'k_q', base + '.quadraticAttenuation', l.quadraticAttenuation ?? 0, 0, 0.001);
      }
      if (type === 'spot') {
        vector(f, 'Spot direction', base + '.spotDirection', l.spotDirection || [0, 0, -1], 2);
        slider(f, 'Spot cutoff', base + '.spotCutoff', l.spotCutoff ?? 180, 0, 90, 1);
        slider(f, 'Spot exponent', base + '.spotExponent', l.spotExponent ?? 0, 0, 128, 1);
      }
      const b = document.createElement('div');
      b.className = 'buttons';
      button(b, `Remove light ${i}`, () => {
        edit('lights', lights.filter((_, j) => j !== i));
        requestAnimationFrame(() => requestAnimationFrame(buildPanel));
      });
      f.append(b);
    });
    const lb = document.createElement('div');
    lb.className = 'buttons';
    if (!lights.length) {
      const p = document.createElement('p');
      p.className = 'hint';
      p.textContent = 'No lights: one white point light at the eye.';
      form.append(p);
    }
    button(lb, 'Add a light', () => {
      edit('lights', [...lights, {type: 'point', position: round(add(camera.position, [1, 1, 0]))}]);
      requestAnimationFrame(() => requestAnimationFrame(buildPanel));
    });
    form.append(lb);

    for (const [name, m] of Object.entries(scene.materials || {})) {
      const f = fieldset(form, `Material “${name}”`);
      const base = 'materials' + key(name);
      colour(f, 'Ambient M_a', base + '.ambient', m.ambient || [0.2, 0.2, 0.2]);
      colour(f, 'Diffuse M_d', base + '.diffuse', m.diffuse || [0.8, 0.8, 0.8]);
      colour(f, 'Specular M_s', base + '.specular', m.specular || [0, 0, 0]);
      colour(f, 'Emission M_e', base + '.emission', m.emission || [0, 0, 0]);
      slider(f, 'Shininess M_sh', base + '.shininess', m.shininess ?? 0, 0, 256, 1);
      // The parameters of the models the scene draws with (render.lighting and the objects' own), each over
      // its range, at the model's default where the material does not set it.
      const used = new Set([render.lighting || 'phong', ...(scene.objects || []).map((o) => o && o.lighting).filter(Boolean)]);
      const shown = new Set();
      for (const model of models.filter((x) => used.has(x.name)))
        for (const p of model.parameters) {
          if (shown.has(p.name)) continue;
          shown.add(p.name);
          const step = p.integer ? 1 : (p.max - p.min) / 200;
          slider(f, p.name, base + '.' + p.name, m[p.name] ?? p.default, p.min, p.max, step);
        }
    }
  }

  // ---- loading: presets, the URL, dropped files ------------------------------------------------------------

  function base64url(text) {
    const bytes = new TextEncoder().encode(text);
    let s = '';
    for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  }
  function fromBase64url(b) {
    const s = atob(b.replace(/-/g, '+').replace(/_/g, '/'));
    return new TextDecoder().decode(Uint8Array.from(s, (c) => c.charCodeAt(0)));
  }
  function shareLink() {
    return location.href.split('#')[0] + '#scene=' + base64url(phong.sceneJson());
  }
  function updateUrl() {
    clearTimeout(urlTimer);
    urlTimer = setTimeout(() => history.replaceState(null, '', shareLink()), 300);
  }

  async function loadPreset(p) {
    $('caption').textContent = p.caption;
    status('loading ' + (p.file || p.mesh) + '…');
    try {
      if (p.file) {
        const response = await fetch(p.file);
        if (!response.ok) throw new Error(`${p.file}: ${response.status} ${response.statusText}`);
        await phong.loadScene(await response.text(), '/' + p.file);
      } else {
        const response = await fetch(p.mesh);
        if (!response.ok) throw new Error(`${p.mesh}: ${response.status} ${response.statusText} (make web copies the meshes from ../shared/data)`);
        const path = '/' + p.mesh;
        await phong.addFile(path, new Uint8Array(await response.arrayBuffer()));
        const scenePath = path.replace(/\.[^.]*$/, '.json');
        await phong.loadScene(await phong.meshSceneJson(path, scenePath), scenePath);
      }
      frameStatus();
    } catch (e) {
      status(e.message, true);
    }
  }

  async function loadFiles(files) {
    files = [...files];
    const big = files.find((f) => f.size > kMaxDropBytes);
    if (big) {
      status(`${big.name}: ${(big.size / 1048576).toFixed(1)} MB; the page reads files up to ${kMaxDropBytes >> 20} MB (phong render reads any size)`, true);
      return;
    }
    try {
      for (const f of files) await phong.addFile('/drop/' + f.name, new Uint8Array(await f.arrayBuffer()));
      const scene = files.find((f) => /\.json$/i.test(f.name));
      const mesh = files.find((f) => /\.(obj|ply|stl|gltf|glb|off|fbx|dae|3ds)$/i.test(f.name));
      if (scene) {
        status(`parsing ${scene.name}…`);
        await phong.loadScene(await scene.text(), '/drop/' + scene.name);
        $('caption').textContent = scene.name;
      } else if (mesh) {
        const path = '/drop/' + mesh.name;
        status(`parsing ${mesh.name}…`);
        const scenePath = path.replace(/\.[^.]*$/, '.json');
        const json = await phong.meshSceneJson(path, scenePath);  // in the worker: the page draws on meanwhile
        status(`drawing ${mesh.name}…`);
        await phong.loadScene(json, scenePath);
        $('caption').textContent = mesh.name;
      } else {
        throw new Error('not a scene (.json) or mesh file (OBJ, PLY, STL): ' + files.map((f) => f.name).join(', '));
      }
      frameStatus();
    } catch (e) {
      status(e.message + ' (the scene shown is unchanged)', true);
    }
  }

  function download(bytes, name, type) {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([bytes], {type}));
    a.download = name;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  }
  function baseName() {
    const p = phong.scenePath();
    return p.slice(p.lastIndexOf('/') + 1).replace(/\.[^.]*$/, '') || 'scene';
  }

  // ---- wiring ----------------------------------------------------------------------------------------------

  let handles = null;  // the lights' handles over the image (lights-drag.js)

  function start() {
    phong.attach($('frame'));
    handles = PhongPage.lightHandles({stage: $('drop'), frame: $('frame'), edit,
                                      onDone: () => requestAnimationFrame(() => requestAnimationFrame(buildPanel))});
    window.addEventListener('resize', () => handles.update());  // the image's CSS size may change
    for (const p of PRESETS) $('preset').add(new Option(p.name, p.name));
    $('preset').addEventListener('change', () => loadPreset(PRESETS.find((p) => p.name === $('preset').value)));
    $('view').addEventListener('change', () => {
      view = $('view').value;
      if (view === 'image') phong.attach($('frame'));  // the beauty frame again
      showView();
    });
    $('wipe').addEventListener('input', () => wiped && paintWipe());
    phong.on('frame', (f) => {
      // A small image is shown enlarged by a whole factor, its pixels sharp (style.css: pixelated).
      const k = Math.max(1, Math.floor(Math.min(960, $('viewport').clientWidth) / f.width));
      $('frame').style.width = f.width * k + 'px';
      if (view !== 'image') showView();
      handles.update();
      if (probe) {
        clearTimeout(explainTimer);
        explainTimer = setTimeout(() => probe && explainAt(...probe), 150);
      }
      updateUrl();
    });
    phong.on('scene', (d) => {
      if (!ownEdit) buildPanel();
      if (d.path) {
        probe = null;
        $('explanation').textContent = '';
        drawVectors(null);
      }
    });

    const frame = $('frame');
    const camera = PhongPage.cameraControls({frame, edit, status, onTap: (ev) => explainAt(...canvasPixel(ev))});
    frame.addEventListener('keydown', (ev) => {
      if (camera.onKey(ev)) return;
      if (ev.key === 'Enter' && probe) {
        explainAt(...probe);
        ev.preventDefault();
      }
    });
    $('probe').addEventListener('submit', (e) => {
      e.preventDefault();
      explainAt(Number($('probe-x').value), Number($('probe-y').value));
    });
    $('explain-json').addEventListener('change', () => probe && explainAt(...probe));

    const drop = document.body;
    drop.addEventListener('dragover', (e) => {
      e.preventDefault();
      $('drop').classList.add('dragging');
    });
    drop.addEventListener('dragleave', () => $('drop').classList.remove('dragging'));
    drop.addEventListener('drop', (e) => {
      e.preventDefault();
      $('drop').classList.remove('dragging');
      loadFiles(e.dataTransfer.files);
    });
    $('open').addEventListener('click', () => $('file').click());
    $('file').addEventListener('change', () => loadFiles($('file').files));
    $('download-png').addEventListener('click', () => download(phong.png(), baseName() + '.png', 'image/png'));
    $('download-scene').addEventListener('click', () => download(phong.sceneJson(), baseName() + '.json', 'application/json'));
    $('copy-link').addEventListener('click', async () => {
      try {
        await navigator.clipboard.writeText(shareLink());
        status('link copied');
      } catch (e) {
        history.replaceState(null, '', shareLink());
        status('the link is in the address bar');
      }
    });
  }

  async function initialScene() {
    const m = /#scene=([A-Za-z0-9_-]+)/.exec(location.hash);
    if (m) {
      try {
        $('caption').textContent = 'A scene from the link.';
        await phong.loadScene(fromBase64url(m[1]));
        frameStatus();
        return;
      } catch (e) {
        status('the link\'s scene: ' + e.message, true);
      }
    }
    await loadPreset(PRESETS[0]);
  }

  start();
  phong.ready = phong.started.then(initialScene);
})();
