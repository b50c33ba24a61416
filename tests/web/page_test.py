#!/usr/bin/python3
"""The web page in a real browser (issue 21; docs/web.md): headless Chromium driven by Selenium.

    page_test.py SITE PHONG WORKDIR [--screenshot FILE]   (FILE: docs/web.png unless given; written when it changes)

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
     against the text of `phong explain`; the screenshot docs/web.png of that state (the status line without its
     frame time; the file replaced only when its pixels differ);
  4b. lights dragged on the image by the mouse (a point light: to the pixel's unprojection at its depth; a
     directional one: on the trackball) and moved by the arrow keys, against positions computed here from the
     camera, and the image;
  4c. touch (CDP touch events, Pointer Events in the page): a pinch halving the fingers' distance doubles the
     eye's distance to the target, a one-finger drag orbits as computed here;
  5. every course scene loaded with phong.loadScene (textures.json's PNG decoded by the browser), and edits;
  6. an OBJ file given to the page's file input against `phong render mesh.obj`, and an STL dropped on the page
     (a drop event carrying the file) against `phong render mesh.stl`; a large mesh (../shared's dragon, else a
     generated OBJ) parsed in the worker: the longest gap between animation frames meanwhile under 100 ms;
     hostile scene files (a 4000 × 4000 sphere, malformed, nested 300 000 deep, over 1 MB, naming a large broken
     OBJ) refused with a message, the image and scene unchanged, the longest gap between frames under 100 ms;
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
import math
import os
import shutil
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
    """An 8-bit RGB PNG as (width, height, bytes): what `phong render` writes (stb_image_write). Decoded by
    Pillow (Debian python3-pil: make deps) when it is there, in a tenth of the time of the decoder below."""
    try:
        from PIL import Image
    except ImportError:
        return read_png_here(path)
    with Image.open(path) as image:
        check(image.mode == 'RGB', f'{path}: not 8-bit RGB ({image.mode})')
        return image.width, image.height, image.tobytes()


def read_png_here(path, colours=(2,)):
    """read_png without Pillow: the PNG format's filters undone here (8-bit; colour type 2, RGB, or 6, RGBA)."""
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
    check(depth == 8 and colour in colours, f'{path}: not 8-bit RGB')
    n = 4 if colour == 6 else 3
    raw, stride = zlib.decompress(idat), width * n
    out, prev = bytearray(), bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - n] if i >= n else 0
            b = prev[i]
            c = prev[i - n] if i >= n else 0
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


def screenshot_pixels(path):
    """A screenshot's pixels, RGBA (Chromium writes RGBA or RGB PNG files): what it shows, whatever the encoder."""
    try:
        from PIL import Image
    except ImportError:
        w, h, data = read_png_here(path, colours=(2, 6))
        if len(data) == w * h * 3:
            data = b''.join(data[i:i + 3] + b'\xff' for i in range(0, len(data), 3))
        return w, h, data
    with Image.open(path) as image:
        return image.width, image.height, image.convert('RGBA').tobytes()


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


# ---- the camera, computed here from the scene file (gluLookAt and gluPerspective: docs/scene-format.md) -------

def vsub(a, b): return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
def vadd(a, b): return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
def vmul(a, s): return [a[0] * s, a[1] * s, a[2] * s]
def vdot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def vcross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def vnorm(a): return vmul(a, 1 / math.sqrt(vdot(a, a)))


class View:
    """The camera of a scene file: its axes, and world points ⇄ image pixels (continuous, row 0 at the top)."""

    def __init__(self, scene):
        c, image = scene['camera'], scene['image']
        self.eye, self.w, self.h = c['position'], image['width'], image['height']
        self.forward = vnorm(vsub(c['target'], c['position']))
        self.right = vnorm(vcross(self.forward, c.get('up', [0, 1, 0])))
        self.up = vcross(self.right, self.forward)
        self.t = math.tan(math.radians(c.get('fovy', 45)) / 2)
        self.aspect = self.w / self.h

    def project(self, p):
        v = vsub(p, self.eye)
        z = vdot(v, self.forward)
        x, y = vdot(v, self.right) / (z * self.t * self.aspect), vdot(v, self.up) / (z * self.t)
        return [(x + 1) / 2 * self.w, (1 - y) / 2 * self.h]

    def unproject(self, px, at):
        """The point under pixel px at the view depth of world point `at`."""
        depth = vdot(vsub(at, self.eye), self.forward)
        nx, ny = 2 * px[0] / self.w - 1, 1 - 2 * px[1] / self.h
        ray = vadd(self.forward, vadd(vmul(self.right, nx * self.t * self.aspect), vmul(self.up, ny * self.t)))
        return vadd(self.eye, vmul(ray, depth))


