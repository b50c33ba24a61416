// The page's parser, off its thread (docs/web.md, "Files"): a Web Worker running a second instance of the same
// WebAssembly module (phong-core.js or phong-core-scalar.js, named in this script's address), so that a large or
// broken mesh file, or a hostile scene file, never holds the page. It reads a mesh file with the library's
// loadMeshFile and sends back the MeshFile as bytes (phong_web.cpp, parseMeshFile), which the page preloads;
// it parses a scene file as the page would (parseSceneFile: the page's limits, every primitive built, every
// mesh read), so that the page takes only a scene accepted here; or it sends the library's message.
//
//   in:  {id, path, files: [{path, bytes}], scenePath}   a mesh file and the files beside it (an OBJ's MTL);
//        scenePath: also the mesh's own scene (framed, lit), to be saved there ('' for none)
//   out: {id, bytes[, sceneJson]} or {id, error[, broken]}
//   in:  {id, scene: text, path, files, meshes: [path]}  a scene file, the files of its folders, and the mesh
//        files it names that the page has not preloaded
//   out: {id, meshes: [{path, bytes}]} or {id, error[, broken]}
//   in:  {id, names: text}                               a scene file's text: the files it names
//   out: {id, meshes: [name], maps: [name]}              as written in it (relative to the scene file)
//   in:  {forget: path}                                  the page let a preloaded mesh file go: so does this
'use strict';

const moduleScript = new URL(self.location.href).searchParams.get('module') || 'phong-core.js';
importScripts(moduleScript);
const core = createPhongCore().then((M) => {
  M.acceptUndecodedImages();  // PNG and JPEG are decoded by the page alone (browser_images.cpp)
  return M;
});

function dirname(p) {
  const i = p.lastIndexOf('/');
  return i <= 0 ? '/' : p.slice(0, i);
}

// The files a scene file names — objects[].mesh, and the maps of its materials — which the page fetches from
// beside it when it does not have them, before the scene is checked. Read here with the browser's JSON.parse,
// so that not even this touches a hostile text on the page's thread; it is not a parse of the scene (the
// library parses it, and reports what is wrong with it: nothing is named here for a text JSON.parse refuses).
const kMapKeys = ['diffuseMap', 'ambientMap', 'specularMap', 'emissionMap'];
function namedFiles(text) {
  const meshes = [], maps = [];
  let scene = null;
  try {
    scene = JSON.parse(text);
  } catch (e) {
    return {meshes, maps};
  }
  if (!scene || typeof scene !== 'object') return {meshes, maps};
  const materials = scene.materials && typeof scene.materials === 'object' ? Object.values(scene.materials) : [];
  for (const m of materials)
    for (const key of kMapKeys)
      if (m && typeof m[key] === 'string') maps.push(m[key]);
  for (const o of Array.isArray(scene.objects) ? scene.objects : [])
    if (o && typeof o.mesh === 'string') meshes.push(o.mesh);
  return {meshes, maps};
}

self.onmessage = async (ev) => {
  if (ev.data.names !== undefined) {
    self.postMessage({id: ev.data.id, ...namedFiles(ev.data.names)});
    return;
  }
  const {id, path, files, scenePath, scene, meshes} = ev.data;
  const M = await core;
  if (ev.data.forget !== undefined) {
    M.forgetPreloadedMeshFile(ev.data.forget);
    return;
  }
  try {
    for (const f of files) {
      M.FS.mkdirTree(dirname(f.path));
      M.FS.writeFile(f.path, f.bytes);
    }
    if (scene !== undefined) {
      const out = M.parseSceneFile(scene, path, meshes.join('\n'));
      if (out.error !== undefined) self.postMessage({id, error: out.error});
      else self.postMessage({id, meshes: out.meshes}, out.meshes.map((m) => m.bytes.buffer));
      return;
    }
    const out = M.parseMeshFile(path, scenePath || '');
    if (out.error !== undefined) self.postMessage({id, error: out.error});
    else self.postMessage({id, bytes: out.bytes, sceneJson: out.sceneJson}, [out.bytes.buffer]);
  } catch (e) {
    // An abort of the module (out of memory) leaves it unusable: the page starts another worker.
    self.postMessage({id, error: `${path}: ${e && e.message || e}`, broken: e instanceof WebAssembly.RuntimeError});
  } finally {
    for (const f of files || []) {
      try {
        M.FS.unlink(f.path);
      } catch (e) {
        // already gone
      }
    }
  }
};
