// The page's mesh parser, off its thread (docs/web.md, "Files"): a Web Worker running a second instance of the
// same WebAssembly module (phong-core.js or phong-core-scalar.js, named in this script's address), so that a
// large or broken mesh file never holds the page. It reads the file with the library's loadMeshFile and sends
// back the MeshFile as bytes (phong_web.cpp, parseMeshFile), which the page preloads; or the library's message.
//
//   in:  {id, path, files: [{path, bytes}], scenePath}   the mesh file and the files beside it (an OBJ's MTL);
//        scenePath: also the mesh's own scene (framed, lit), to be saved there ('' for none)
//   out: {id, bytes[, sceneJson]} or {id, error[, broken]}
'use strict';

const moduleScript = new URL(self.location.href).searchParams.get('module') || 'phong-core.js';
importScripts(moduleScript);
const core = createPhongCore();

function dirname(p) {
  const i = p.lastIndexOf('/');
  return i <= 0 ? '/' : p.slice(0, i);
}

self.onmessage = async (ev) => {
  const {id, path, files, scenePath} = ev.data;
  const M = await core;
  try {
    for (const f of files) {
      M.FS.mkdirTree(dirname(f.path));
      M.FS.writeFile(f.path, f.bytes);
    }
    const out = M.parseMeshFile(path, scenePath || '');
    if (out.error !== undefined) self.postMessage({id, error: out.error});
    else self.postMessage({id, bytes: out.bytes, sceneJson: out.sceneJson}, [out.bytes.buffer]);
  } catch (e) {
    // An abort of the module (out of memory) leaves it unusable: the page starts another worker.
    self.postMessage({id, error: `${path}: ${e && e.message || e}`, broken: e instanceof WebAssembly.RuntimeError});
  } finally {
    for (const f of files) {
      try {
        M.FS.unlink(f.path);
      } catch (e) {
        // already gone
      }
    }
  }
};
