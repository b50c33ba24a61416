// window.phong: the page's scriptable side (docs/web.md, "Scripting"), for tests and for teachers' own
// pages. It owns the WebAssembly session (web/phong_web.cpp) and the canvas it draws into; the panel
// (page.js) is a client of these calls like any other script.
//
//   phong.ready              a Promise, resolved once the module runs and the first scene is drawn
//   phong.loadScene(json)    takes a scene file's text, checked in the worker first; a Promise resolved after
//                            its first frame (rejected with the parser's message, the current scene kept)
//   phong.sceneJson()        the scene file's text as edited
//   phong.pixels()           the last frame: {width, height, data} with RGBA bytes, row 0 at the top
//   phong.explain(x, y)      the object of `phong explain --json` for pixel (x, y)
//   phong.set(key, value)    one edit by the key paths of `phong compare --vary` (phong/scene_edit.h),
//                            drawn at once; throws with the parser's message (the scene unchanged)
//   phong.lightingModels()   the lighting models the library lists, with their parameters' ranges
//
// Everything is drawn by the library exactly as `phong render --simd scalar` draws it (tests/web/).
'use strict';

(function () {
  const kSceneFile = '/scene.json';  // where a scene given as text lives in the module's file system
  // The page's limit on a scene file's text (docs/web.md, "Limits"), in characters: the address holds the scene
  // (#scene=, base64: 4/3 of it; Chromium takes addresses up to 2 MB), the panel and every edit read all of it.
  const kMaxSceneChars = 1 << 20;

  let core = null;     // the module (createPhongCore)
  let session = null;  // its Session
  let canvas = null;
  let frame = null;    // the last frame's size; its pixels are the session's (rgba())
  let frameMs = 0;     // how long its render() took
  const listeners = {scene: [], frame: []};

  function emit(what, detail) {
    for (const f of listeners[what]) f(detail);
  }

  // ---- files a scene names: fetched beside the page, written into the module's file system ----------------

  function dirname(p) {
    const i = p.lastIndexOf('/');
    return i <= 0 ? '/' : p.slice(0, i);
  }
  function resolve(base, rel) {  // rel against the folder `base`, both absolute in the module's FS
    const parts = (rel.startsWith('/') ? rel : base + '/' + rel).split('/');
    const out = [];
    for (const part of parts) {
      if (part === '' || part === '.') continue;
      if (part === '..') out.pop();
      else out.push(part);
    }
    return '/' + out.join('/');
  }
  function exists(path) {
    try {
      core.FS.stat(path);
      return true;
    } catch (e) {
      return false;
    }
  }
  function writeFile(path, bytes) {
    core.FS.mkdirTree(dirname(path));
    core.FS.writeFile(path, bytes);
    forget(path);  // new bytes: parsed again when named, here and in the worker (which may hold a copy the page does not)
  }

  // ---- mesh files: parsed in the worker (parse-worker.js), preloaded here --------------------------------

  const preloaded = new Set();  // mesh paths whose MeshFile the worker has given (phong/mesh_io.h); it keeps them too
  let worker = null;
  const jobs = new Map();       // id → {resolve, reject}
  let nextJob = 0;

  function parser() {
    if (!worker) {
      worker = new Worker('parse-worker.js?module=' + encodeURIComponent(moduleScript()));
      worker.onmessage = (ev) => {
        const {id, error, broken} = ev.data;
        const job = jobs.get(id);
        jobs.delete(id);
        if (job) error !== undefined ? job.reject(new Error(error)) : job.resolve(ev.data);
        // A worker whose module broke (out of memory) is replaced for the next file; the jobs it still had
        // are refused with the reason rather than left waiting for it.
        if (broken) stopParser(error !== undefined ? error : 'the parser stopped');
      };
      worker.onerror = (ev) => {
        ev.preventDefault();
        const message = ev.message || 'the parser stopped';
        stopParser(message);
      };
    }
    return worker;
  }
  function stopParser(message) {
    if (worker) worker.terminate();
    worker = null;
    preloaded.clear();  // the next worker holds none of the old one's meshes: they are sent to it again
    if (message) {
      for (const job of jobs.values()) job.reject(new Error(message));
      jobs.clear();
    }
  }
  function forget(path) {  // here and in the worker
    core.forgetPreloadedMeshFile(path);
    preloaded.delete(path);
    if (worker) worker.postMessage({forget: path});
  }
  function job(message, transfer) {
    const id = ++nextJob;
    return new Promise((resolve, reject) => {
      jobs.set(id, {resolve, reject});
      parser().postMessage({...message, id}, transfer);
    });
  }
  function pathsIn(folder, keep = () => true) {  // the regular files of a folder of the module's FS
    if (!exists(folder)) return [];
    return core.FS.readdir(folder).filter((n) => n !== '.' && n !== '..' && keep(n))
      .map((n) => resolve(folder, n)).filter((p) => core.FS.isFile(core.FS.stat(p).mode));
  }
  function copies(paths) {  // [{path, bytes}] of those that exist, to be sent (transferred) to the worker
    return [...paths].filter(exists).map((p) => ({path: p, bytes: core.FS.readFile(p)}));
  }
  function isImage(name) {
    return /\.(png|jpe?g|tga|bmp)$/i.test(name);
  }

  // Parses the mesh file at `path` (in the module's file system) in the worker and preloads it, so that the
  // scenes naming it read it without parsing here. Rejected with the library's message (nothing preloaded).
  // The files beside it that are not images go with it (an OBJ reads its MTL files). With `scenePath`, resolves
  // to the text of the mesh's own scene (meshSceneJson), made in the worker too; else to null.
  async function prepareMesh(path, scenePath = '') {
    if (!exists(path) || core.FS.isDir(core.FS.stat(path).mode)) return null;
    if (preloaded.has(path) && !scenePath) return null;
    const files = copies(pathsIn(dirname(path), (n) => !isImage(n)));
    const answer = await job({path, files, scenePath}, files.map((f) => f.bytes.buffer));
    check(core.preloadMeshFile(path, answer.bytes));
    preloaded.add(path);
    return answer.sceneJson ?? null;
  }

  // PNG and JPEG are decoded by the browser (web/browser_images.cpp): the pixels as the file stores them,
  // without colour management or premultiplied alpha. A 2D canvas stores premultiplied colour, so reading a
  // texel of alpha a < 255 back from one rounds its colour (c·a/255 rounded, then divided again: alpha 3 turns
  // 200 into 170, alpha 0 any colour into 0); a WebGL texture keeps the bytes as uploaded, so the image goes
  // through one and is read back from a framebuffer (docs/web.md, "Textures with transparent texels").
  let gl = null;  // a WebGL 2 context kept for decoding, or false where there is none
  function readThroughWebGl(bitmap) {
    if (gl === null) gl = new OffscreenCanvas(1, 1).getContext('webgl2', {premultipliedAlpha: false}) || false;
    if (!gl || gl.isContextLost() || Math.max(bitmap.width, bitmap.height) > gl.getParameter(gl.MAX_TEXTURE_SIZE)) return null;
    const texture = gl.createTexture(), framebuffer = gl.createFramebuffer();
    try {
      gl.bindTexture(gl.TEXTURE_2D, texture);
      gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
      gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
      gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, bitmap);
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
      if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) return null;
      const rgba = new Uint8Array(bitmap.width * bitmap.height * 4);
      gl.pixelStorei(gl.PACK_ALIGNMENT, 1);
      // Row 0 of the framebuffer is the texture's first row, which is the image's top row (no flip on upload).
      gl.readPixels(0, 0, bitmap.width, bitmap.height, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
      return gl.getError() === gl.NO_ERROR ? rgba : null;
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.deleteFramebuffer(framebuffer);
      gl.deleteTexture(texture);
    }
  }
  function readThroughCanvas(bitmap) {  // where there is no WebGL 2: exact for opaque texels
    const c = new OffscreenCanvas(bitmap.width, bitmap.height);
    const g = c.getContext('2d', {colorSpace: 'srgb'});
    g.drawImage(bitmap, 0, 0);
    return new Uint8Array(g.getImageData(0, 0, bitmap.width, bitmap.height).data.buffer);
  }
  async function registerImage(bytes, name) {
    if (!(bytes[0] === 0x89 && bytes[1] === 0x50) && !(bytes[0] === 0xff && bytes[1] === 0xd8)) return;
    const bitmap = await createImageBitmap(new Blob([bytes]), {colorSpaceConversion: 'none', premultiplyAlpha: 'none'});
    const rgba = readThroughWebGl(bitmap) || readThroughCanvas(bitmap);
    core.registerImage(bytes, bitmap.width, bitmap.height, rgba);
    bitmap.close();
  }

  // Fetches `path` (absolute in the FS = the same path under the page's folder) unless it is there already.
  async function provide(path) {
    if (exists(path)) return core.FS.readFile(path);
    let response;
    try {
      response = await fetch(new URL(path.slice(1), document.baseURI));
    } catch (e) {
      return null;
    }
    if (!response.ok) return null;  // the library reports the missing file, with its JSON path
    const bytes = new Uint8Array(await response.arrayBuffer());
    writeFile(path, bytes);
    return bytes;
  }

  async function provideImage(path) {
    const bytes = await provide(path);
    if (bytes) await registerImage(bytes, path).catch(() => {});  // undecodable: the library says so
  }

  // A scene file checked in the worker before the page parses it (parse-worker.js; docs/web.md, "Files"): the
  // worker parses it as the page would, with the files it reads — the mesh files, the MTL files and images
  // beside them (an OBJ names its MTL files, an MTL its maps), the maps the scene names (images too: the worker
  // opens them, though only the page decodes them) — and sends the mesh files that are not preloaded here,
  // which are then preloaded. Rejected with the library's message: the page has not parsed the scene.
  async function checkScene(jsonText, path, meshes, maps) {
    const paths = new Set([...meshes, ...maps]);
    for (const m of meshes) for (const p of pathsIn(dirname(m), (n) => /\.mtl$/i.test(n) || isImage(n))) paths.add(p);
    const files = copies(paths);
    const needed = [...meshes].filter((m) => !preloaded.has(m));
    const answer = await job({scene: jsonText, path, files, meshes: needed}, files.map((f) => f.bytes.buffer));
    for (const m of answer.meshes) {
      check(core.preloadMeshFile(m.path, m.bytes));
      preloaded.add(m.path);
    }
  }

  // The mesh files and images a scene file names (and an OBJ's MTL and its maps), relative to `scenePath`,
  // fetched from beside the page unless they are here: their paths {meshes, maps}. The names are
  // read from the text in the worker (parse-worker.js, namedFiles): the page's thread does not read the text of
  // a scene before the worker has accepted it.
  async function provideFiles(jsonText, scenePath) {
    const base = dirname(scenePath);
    const meshes = new Set(), maps = new Set();
    const names = await job({names: jsonText}, []);
    const pending = [];
    for (const map of names.maps) {
      maps.add(resolve(base, map));
      pending.push(provideImage(resolve(base, map)));
    }
    for (const name of names.meshes) {
      const meshPath = resolve(base, name);
      if (meshes.has(meshPath)) continue;
      meshes.add(meshPath);
      // A file fetched from beside the page brings its MTL files and their maps; one given to the page (dropped)
      // came with them, and is not searched here (a large OBJ's text would hold the page).
      const given = exists(meshPath);
      pending.push(provide(meshPath).then(async (bytes) => {
        if (bytes && !given && /\.obj$/i.test(meshPath)) await provideObjLibraries(bytes, meshPath, maps);
      }));
    }
    await Promise.all(pending);
    return {meshes, maps};
  }

  // An OBJ fetched from beside the page: its MTL files and their maps fetched too (and added to `files`, the
  // files the worker is to have).
  async function provideObjLibraries(bytes, objPath, files) {
    const text = new TextDecoder().decode(bytes);
    const libraries = [...text.matchAll(/^\s*mtllib\s+(.+?)\s*$/gm)].map((m) => resolve(dirname(objPath), m[1]));
    for (const lib of libraries) {
      const mtl = await provide(lib);
      if (!mtl) continue;
      files.add(lib);
      const named = [...new TextDecoder().decode(mtl).matchAll(/^\s*map_K[ads]\s+(?:-\S+\s+\S+\s+)*(.+?)\s*$/gm)];
      for (const m of named) files.add(resolve(dirname(lib), m[1]));
      await Promise.all(named.map((m) => provideImage(resolve(dirname(lib), m[1]))));
    }
  }

  // ---- drawing ---------------------------------------------------------------------------------------------

  function check(error) {
    if (error) throw new Error(error);
  }

  // Renders the scene and puts the frame on the canvas.
  function draw() {
    const t0 = performance.now();
    check(session.render());
    frameMs = performance.now() - t0;
    const w = session.width(), h = session.height();
    // The module's memory, not a copy: valid until the next call into it (memory may grow).
    const rgba = session.rgba();
    const image = new ImageData(new Uint8ClampedArray(rgba.buffer, rgba.byteOffset, rgba.length), w, h);
    if (canvas) {
      if (canvas.width !== w || canvas.height !== h) {
        canvas.width = w;
        canvas.height = h;
      }
      canvas.getContext('2d').putImageData(image, 0, 0);
    }
    frame = {width: w, height: h};
    emit('frame', {width: w, height: h, ms: frameMs});
  }

  function nextFrame() {
    return new Promise((resolve) => requestAnimationFrame(() => resolve()));
  }

  // ---- the API ---------------------------------------------------------------------------------------------

  async function loadScene(jsonText, path = kSceneFile) {
    await phong.started;
    if (jsonText.length > kMaxSceneChars)
      throw new Error(`${path}: ${(jsonText.length / 1048576).toFixed(1)} MB; the page reads scene files up to ` +
                      `${kMaxSceneChars >> 20} MB (the page's limit: its address holds the scene; phong render reads any size)`);
    const {meshes, maps} = await provideFiles(jsonText, path);
    await checkScene(jsonText, path, meshes, maps);  // in the worker: the page draws on meanwhile
    check(session.load(jsonText, path));
    // The preloaded mesh files the scene no longer names are let go (a scene naming one again has it parsed again).
    for (const p of [...preloaded]) if (!meshes.has(p)) forget(p);
    draw();
    emit('scene', {path});
    await nextFrame();  // painted
  }

  function set(keyPath, value) {
    check(session.set(keyPath, typeof value === 'string' ? value : JSON.stringify(value)));
    draw();
    emit('scene', {key: keyPath});
  }

  function pixels() {
    if (!frame) return null;
    return {width: frame.width, height: frame.height, data: new Uint8ClampedArray(session.rgba())};  // a copy
  }

  function explain(x, y) {
    const result = JSON.parse(session.explainJson(x, y));
    if (result.error) throw new Error(result.error);
    return result;
  }

  const phong = {
    ready: null,
    started: null,
    loadScene,
    sceneJson: () => session.json(),
    pixels,
    explain,
    set,
    // For the panel (page.js) and teachers' pages: the same session, a little further.
    explainText: (x, y) => session.explainText(x, y),
    scenePath: () => session.path(),
    camera: () => JSON.parse(session.cameraJson()),
    hasCamera: () => session.hasCamera(),
    project: (p) => JSON.parse(session.project(p[0], p[1], p[2])),
    // The world point under image pixel `px` ([x, y], continuous) at the depth of world point `at` (on the
    // plane through it parallel to the image plane), or null when `at` is behind the eye.
    unproject: (px, at) => JSON.parse(session.unproject(px[0], px[1], at[0], at[1], at[2])),
    warnings: () => session.warnings(),
    frameMs: () => frameMs,
    simd: () => core.simdTarget(),  // "simd128" or "scalar": the module's SIMD target
    // The lighting models as the library lists them: [{name, title, diffuse, specular, parameters: [{name,
    // default, min, max, integer, meaning}], quantities: [{name, formula}]}].
    lightingModels: () => JSON.parse(core.lightingModelsJson()),
    // One more edit, drawn without keeping it (flat | Gouraud | Phong side by side): ImageData.
    variant(keyPath, value) {
      check(session.renderVariant(keyPath, typeof value === 'string' ? value : JSON.stringify(value)));
      return new ImageData(new Uint8ClampedArray(session.variantRgba()), session.width(), session.height());
    },
    // A term or geometry image (phong/aov.h names: ambient, diffuse, specular, emission, normal, depth): ImageData.
    term(name) {
      check(session.renderTerm(name));
      return new ImageData(new Uint8ClampedArray(session.variantRgba()), session.width(), session.height());
    },
    // The last frame as the PNG file `phong render -o` writes.
    png: () => new Uint8Array(session.png()),
    // Writes files (a dropped mesh, an image) into the module's file system; images are decoded.
    async addFile(path, bytes) {
      await phong.started;
      writeFile(path, bytes);
      await registerImage(bytes, path).catch(() => {});
    },
    // A scene file's text for a mesh file already in the file system (framed, three-point lit, its own
    // materials: what `phong render mesh.obj` draws); the mesh parsed in the worker. A Promise; rejected with
    // the library's message.
    async meshSceneJson(meshPath, savePath) {
      if (!preloaded.has(meshPath)) {
        const json = await prepareMesh(meshPath, savePath);
        if (json !== null) return json;  // else no such file: the library says so below
      }
      const out = JSON.parse(session.meshSceneJson(meshPath, savePath));
      if (out.error) throw new Error(out.error);
      return out.json;
    },
    on(what, f) {
      listeners[what].push(f);
    },
    attach(c) {
      canvas = c;
      if (frame) {
        c.width = frame.width;
        c.height = frame.height;
        const rgba = session.rgba();
        c.getContext('2d').putImageData(new ImageData(new Uint8ClampedArray(rgba.buffer, rgba.byteOffset, rgba.length),
                                                      frame.width, frame.height), 0, 0);
      }
    },
  };

  // The module: phong-core.js (the simd128 target) where the browser compiles WebAssembly SIMD128, else
  // phong-core-scalar.js (the scalar target); `?simd=scalar` or `?simd=simd128` in the page's address chooses.
  // A module with SIMD128 instructions does not compile at all in a browser without them: this tiny one,
  // i8x16.popcnt(i8x16.splat(0)), tells.
  const kSimdProbe = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0,
                                     65, 0, 253, 15, 253, 98, 11]);
  function moduleScript() {
    const asked = new URLSearchParams(location.search).get('simd');
    const simd = asked ? asked !== 'scalar' : WebAssembly.validate(kSimdProbe);
    return simd ? 'phong-core.js' : 'phong-core-scalar.js';
  }
  function loadScript(src) {
    return new Promise((resolve, reject) => {
      const s = document.createElement('script');
      s.src = src;
      s.onload = resolve;
      s.onerror = () => reject(new Error(`${src} did not load (make web builds it)`));
      document.head.append(s);
    });
  }

  phong.started = loadScript(moduleScript()).then(() => createPhongCore()).then((M) => {
    core = M;
    session = new M.Session();
  });
  phong.ready = phong.started;  // page.js: and its first scene drawn
  window.phong = phong;
})();
