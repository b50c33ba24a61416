#!/usr/bin/python3
"""The web page in a real browser (issue 21; docs/web.md): headless Chromium driven by Selenium.

    page_test.py SITE PHONG WORKDIR [--screenshot FILE]

SITE is the folder `make web` assembles (build/web), PHONG the native command line. The test serves SITE
itself (a static HTTP server on a free port of 127.0.0.1), starts Chromium with chromedriver, and checks, each
against what the command line writes for the same scene file (with PHONG_SIMD=scalar: the web build's one
SIMD target, docs/web.md "Exact"):

  1. the first frame of the demo scene, byte for byte (RGB of phong.pixels() against `phong render`'s PNG), and
     the PNG file the page downloads against the one `phong render -o` writes;
  2. phong.set('materials.red-plastic.shininess', 8) against the scene file edited here and rendered;
  3. the panel's shininess slider of another material moved (an input event, as a drag gives) against the
     command line's image for that value;
  4. phong.explain(x, y) at a lit pixel against `phong explain --pixel x,y --json`, and a click on that pixel
     against the text of `phong explain`;
  5. every course scene loaded with phong.loadScene (textures.json's PNG decoded by the browser), and edits;
  6. an OBJ file given to the page's file input against `phong render mesh.obj`, and an STL dropped on the page
     (a drop event carrying the file) against `phong render mesh.stl`;
  7. a broken file: a readable message, and the scene and its image unchanged;
  8. the URL: index.html#scene=<base64url> opens the edited scene, the same pixels;
  9. Chromium gets the simd128 module, and ?simd=scalar the scalar one, which draws the same bytes.

It fails, never skips: a browser or server that cannot start is a failure with its reason. Both are stopped
at the end, whatever happened.
"""
import argparse
import base64
import functools
import http.server
import json
import os
import struct
import subprocess
import sys
import threading
import time
import traceback
import zlib

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


# ---- images ---------------------------------------------------------------------------------------------------

def read_png(path):
    """An 8-bit RGB PNG as (width, height, bytes): what `phong render` writes (stb_image_write)."""
    data = open(path, 'rb').read()
    check(data[:8] == b'\x89PNG\r\n\x1a\n', f'{path}: not a PNG')
    pos, idat = 8, b''
    while pos < len(data):
        n, = struct.unpack('>I', data[pos:pos + 4])
        kind, chunk = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b'IHDR':
            width, height, depth, colour = struct.unpack('>IIBB', chunk[:10])
        elif kind == b'IDAT':
            idat += chunk
    check(depth == 8 and colour == 2, f'{path}: not 8-bit RGB')
    raw, stride = zlib.decompress(idat), width * 3
    out, prev = bytearray(), bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b = prev[i]
            c = prev[i - 3] if i >= 3 else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out += line
        prev = line
    return width, height, bytes(out)