def orbit(cam, yaw, pitch):
    """The eye turned about the target (docs/web.md, "Camera"): yaw about up, pitch towards it."""
    offset = vsub(cam['position'], cam['target'])
    r, up = math.sqrt(vdot(offset, offset)), vnorm(cam['up'])
    h = vdot(offset, up)
    back = vnorm(vsub(offset, vmul(up, h)))
    right = vcross(up, back)
    phi = max(-1.55, min(1.55, math.asin(h / r) + pitch))
    horizontal = vadd(vmul(back, math.cos(yaw)), vmul(right, math.sin(yaw)))
    return vadd(cam['target'], vadd(vmul(horizontal, math.cos(phi) * r), vmul(up, math.sin(phi) * r)))


def close(a, b, tolerance):
    return len(a) == len(b) and all(abs(x - y) <= tolerance for x, y in zip(a, b))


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
        # The README's screenshot (docs/web.md), of this state: the demo, the pixel explained, the lights' handles.
        # The status line's frame time differs from run to run: left out of the shot (the line as frameStatus
        # writes it, without " · N ms per frame"), so that the picture depends on the page alone; and the file is
        # replaced only when its pixels change (not its bytes: another PNG encoder is not a change), so that a
        # test run leaves the repository as it was.
        if screenshot:
            partial = f'{screenshot}.{os.getpid()}.tmp.png'
            shown_status = call(driver, '''
                const s = document.getElementById('status'), shown = s.textContent;
                s.textContent = shown.replace(/ · [0-9.]+ ms per frame/, '');
                await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
                return shown;''')
            check(' ms per frame' in shown_status, f'the status line does not show the frame time: {shown_status!r}')
            try:
                check(driver.save_screenshot(partial), f'the screenshot {partial} was not written')
            finally:
                call(driver, 'document.getElementById("status").textContent = arguments[0];', shown_status)
            if os.path.exists(screenshot) and screenshot_pixels(partial) == screenshot_pixels(screenshot):
                os.remove(partial)
                print(f'ok: screenshot {screenshot}: the same pixels, left as it is')
            else:
                os.replace(partial, screenshot)  # atomically: a reader never sees half a file
                print(f'ok: screenshot {screenshot} written')

        # 4b. Lights dragged on the image: light 0 of the demo moved into view, its handle dragged by the mouse
        #     (the point stays under the pointer, at its depth), a directional light's handle on the ball, and
        #     the arrow keys; each against the position computed here from the camera, then the image.
        lights_on_image(driver, cli, demo)

        # 4c. Touch (Chrome DevTools Protocol touch input, which the page gets as Pointer Events): a pinch
        #     halving the fingers' distance doubles the eye's distance to the target; a one-finger drag orbits.
        touch(driver, cli, demo)

        # 5. Every course scene (the textured one's PNG decoded by the browser, its path beside the page's),
        #    then two edits of one.
        course_dir = os.path.join(REPO, 'scenes', 'course')
        for name in sorted(f for f in os.listdir(course_dir) if f.endswith('.json')):
            text = open(os.path.join(course_dir, name)).read()
            call(driver, 'await phong.loadScene(arguments[0], arguments[1]);', text, '/scenes/course/' + name)
            compare('scenes/course/' + name, page_pixels(driver), cli.render('course', input_path=os.path.join(course_dir, name)))
        transparent_texels(driver, cli, workdir)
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

        # 6'. A scene file given with the mesh it names (both at once): the mesh parsed in the worker.
        named = os.path.join(workdir, 'named.json')
        with open(named, 'w') as f:
            json.dump({'image': {'width': 200, 'height': 150}, 'camera': {'position': [1.5, 2, 3], 'target': [0, 0, 0]},
                       'materials': {'m': {'diffuse': [0.2, 0.7, 0.3], 'specular': [0.5, 0.5, 0.5], 'shininess': 30}},
                       'objects': [{'mesh': 'octahedron.obj', 'material': 'm'},
                                   {'mesh': 'octahedron.obj', 'transform': {'translate': [0, 0, -2]}}]}, f)
        loaded = dropped(driver, named + '\n' + obj)
        check(loaded['error'] is False, f'the scene with its mesh: {loaded["status"]}')
        compare('named.json given with the octahedron.obj it names', page_pixels(driver), cli.render('named', input_path=named))

        # 6a. A textured OBJ given with its MTL and PNG (three files at once): the worker parses the OBJ and MTL,
        #     the page decodes the PNG and makes the mesh's scene.
        shutil.copy(os.path.join(REPO, 'scenes', 'course', 'textures', 'checker.png'), os.path.join(workdir, 'checker.png'))
        with open(os.path.join(workdir, 'quad.mtl'), 'w') as f:
            f.write('newmtl checked\nKd 1 1 1\nKa 0.2 0.2 0.2\nKs 0.3 0.3 0.3\nNs 20\nmap_Kd checker.png\n')
        quad = os.path.join(workdir, 'quad.obj')
        with open(quad, 'w') as f:
            f.write('mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n'
                    'usemtl checked\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n')
        loaded = dropped(driver, '\n'.join([quad, os.path.join(workdir, 'quad.mtl'), os.path.join(workdir, 'checker.png')]))
        check(loaded['error'] is False, f'the textured OBJ: {loaded["status"]}')
        shown = page_pixels(driver)
        check(len({shown[2][i:i + 3] for i in range(0, len(shown[2]), 3)}) > 8, 'the textured quad is not textured')
        compare('quad.obj with its MTL and PNG texture given to the page', shown, cli.render('quad', input_path=quad))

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

        # 6c. A large mesh: parsed in the worker, the page drawing frames meanwhile.
        large_mesh(driver, cli, workdir)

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


