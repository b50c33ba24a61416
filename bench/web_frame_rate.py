#!/usr/bin/python3
"""Frames per second of the web page while a slider moves, in headless Chromium (docs/web.md, "Speed").

    web_frame_rate.py SITE [--frames N] [--width W --height H] [--scalar]

Loads the demo scene at W×H (640×480) and moves the shininess slider of its red plastic through N values,
one per animation frame, as a drag does: each input event is an edit by key path (editSceneJson, parseScene,
Renderer::setScene) and a frame (renderInto, then the canvas). Prints one JSON line: the frames per second the
page showed (requestAnimationFrame caps it at the display's rate, 60 in headless Chromium; a step that takes
longer than a refresh waits for the next), the time of a step split into the frame (render_ms) and the rest
(edit_ms), and the rate those would give without the cap. `?simd=scalar` (--scalar) measures the scalar module.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'tests', 'web'))
import page_test  # noqa: E402 (the server, the browser and call())

SLIDER = '''
const [frames] = args;
const legend = [...document.querySelectorAll('#controls legend')].find(l => l.textContent.includes('red-plastic'));
const slider = [...legend.parentElement.querySelectorAll('.row')].find(r => r.textContent.includes('Shininess'))
                 .querySelector('input[type=range]');
const frame = () => new Promise(r => requestAnimationFrame(r));
// The panel's edits go through phong.set: timed here, split into the frame (phong.frameMs) and the rest
// (the edit by key path, the canvas).
const set = phong.set;
let edit = 0, render = 0, edits = 0;
phong.set = (k, v) => {
  const a = performance.now();
  set(k, v);
  const ms = performance.now() - a;
  render += phong.frameMs();
  edit += ms - phong.frameMs();
  ++edits;
};
await frame();
const t0 = performance.now();
for (let i = 0; i < frames; ++i) {
  slider.value = 1 + (i * 7) % 200;
  slider.dispatchEvent(new Event('input', {bubbles: true}));
  await frame();  // the page applies the edit and draws in this frame's callback
}
await frame();
const shown = (performance.now() - t0) / 1000;
phong.set = set;
return {shown_fps: frames / shown, edits, edit_ms: edit / edits, render_ms: render / edits,
        uncapped_fps: 1000 / ((edit + render) / edits), simd: phong.simd(), threads: 1,
        cross_origin_isolated: self.crossOriginIsolated, user_agent: navigator.userAgent};
'''


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('site')
    parser.add_argument('--frames', type=int, default=120)
    parser.add_argument('--width', type=int, default=640)
    parser.add_argument('--height', type=int, default=480)
    parser.add_argument('--scalar', action='store_true', help='the scalar module (?simd=scalar)')
    a = parser.parse_args()
    scene = json.load(open(os.path.join(page_test.REPO, 'scenes', 'demo.json')))
    scene['image']['width'], scene['image']['height'] = a.width, a.height
    server = page_test.start_server(os.path.abspath(a.site))
    driver = None
    try:
        driver = page_test.start_browser()
        driver.get(f'http://127.0.0.1:{server.server_port}/index.html' + ('?simd=scalar' if a.scalar else ''))
        page_test.call(driver, 'await phong.ready;')
        page_test.call(driver, 'await phong.loadScene(arguments[0]);', json.dumps(scene))
        result = page_test.call(driver, SLIDER, a.frames)
    except page_test.Failure as e:
        print(f'FAIL: {e}', file=sys.stderr)
        return 1
    finally:
        if driver is not None:
            driver.quit()
        server.shutdown()
    result.update(scene='demo', width=a.width, height=a.height, frames=a.frames)
    print(json.dumps(result))
    return 0


if __name__ == '__main__':
    sys.exit(main())