def rgb_of(pixels):
    """phong.pixels() as fetched (width, height, base64 RGBA) → (width, height, RGB bytes)."""
    rgba = base64.b64decode(pixels['data'])
    check(len(rgba) == pixels['width'] * pixels['height'] * 4, 'phong.pixels(): wrong size')
    rgb = bytearray(len(rgba) // 4 * 3)
    rgb[0::3], rgb[1::3], rgb[2::3] = rgba[0::4], rgba[1::4], rgba[2::4]
    check(all(a == 255 for a in rgba[3::4]), 'phong.pixels(): alpha is not 255 everywhere')
    return pixels['width'], pixels['height'], bytes(rgb)


def compare(what, page, cli):
    check(page[:2] == cli[:2], f'{what}: the page drew {page[0]}×{page[1]}, the command line {cli[0]}×{cli[1]}')
    if page[2] == cli[2]:
        print(f'ok: {what}: {page[0]}×{page[1]}, identical bytes')
        return
    w = page[0]
    diff = [i // 3 for i in range(0, len(page[2]), 3) if page[2][i:i + 3] != cli[2][i:i + 3]]
    worst = max(abs(a - b) for a, b in zip(page[2], cli[2]))
    first = ', '.join(f'({i % w}, {i // w}): page {tuple(page[2][3 * i:3 * i + 3])} cli {tuple(cli[2][3 * i:3 * i + 3])}'
                      for i in diff[:5])
    raise Failure(f'{what}: {len(diff)} of {len(page[2]) // 3} pixels differ (at most {worst}/255): {first}')


# ---- the command line -------------------------------------------------------------------------------------------

class Cli:
    def __init__(self, phong, workdir):
        self.phong, self.workdir = phong, workdir
        self.env = dict(os.environ, PHONG_SIMD='scalar')

    def run(self, *args):
        r = subprocess.run([self.phong, *args], env=self.env, capture_output=True, text=True, timeout=120)
        check(r.returncode == 0, f'phong {" ".join(args)}: exit {r.returncode}: {r.stderr.strip()}')
        return r.stdout

    def render(self, name, scene_text=None, input_path=None):
        if input_path is None:
            input_path = os.path.join(self.workdir, name + '.json')
            with open(input_path, 'w') as f:
                f.write(scene_text)
        out = os.path.join(self.workdir, name + '.png')
        self.run('render', input_path, '-o', out)
        return read_png(out)

    def explain(self, scene_text, x, y, as_json):
        path = os.path.join(self.workdir, 'explained.json')
        with open(path, 'w') as f:
            f.write(scene_text)
        out = self.run('explain', path, '--pixel', f'{x},{y}', *(['--json'] if as_json else []))
        return json.loads(out) if as_json else out


# ---- the server and the browser ------------------------------------------------------------------------------

def start_server(site):
    class Handler(http.server.SimpleHTTPRequestHandler):
        extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                          '.wasm': 'application/wasm', '.js': 'text/javascript', '.json': 'application/json'}

        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(('127.0.0.1', 0), functools.partial(Handler, directory=site))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def start_browser():
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as e:
        raise Failure(f'Selenium is not installed ({e}): Debian python3-selenium (make deps)')
    for program in ('/usr/bin/chromium', '/usr/bin/chromedriver'):
        check(os.access(program, os.X_OK), f'{program} not found: Debian chromium and chromium-driver (make deps)')
    options = webdriver.ChromeOptions()
    options.binary_location = '/usr/bin/chromium'
    # --no-sandbox: Chromium's sandbox refuses to run as root (the CI runs as root).
    for a in ('--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--window-size=1600,1300',
              '--disable-extensions', '--no-first-run'):
        options.add_argument(a)
    options.set_capability('goog:loggingPrefs', {'browser': 'ALL'})
    try:
        driver = webdriver.Chrome(service=Service('/usr/bin/chromedriver'), options=options)
    except Exception as e:
        raise Failure(f'Chromium did not start: {str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__}')
    driver.set_script_timeout(120)
    return driver


def call(driver, script, *args):
    """Runs `script` (the body of an async function; `args` are arguments[0..]) in the page, returns its value;
    a rejected promise or a thrown error becomes a Failure with the page's message."""
    wrapper = ('const done = arguments[arguments.length - 1];'
               '(async (...args) => {' + script + '})(...Array.from(arguments).slice(0, -1))'
               '.then(v => done({value: v}), e => done({error: String(e && e.message || e)}));')
    r = driver.execute_async_script(wrapper, *args)
    check(r is not None, f'no answer from the page to: {script[:80]}')
    if 'error' in r:
        raise Failure(f'the page: {r["error"]}')
    return r.get('value')


PIXELS = ('const p = phong.pixels(); let s = ""; for (let i = 0; i < p.data.length; i += 0x8000) '
          's += String.fromCharCode(...p.data.subarray(i, i + 0x8000)); '
          'return {width: p.width, height: p.height, data: btoa(s)};')


def page_pixels(driver):
    return rgb_of(call(driver, PIXELS))


def two_frames(driver):
    call(driver, 'await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));')


# ---- the checks -----------------------------------------------------------------------------------------------

def run(site, phong, workdir, screenshot):
    for f in ('index.html', 'phong-core.js', 'phong-core.wasm', 'phong-core-scalar.js', 'phong-core-scalar.wasm',
              'phong-api.js', 'page.js'):
        check(os.path.exists(os.path.join(site, f)), f'{site}/{f} missing: run `make web` first')
    cli = Cli(phong, workdir)
    server = start_server(site)
    driver = None
    try:
        driver = start_browser()
        url = f'http://127.0.0.1:{server.server_port}/index.html'
        driver.get(url)
        call(driver, 'await phong.ready;')

        # 1. The demo scene (the page's first scene), loaded again as text: byte for byte.
        demo = open(os.path.join(REPO, 'scenes', 'demo.json')).read()
        call(driver, 'await phong.loadScene(arguments[0]);', demo)
        compare('the demo scene', page_pixels(driver), cli.render('demo', demo))
        before = page_pixels(driver)
        png = base64.b64decode(call(driver, 'const b = phong.png(); let s = ""; for (let i = 0; i < b.length; i += 0x8000) '
                                            's += String.fromCharCode(...b.subarray(i, i + 0x8000)); return btoa(s);'))
        check(png == open(os.path.join(workdir, 'demo.png'), 'rb').read(), 'Download PNG is not the file phong render -o writes')
        print('ok: phong.png() (Download PNG) is the file phong render -o writes, byte for byte')

        # 2. phong.set by key path, against the file edited here.
        call(driver, 'phong.set("materials.red-plastic.shininess", 8);')
        edited = json.loads(demo)
        edited['materials']['red-plastic']['shininess'] = 8
        after = page_pixels(driver)
        check(after != before, 'set(materials.red-plastic.shininess, 8) did not change the image')
        compare('set materials.red-plastic.shininess = 8', after, cli.render('shininess8', json.dumps(edited)))

        # 3. The panel's slider for gold-tight's shininess, moved as a drag moves it (input events).
        moved = call(driver, '''
            const legend = [...document.querySelectorAll('#controls legend')].find(l => l.textContent.includes('gold-tight'));
            if (!legend) throw new Error('no panel section for the material gold-tight');
            const row = [...legend.parentElement.querySelectorAll('.row')].find(r => r.textContent.includes('Shininess'));
            const s = row.querySelector('input[type=range]');
            for (const v of [150, 90, 40]) { s.value = v; s.dispatchEvent(new Event('input', {bubbles: true}));
                                              await new Promise(r => requestAnimationFrame(r)); }
            await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
            return Number(s.value);''')
        edited['materials']['gold-tight']['shininess'] = moved
        compare(f'the shininess slider of gold-tight moved to {moved}', page_pixels(driver),
                cli.render('slider', json.dumps(edited)))
        scene_now = call(driver, 'return phong.sceneJson();')
        check(json.loads(scene_now) == edited, 'phong.sceneJson() is not the scene file as edited')

        # 4. explain at a lit pixel (the Phong sphere's highlight region), as JSON and by a click.
        x, y = 660, 160
        page_json = call(driver, 'return phong.explain(arguments[0], arguments[1]);', x, y)
        cli_json = cli.explain(scene_now, x, y, True)
        check(not cli_json.get('background') and max(cli_json['rgb8']) > 40, f'pixel ({x}, {y}) is not lit: {cli_json.get("rgb8")}')
        check(page_json == cli_json, f'explain({x}, {y}) differs from phong explain --json: ' +
              ', '.join(k for k in cli_json if page_json.get(k) != cli_json[k]))
        rgb = page_pixels(driver)[2]
        check(list(rgb[3 * (y * 960 + x):3 * (y * 960 + x) + 3]) == cli_json['rgb8Tiled'],
              'the explanation\'s rgb8Tiled is not the pixel drawn')
        print(f'ok: explain({x}, {y}) equals phong explain --json (rgb8 {cli_json["rgb8"]})')
        from selenium.webdriver.common.action_chains import ActionChains
        frame = driver.find_element('id', 'frame')
        size = call(driver, 'const r = document.getElementById("frame").getBoundingClientRect(); return [r.width, r.height];')
        ActionChains(driver).move_to_element_with_offset(
            frame, (x + 0.5) * size[0] / 960 - size[0] / 2, (y + 0.5) * size[1] / 540 - size[1] / 2).click().perform()
        shown = call(driver, 'return [document.getElementById("explanation").textContent, '
                             'Number(document.getElementById("probe-x").value), Number(document.getElementById("probe-y").value)];')
        check(shown[1:] == [x, y], f'the click at pixel ({x}, {y}) explained ({shown[1]}, {shown[2]})')
        cli_text = cli.explain(scene_now, x, y, False)
        check(shown[0].strip() == cli_text.strip(), 'the explanation shown on a click is not the text of phong explain')
        print('ok: a click shows the text of phong explain')
        if screenshot:
            driver.save_screenshot(screenshot)
            print(f'ok: screenshot {screenshot}')

        # 5. Every course scene (the textured one's PNG decoded by the browser, its path beside the page's),
        #    then two edits of one.
        course_dir = os.path.join(REPO, 'scenes', 'course')
        for name in sorted(f for f in os.listdir(course_dir) if f.endswith('.json')):
            text = open(os.path.join(course_dir, name)).read()
            call(driver, 'await phong.loadScene(arguments[0], arguments[1]);', text, '/scenes/course/' + name)
            compare('scenes/course/' + name, page_pixels(driver), cli.render('course', input_path=os.path.join(course_dir, name)))
        course = open(os.path.join(course_dir, 'attenuation.json')).read()
        call(driver, 'await phong.loadScene(arguments[0]);', course)
        call(driver, 'phong.set("lights[0].linearAttenuation", 0.5); phong.set("shading", "gouraud");')
        edited = json.loads(course)
        edited['lights'][0]['linearAttenuation'] = 0.5
        edited.setdefault('render', {})['shading'] = 'gouraud'
        for o in edited['objects']:
            o.pop('shading', None)
        compare('attenuation.json, kl = 0.5 and shading gouraud', page_pixels(driver), cli.render('attenuation2', json.dumps(edited)))

        # 6. An OBJ file through the file input (what a drop does): the scene `phong render mesh.obj` draws.
        obj = os.path.join(workdir, 'octahedron.obj')
        with open(obj, 'w') as f:
            f.write('# an octahedron\nv 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n'
                    'f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n')
        loaded = dropped(driver, obj)
        check(loaded['error'] is False, f'the OBJ file: {loaded["status"]}')
        compare('octahedron.obj given to the page', page_pixels(driver), cli.render('octahedron', input_path=obj))

        # 6b. An ASCII STL dropped on the page (a drop event carrying the file, as the browser makes it).
        stl = os.path.join(workdir, 'tetrahedron.stl')
        facets = [((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, 1), (0, 1, 0), (-1, -1, 0)),
                  ((0, 0, 1), (-1, -1, 0), (1, 0, 0)), ((1, 0, 0), (-1, -1, 0), (0, 1, 0))]
        with open(stl, 'w') as f:
            f.write('solid t\n' + ''.join('facet normal 0 0 0\nouter loop\n' + ''.join(f'vertex {a} {b} {c}\n' for a, b, c in t) +
                                          'endloop\nendfacet\n' for t in facets) + 'endsolid t\n')
        status = call(driver, '''
            const file = new File([arguments[0]], 'tetrahedron.stl');
            const data = new DataTransfer();
            data.items.add(file);
            const s = document.getElementById('status');
            s.textContent = '(waiting)';
            document.body.dispatchEvent(new DragEvent('drop', {dataTransfer: data, bubbles: true, cancelable: true}));
            for (let i = 0; i < 200 && s.textContent === '(waiting)'; ++i) await new Promise(r => setTimeout(r, 25));
            return [s.textContent, s.classList.contains('error')];''', open(stl).read())
        check(not status[1], f'the dropped STL: {status[0]}')
        compare('tetrahedron.stl dropped on the page', page_pixels(driver), cli.render('tetrahedron', input_path=stl))

        # 7. A broken file: a message, and the scene as it was.
        kept = page_pixels(driver)
        bad = os.path.join(workdir, 'broken.obj')
        with open(bad, 'w') as f:
            f.write('v 1 2\nf 1 2 3\n')
        loaded = dropped(driver, bad)
        check(loaded['error'] and 'broken.obj' in loaded['status'], f'a broken OBJ gave no message: {loaded["status"]!r}')
        check(page_pixels(driver) == kept, 'a broken file changed the image')
        print(f'ok: a broken file: "{loaded["status"]}"')

        # 8. The URL holds the scene: the edited course scene opened from its link.
        call(driver, 'await phong.loadScene(arguments[0]); phong.set("materials.plastic.shininess", 64);',
             open(os.path.join(REPO, 'scenes', 'course', 'shininess.json')).read())
        link = call(driver, 'await new Promise(r => setTimeout(r, 500)); return location.href;')
        check('#scene=' in link, f'the URL does not hold the scene: {link}')
        shown = page_pixels(driver)
        driver.get('about:blank')
        driver.get(link)
        call(driver, 'await phong.ready;')
        compare('the scene opened from its #scene= link', page_pixels(driver), shown)
        edited = json.loads(open(os.path.join(REPO, 'scenes', 'course', 'shininess.json')).read())
        edited['materials']['plastic']['shininess'] = 64
        compare('… against the command line', shown, cli.render('link', json.dumps(edited)))

        errors = [l['message'] for l in driver.get_log('browser')
                  if l['level'] == 'SEVERE' and 'favicon' not in l['message']]
        check(not errors, 'the page logged errors: ' + ' | '.join(errors))

        # 9. The scalar module (for browsers without SIMD128), chosen by ?simd=scalar: the same bytes.
        check(call(driver, 'return phong.simd();') == 'simd128', 'Chromium did not get the simd128 module')
        driver.get(url + '?simd=scalar')
        call(driver, 'await phong.ready;')
        check(call(driver, 'return phong.simd();') == 'scalar', '?simd=scalar did not load the scalar module')
        call(driver, 'await phong.loadScene(arguments[0]); phong.set("materials.gold-tight.shininess", 40);', demo)
        compare('the scalar module: the demo with gold-tight at shininess 40', page_pixels(driver),
                cli.render('scalar', json.dumps(dict(json.loads(demo), materials={
                    **json.loads(demo)['materials'],
                    'gold-tight': {**json.loads(demo)['materials']['gold-tight'], 'shininess': 40}}))))
    finally:
        if driver is not None:
            driver.quit()
        server.shutdown()
        server.server_close()


def dropped(driver, path):
    """Gives `path` to the page's file input and waits for the page's answer: {error, status}."""
    driver.execute_script('const f = document.getElementById("file"); f.hidden = false; f.value = "";'
                          'document.getElementById("status").textContent = window.__status = "(waiting)";')
    driver.find_element('id', 'file').send_keys(path)
    for _ in range(200):
        s = driver.execute_script('const s = document.getElementById("status");'
                                  'return s.textContent !== window.__status && !s.textContent.startsWith("loading") '
                                  '? {error: s.classList.contains("error"), status: s.textContent} : null;')
        if s:
            driver.execute_script('document.getElementById("file").hidden = true;')
            return s
        time.sleep(0.05)
    raise Failure(f'the page did not answer for {path}')


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('site')
    parser.add_argument('phong')
    parser.add_argument('workdir')
    parser.add_argument('--screenshot')
    a = parser.parse_args()
    os.makedirs(a.workdir, exist_ok=True)
    t0 = time.time()
    try:
        run(os.path.abspath(a.site), os.path.abspath(a.phong), os.path.abspath(a.workdir), a.screenshot)
    except Failure as e:
        print(f'FAIL: {e}', file=sys.stderr)
        return 1
    except Exception:
        traceback.print_exc()
        return 1
    print(f'all checks passed in {time.time() - t0:.1f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