def png_rgba(width, height, rgba):
    """An 8-bit RGBA PNG file of `rgba` (rows top to bottom), written here (filter 0)."""
    raw = b''.join(b'\x00' + bytes(rgba[y * width * 4:(y + 1) * width * 4]) for y in range(height))
    def chunk(kind, data):
        return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data) & 0xffffffff)
    return (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', width, height, 8, 6, 0, 0, 0)) +
            chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))


def transparent_texels(driver, cli, workdir):
    """A texture whose texels have alpha < 255 (alpha is not used; the colour is): the page's decoding (WebGL,
    not a premultiplying 2D canvas) against libpng's in `phong render`."""
    n, rgba = 8, []
    for y in range(8):
        for x in range(n):
            rgba += [(37 * x + 11 * y) % 256, (91 * x + 53 * y) % 256, (17 * x * y + 200) % 256, [0, 1, 3, 7, 60, 128, 254, 255][(x + y) % 8]]
    # The premultiplied round trip a 2D canvas makes changes many of these colours: the check means something.
    changed = sum(1 for i in range(0, len(rgba), 4) if rgba[i + 3] < 255 and any(
        (round(round(c * rgba[i + 3] / 255) * 255 / rgba[i + 3]) if rgba[i + 3] else 0) != c for c in rgba[i:i + 3]))
    check(changed > 20, 'the test texture would not show premultiplication')
    folder = os.path.join(workdir, 'alpha')
    os.makedirs(folder, exist_ok=True)
    png = png_rgba(n, 8, rgba)
    with open(os.path.join(folder, 'alpha.png'), 'wb') as f:
        f.write(png)
    scene = {'image': {'width': 160, 'height': 120}, 'camera': {'position': [0, 0, 2.2], 'target': [0, 0, 0]},
             'globalAmbient': [1, 1, 1], 'lights': [{'position': [0.5, 1, 3]}],
             'materials': {'m': {'ambient': [0.5, 0.5, 0.5], 'diffuse': [0.6, 0.6, 0.6], 'diffuseMap': 'alpha.png',
                                 'textureFilter': 'nearest'}},
             'objects': [{'mesh': {'primitive': 'plane', 'size': 2}, 'material': 'm', 'transform': {'rotate': [90, 0, 0]}}]}
    text = json.dumps(scene)
    call(driver, 'await phong.addFile("/alpha/alpha.png", Uint8Array.from(atob(arguments[0]), c => c.charCodeAt(0)));'
                 'await phong.loadScene(arguments[1], "/alpha/scene.json");', base64.b64encode(png).decode(), text)
    with open(os.path.join(folder, 'scene.json'), 'w') as f:
        f.write(text)
    shown = page_pixels(driver)
    check(len({shown[2][i:i + 3] for i in range(0, len(shown[2]), 3)}) > 20, 'the transparent-texel plane is not textured')
    compare(f'a texture with alpha < 255 ({changed} of 64 texels a premultiplied canvas changes)', shown,
            cli.render('alpha', input_path=os.path.join(folder, 'scene.json')))


def two_frames_after(driver, script, *args):
    call(driver, script + '; await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));', *args)


def scene_of(driver):
    return json.loads(call(driver, 'return phong.sceneJson();'))


def handle(driver, i):
    """Light i's handle: its centre in image pixels (from its place on the page), its label, hollow or not."""
    return call(driver, '''
        const b = document.querySelectorAll('.light-handle')[arguments[0]], frame = document.getElementById('frame');
        if (!b || b.hidden) throw new Error('light ' + arguments[0] + ' has no handle');
        const r = b.getBoundingClientRect(), f = frame.getBoundingClientRect(), k = f.width / frame.width;
        return {at: [(r.left + r.width / 2 - f.left) / k, (r.top + r.height / 2 - f.top) / k], k,
                label: b.getAttribute('aria-label'), away: b.classList.contains('away')};''', i)


def lights_on_image(driver, cli, demo):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys
    two_frames_after(driver, 'await phong.loadScene(arguments[0]); phong.set("lights[0].position", [-1.5, 2, 3])', demo)
    scene = scene_of(driver)
    view = View(scene)
    start = scene['lights'][0]['position']
    h = handle(driver, 0)
    check(close(h['at'], view.project(start), 0.75) and not h['away'],
          f'light 0\'s handle is at {h["at"]}, the light projects to {view.project(start)}')
    check(h['label'].startswith('Light 0, point, at (-1.5, 2, 3)'), f'light 0\'s handle is labelled {h["label"]!r}')

    # The mouse: press on the handle, move by (dx, dy) CSS pixels, release. The light goes where the pixel under
    # the pointer unprojects at its depth.
    dx, dy = 120, -60
    button = driver.find_elements('css selector', '.light-handle')[0]
    ActionChains(driver).move_to_element(button).click_and_hold().move_by_offset(dx, dy).release().perform()
    two_frames(driver)
    scene = scene_of(driver)
    target = [view.project(start)[0] + dx / h['k'], view.project(start)[1] + dy / h['k']]
    want, got = view.unproject(target, start), scene['lights'][0]['position']
    check(close(got, want, 2e-3), f'light 0 dragged by ({dx}, {dy}): at {got}, expected {want}')
    check(close(handle(driver, 0)['at'], target, 0.75), 'light 0\'s handle did not stay under the pointer')
    compare(f'light 0 dragged by ({dx}, {dy}) px to {got}', page_pixels(driver), cli.render('light-drag', json.dumps(scene)))
    link = call(driver, 'await new Promise(r => setTimeout(r, 400)); return location.hash;').split('#scene=')[1]
    linked = json.loads(base64.urlsafe_b64decode(link + '=' * (-len(link) % 4)))
    check(linked['lights'][0]['position'] == got, f'the #scene= address holds light 0 at {linked["lights"][0]["position"]}')
    print('ok: … its handle under the pointer, and the #scene= address holds the new position')

    # The keyboard: the handle focused, → twice moves the light 10 pixels right each time, at its depth.
    button.send_keys(Keys.ARROW_RIGHT, Keys.ARROW_RIGHT)
    two_frames(driver)
    want = got
    for _ in range(2):
        p = view.project(want)
        want = view.unproject([p[0] + 10, p[1]], want)
    got = scene_of(driver)['lights'][0]['position']
    check(close(got, want, 2e-3), f'light 0 after → →: at {got}, expected {want}')
    print(f'ok: the arrow keys on light 0\'s handle: at {got} (10 pixels a key)')

    # A directional light: its handle on the ball (centre of the image, radius 0.4 × the shorter side) where
    # the ball faces the light; dragged, the ball's point under the pointer gives the direction.
    two_frames_after(driver, 'phong.set("lights[1]", {type: "directional", direction: [0.4, -0.6, -1], '
                             'diffuse: [0.45, 0.6, 1.0], specular: [0.6, 0.75, 1.0]})')
    scene = scene_of(driver)
    cx, cy, radius = view.w / 2, view.h / 2, 0.4 * min(view.w, view.h)
    back = vmul(view.forward, -1)
    toward = vnorm(vmul(scene['lights'][1]['direction'], -1))
    on_ball = [cx + radius * vdot(toward, view.right), cy - radius * vdot(toward, view.up)]
    h = handle(driver, 1)
    check(close(h['at'], on_ball, 0.75) and vdot(toward, back) > 0, f'light 1\'s handle is at {h["at"]}, expected {on_ball}')
    dx, dy = -80, 50
    ActionChains(driver).move_to_element(driver.find_elements('css selector', '.light-handle')[1]) \
        .click_and_hold().move_by_offset(dx, dy).release().perform()
    two_frames(driver)
    x, y = (on_ball[0] + dx / h['k'] - cx) / radius, -(on_ball[1] + dy / h['k'] - cy) / radius
    z = math.sqrt(1 - x * x - y * y)
    want = vmul(vadd(vadd(vmul(view.right, x), vmul(view.up, y)), vmul(back, z)), -1)
    scene = scene_of(driver)
    got = scene['lights'][1]['direction']
    check(close(got, want, 2e-3), f'the directional light dragged by ({dx}, {dy}): direction {got}, expected {want}')
    compare(f'directional light 1 dragged on the ball to {got}', page_pixels(driver), cli.render('light-dir', json.dumps(scene)))


def touch(driver, cli, demo):
    two_frames_after(driver, 'await phong.loadScene(arguments[0])', demo)
    f = call(driver, 'const r = document.getElementById("frame").getBoundingClientRect(); return [r.left, r.top, r.width, r.height];')
    cx, cy = f[0] + f[2] / 2, f[1] + f[3] / 2

    def fingers(kind, points):
        driver.execute_cdp_cmd('Input.dispatchTouchEvent', {
            'type': kind, 'touchPoints': [{'x': x, 'y': y, 'id': i} for i, (x, y) in enumerate(points)]})

    before = scene_of(driver)['camera']
    fingers('touchStart', [(cx - 100, cy), (cx + 100, cy)])
    for s in (90, 75, 60, 50):
        fingers('touchMove', [(cx - s, cy), (cx + s, cy)])
    fingers('touchEnd', [])
    two_frames(driver)
    after = scene_of(driver)['camera']
    want = [round(x, 4) for x in vadd(before['target'], vmul(vsub(before['position'], before['target']), 2))]
    check(close(after['position'], want, 2e-4) and close(after['target'], before['target'], 2e-4),
          f'a pinch from 200 to 100 px: the camera at {after["position"]} looking at {after["target"]}, expected {want}')
    print(f'ok: a two-finger pinch halving the fingers\' distance doubles the eye\'s distance: {before["position"]} → {after["position"]}')

    fingers('touchStart', [(cx, cy)])
    for k in (1, 2, 3, 4):
        fingers('touchMove', [(cx + 10 * k, cy + 5 * k)])
    fingers('touchEnd', [])
    two_frames(driver)
    scene = scene_of(driver)
    want = orbit(after, -40 * 0.008, 20 * 0.008)
    check(close(scene['camera']['position'], want, 2e-4), f'a one-finger drag by (40, 20): the eye at {scene["camera"]["position"]}, expected {want}')
    compare('a one-finger drag by (40, 20) px orbits', page_pixels(driver), cli.render('touch', json.dumps(scene)))


def large_mesh(driver, cli, workdir):
    """A large mesh dropped: parsed in the worker while the page keeps drawing frames (docs/web.md, "Files")."""
    path = os.path.join(os.path.dirname(REPO), 'shared', 'data', 'meshes', '04_large', 'dragon_vrip_res2.ply')
    if not os.path.exists(path):
        # Without ../shared: a generated OBJ of the same order (a 320 × 320 height field, 200 000 triangles).
        path, n = os.path.join(workdir, 'heightfield.obj'), 320
        with open(path, 'w') as f:
            f.write(''.join(f'v {i / n:.6f} {math.sin(i * 0.1) * math.cos(j * 0.13) * 0.1:.6f} {j / n:.6f}\n'
                            for j in range(n) for i in range(n)))
            f.write(''.join(f'f {j * n + i + 1} {(j + 1) * n + i + 1} {j * n + i + 2}\n'
                            f'f {j * n + i + 2} {(j + 1) * n + i + 1} {(j + 1) * n + i + 2}\n'
                            for j in range(n - 1) for i in range(n - 1)))
    loaded, t = timed_drop(driver, path)
    check(not loaded['error'], f'{path}: {loaded["status"]}')
    size = os.path.getsize(path) / 1048576
    print(f'ok: {os.path.basename(path)} ({size:.1f} MB) parsed in the worker for {t["parse_ms"]:.0f} ms, {t["frames"]} frames '
          f'drawn meanwhile, the longest gap between two {t["longest"]:.1f} ms; then the longest gap while the page took the '
          f'scene and drew it {t["after_ms"]:.0f} ms')
    check(t['longest'] < 100, f'the page held for {t["longest"]:.1f} ms while {path} was parsed')
    compare(os.path.basename(path) + ' parsed in the worker', page_pixels(driver), cli.render('large', input_path=path))

    # A large file that is broken at its end: the worker's message, the scene as it was, frames meanwhile.
    kept = page_pixels(driver)
    bad = os.path.join(workdir, 'broken-large.obj')
    with open(bad, 'w') as f:
        f.write(''.join(f'v {i % 97} {i % 89} {i % 83}\n' for i in range(150000)) + 'f 1 2 3\nf 1 2 x\n')
    loaded, t = timed_drop(driver, bad)
    check(loaded['error'] and 'broken-large.obj' in loaded['status'], f'a large broken OBJ gave no message: {loaded["status"]!r}')
    check(t['longest'] < 100, f'the page held for {t["longest"]:.1f} ms while {bad} was parsed')
    check(page_pixels(driver) == kept, 'a large broken file changed the image')
    print(f'ok: a large broken OBJ ({os.path.getsize(bad) / 1048576:.1f} MB): "{loaded["status"]}", the longest gap between '
          f'frames {t["longest"]:.1f} ms, the image unchanged')
    bad_scenes(driver, cli, workdir)


def bad_scenes(driver, cli, workdir):
    """Hostile scene files dropped (docs/web.md, "Files" and "Limits"): checked in the worker, so the page's thread
    never parses them — a readable message, the image and scene unchanged, and the longest gap between animation
    frames from the drop to the message under 100 ms. Returns the gaps measured, for the record."""
    kept, kept_scene = page_pixels(driver), call(driver, 'return phong.sceneJson();')
    cases = []
    # A primitive the library allows (16 000 000 quads: 4000 × 4000, SceneLimits) but the page does not (250 000);
    # built on the page's thread, it held it for seconds.
    huge = os.path.join(workdir, 'huge-sphere.json')
    with open(huge, 'w') as f:
        json.dump({'objects': [{'mesh': {'primitive': 'sphere', 'segments': 4000, 'rings': 4000}}]}, f)
    cases.append(('a 4000 × 4000 sphere', huge, ['huge-sphere.json', 'objects[0].mesh', 'too finely divided',
                                                 "the page's limit", '16000000']))
    # Malformed: the library's own message, line and column, as `phong render` prints it for the same file.
    malformed = os.path.join(workdir, 'malformed.json')
    with open(malformed, 'w') as f:
        f.write('{"objects": [{"mesh": {"primitive": "sphere",\n  "segments": 40\n')
    cases.append(('a malformed scene', malformed, [cli_error(cli, malformed).replace(malformed, '/drop/malformed.json')]))
    # Nested 300 000 deep (600 kB): the library refuses more than 64 levels.
    deep = os.path.join(workdir, 'deep.json')
    with open(deep, 'w') as f:
        f.write('{"objects": ' + '[' * 300000 + ']' * 300000 + '}')
    cases.append(('a scene nested 300 000 deep', deep, [cli_error(cli, deep).replace(deep, '/drop/deep.json')]))
    # Over the page's size limit (1 MB): refused before anything reads it.
    big = os.path.join(workdir, 'big.json')
    with open(big, 'w') as f:
        f.write('{"objects": [' + ','.join(['{"mesh": {"primitive": "cube"}}'] * 40000) + ']}')
    cases.append(('a 1.2 MB scene', big, ['big.json', 'up to 1 MB']))
    # A scene naming a large mesh broken on its last line, given with it: the worker's parse spans frames.
    named = os.path.join(workdir, 'names-broken.json')
    with open(named, 'w') as f:
        json.dump({'objects': [{'mesh': 'broken-large.obj'}]}, f)
    cases.append(('a scene naming a large broken OBJ', named + '\n' + os.path.join(workdir, 'broken-large.obj'),
                  ['/drop/broken-large.obj:150002:']))
    gaps = []
    for what, path, expected in cases:
        loaded, t = timed_drop(driver, path, spanning=False)
        check(loaded['error'] and all(e in loaded['status'] for e in expected) and 'the scene shown is unchanged' in loaded['status'],
              f'{what}: the page said {loaded["status"]!r}, expected it to hold {expected}')
        check(page_pixels(driver) == kept, f'{what} changed the image')
        check(call(driver, 'return phong.sceneJson();') == kept_scene, f'{what} changed the scene')
        check(t['longest'] < 100, f'{what}: the page held for {t["longest"]:.1f} ms')
        print(f'ok: {what}: "{loaded["status"]}"; the longest gap between frames {t["longest"]:.1f} ms '
              f'({t["frames"]} frames while parsing), the image and scene unchanged')
        gaps.append(t['longest'])
    # An edit is parsed on the page's thread, under the same limit: refused at once, the scene kept.
    refused = call(driver, 'try { phong.set("objects[0].mesh", {primitive: "sphere", segments: 4000, rings: 4000}); '
                           'return null; } catch (e) { return e.message; }')
    check(refused and 'too finely divided' in refused and "the page's limit" in refused, f'a 4000 × 4000 sphere by phong.set: {refused!r}')
    check(page_pixels(driver) == kept and call(driver, 'return phong.sceneJson();') == kept_scene, 'a refused edit changed the scene')
    print(f'ok: phong.set of a 4000 × 4000 sphere: "{refused}", the scene unchanged')
    return gaps


def cli_error(cli, path):
    """The message `phong render` gives for a scene file it refuses (without its "phong: error: ")."""
    r = subprocess.run([cli.phong, 'render', path, '-o', os.path.join(cli.workdir, 'refused.png')], env=cli.env,
                       capture_output=True, text=True, timeout=60)
    check(r.returncode != 0, f'phong render took {path}')
    return r.stderr.strip().removeprefix('phong: error: ')


def timed_drop(driver, path, spanning=True):
    """`path` given to the file input while every animation frame is recorded with the status shown: the page's
    answer, and the frames from the file's arrival to the worker's answer (the status "parsing …"). `spanning`:
    the parse must span frames (a large file); else the longest gap runs to the first frame after the answer
    (a refusal: the message is shown within it)."""
    call(driver, """window.__frames = []; window.__stopFrames = false; const s = document.getElementById('status');
                    (function tick() { window.__frames.push([performance.now(), s.textContent]);
                                       if (!window.__stopFrames) requestAnimationFrame(tick); })();""")
    loaded = dropped(driver, path)
    frames = call(driver, 'await new Promise(r => requestAnimationFrame(r)); window.__stopFrames = true; return window.__frames;')
    waiting = [i for i, (_, text) in enumerate(frames) if text == '(waiting)']
    parsing = [i for i, (_, text) in enumerate(frames) if text.startswith('parsing ')]
    check(waiting and (len(parsing) >= 2 or not spanning), f'the parse of {path} did not span frames ({len(parsing)} frames while parsing)')
    first = waiting[-1]
    last = parsing[-1] if spanning else len(frames) - 1
    return loaded, {'longest': max(frames[i][0] - frames[i - 1][0] for i in range(first + 1, last + 1)),
                    'parse_ms': frames[last][0] - frames[parsing[0]][0] if parsing else 0, 'frames': len(parsing),
                    'after_ms': max((frames[i][0] - frames[i - 1][0] for i in range(last + 1, len(frames))), default=float('nan'))}


def dropped(driver, path):
    """Gives `path` to the page's file input and waits for the page's answer: {error, status}."""
    driver.execute_script('const f = document.getElementById("file"); f.hidden = false; f.value = "";'
                          'document.getElementById("status").textContent = window.__status = "(waiting)";')
    driver.find_element('id', 'file').send_keys(path)
    for _ in range(200):
        s = driver.execute_script('const s = document.getElementById("status");'
                                  'return s.textContent !== window.__status && !/^(loading|parsing|drawing) /.test(s.textContent) '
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
    parser.add_argument('--screenshot', default=os.path.join(REPO, 'docs', 'web.png'),
                        help='where the screenshot goes (default: docs/web.png, the README\'s)')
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
