// explore.mjs: fingercap explore in a real browser (Debian's Chromium, driven by playwright-core;
// no browser download). Run from the repository's top folder:
//
//   node tests/browser/explore.mjs [--bench] [--fingercap PATH] [--out DIR]
//
// The test starts the server on a free port, loads the page and checks what a user sees against
// the command line: angles after FDP = weight 10 N equal `fingercap solve --json` within 0.01 deg,
// a slider dragged through several values ends where the command line says, the force set's
// volume is the one `fingercap forces --json` prints, switching model and contact works, a
// screenshot is saved; then the API's errors, path traversal, an oversized request, concurrent
// requests from several clients, and Ctrl-C. Prints "explore: N passed, M failed"; exit 1 on a
// failure. --bench measures the round trip (slider event -> solve -> JSON -> drawn frame) and the
// force set's and prints `bench: explore_solve_roundtrip_ms` and `bench: explore_forces_ms`.
import { spawn, execFileSync } from 'node:child_process';
import net from 'node:net';
import { mkdirSync, existsSync, statSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const require = createRequire(import.meta.url);
const root = path.resolve(path.dirname(new URL(import.meta.url).pathname), '..', '..');
const { chromium } = require(path.join(root, 'web', 'node_modules', 'playwright-core'));

const argv = process.argv.slice(2);
const opt = (name, def) => { const i = argv.indexOf(name); return i >= 0 ? argv[i + 1] : def; };
const bench = argv.includes('--bench');
const exe = path.resolve(opt('--fingercap', process.env.FINGERCAP || path.join(root, 'fingercap')));
const out = opt('--out', `/tmp/fc_explore_test_${process.pid}`);
mkdirSync(out, { recursive: true });

let passed = 0, failed = 0;
function check(ok, what, detail = '') {
  if (ok) passed++;
  else { failed++; console.error(`FAIL ${what}${detail ? ': ' + detail : ''}`); }
}
const cli = (...args) => JSON.parse(execFileSync(exe, args, { encoding: 'utf8' }));

// ---------------------------------------------------------------- the server
function startServer() {
  return new Promise((resolve, reject) => {
    const srv = spawn(exe, ['explore', '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
    process.on('exit', () => { if (srv.exitCode === null) srv.kill('SIGKILL'); }); /* none left behind, whatever happens */
    let text = '';
    srv.stdout.on('data', (d) => {
      text += d;
      const m = text.match(/http:\/\/[0-9.]+:\d+\//);
      if (m) resolve({ srv, url: m[0], log: () => text });
    });
    srv.stderr.on('data', (d) => { text += d; });
    srv.on('exit', (code) => reject(new Error(`the server exited (${code}): ${text}`)));
    setTimeout(() => reject(new Error('the server did not start: ' + text)), 10000);
  });
}

const launch = () => chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});

async function idle(page) {
  // the page is idle when no solve is in flight or pending
  await page.waitForFunction(() => window.fcIdle === true, null, { timeout: 15000 });
}

async function setTendon(page, name, kind, value) {
  await page.selectOption('#kind_' + name, kind);
  if (value !== undefined) await page.fill('#val_' + name, String(value)), await page.dispatchEvent('#val_' + name, 'change');
  await idle(page);
}

async function angles(page) {
  const a = {};
  for (const j of ['ab', 'mcp', 'pip', 'dip']) a[j] = Number(await page.textContent('#ang_' + j));
  return a;
}

function within(a, b, tol) { return ['ab', 'mcp', 'pip', 'dip'].every((j) => Math.abs(a[j] - b[j]) <= tol); }

async function run() {
  const { srv, url } = await startServer();
  const browser = await launch();
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 850 } });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(url);
    await page.waitForFunction(() => window.fcReady === true, null, { timeout: 20000 });
    check((await page.textContent('#status')).startsWith('converged'), 'the first solve converges');

    if (bench) {
      await setTendon(page, 'FDP', 'weight', 5);
      const times = [];
      for (let i = 0; i < 60; i++) {
        const before = await page.evaluate(() => window.fcTimings.solve.length);
        await page.evaluate((v) => { const s = document.getElementById('slide_FDP'); s.value = v; s.dispatchEvent(new Event('input')); }, 5 + (i % 20));
        await page.waitForFunction((n) => window.fcTimings.solve.length > n, before);
        times.push(await page.evaluate(() => window.fcTimings.solve[window.fcTimings.solve.length - 1]));
      }
      times.sort((x, y) => x - y);
      const med = (a) => { const b = [...a].sort((x, y) => x - y); return b[b.length >> 1]; };
      const tm = await page.evaluate(() => window.fcTimings);
      console.log(`explore: of which the request (solve + JSON + fetch) ${med(tm.fetch.slice(-60)).toFixed(2)} ms, building and drawing the scene ${med(tm.draw.slice(-60)).toFixed(2)} ms (median; Chromium's software WebGL)`);
      console.log(`bench: explore_solve_roundtrip_ms ${times[times.length >> 1].toFixed(2)} (median of 60 slider events; p90 ${times[Math.floor(0.9 * times.length)].toFixed(2)}; target < 16)`);
      await page.check('#show_compliant');
      await page.check('#show_static');
      const ft = [];
      for (let i = 0; i < 20; i++) {
        const before = await page.evaluate(() => window.fcTimings.forces.length);
        await page.evaluate((v) => { const s = document.getElementById('slide_FDP'); s.value = v; s.dispatchEvent(new Event('input')); }, 6 + i);
        await page.waitForFunction((n) => window.fcTimings.forces.length > n, before, { timeout: 20000 });
        ft.push(await page.evaluate(() => window.fcTimings.forces[window.fcTimings.forces.length - 1]));
      }
      ft.sort((x, y) => x - y);
      console.log(`bench: explore_forces_ms ${ft[ft.length >> 1].toFixed(2)} (median of 20: solve then both force sets drawn; target < 100)`);
      srv.kill('SIGINT'); /* no server left behind */
      return;
    }

    // FDP as a 10 N weight: the angles shown are the command line's
    await setTendon(page, 'FDP', 'weight', 10);
    const shown = await angles(page);
    const ref = cli('solve', '--from', 'flexed', 'FDP=weight:10', '--json').q_deg;
    check(within(shown, ref, 0.01), 'FDP weight 10 N: the angles equal fingercap solve --json within 0.01 deg', JSON.stringify({ shown, ref }));
    // and the command box's command gives those angles too
    const cmd = (await page.inputValue('#cmdline')).trim();
    check(cmd.startsWith('fingercap solve') && cmd.includes('FDP=weight:10'), 'the command box shows the solve', cmd);
    const words = cmd.split(/\s+/).slice(1);
    check(within(shown, cli(...words).q_deg, 0.01), 'the command box\'s command reproduces the angles');
    // a tendon loaded above its maximal force is flagged on the page, and only then
    check((await page.textContent('#overfmax')) === '', 'FDP 10 N: no tendon flagged above its maximal force');
    await setTendon(page, 'FDP', 'weight', 200);
    check(/above maximal force: FDP \(max 143\.5 N\)/.test(await page.textContent('#overfmax')), 'FDP 200 N: flagged above its 143.5 N', await page.textContent('#overfmax'));
    await setTendon(page, 'FDP', 'weight', 10);

    // a slider dragged through several values: the page follows and ends where the last value is
    for (const v of [12, 18, 25, 31, 40, 55, 20]) await page.evaluate((x) => { const s = document.getElementById('slide_FDP'); s.value = x; s.dispatchEvent(new Event('input')); }, v);
    await idle(page);
    const after = await angles(page);
    const ref20 = cli('solve', '--from', 'flexed', 'FDP=weight:20', '--json').q_deg;
    check(within(after, ref20, 0.01), 'after a drag through 12..55 N the page shows the last value (20 N)', JSON.stringify({ after, ref20 }));

    {
      /* the posture reached is shown as the posture (the start posture is its own, labelled input),
         the tendons are named in the scene, the base frame's axes are drawn and named, and an
         element under the pointer says what it is */
      const reached = await page.textContent('#reached');
      const r = /reached: ab ([-0-9.]+), mcp ([-0-9.]+), pip ([-0-9.]+), dip ([-0-9.]+) deg/.exec(reached);
      check(r && Math.abs(Number(r[2]) - ref20.mcp) < 0.06 && Math.abs(Number(r[3]) - ref20.pip) < 0.06,
        'the reached posture is shown, as the command line reaches it', `${reached} vs ${JSON.stringify(ref20)}`);
      check(Number(await page.inputValue('#q_mcp')) !== Number(r && r[2]), 'the start angles are not the reached ones (their own input)');
      const labels = await page.evaluate(() => window.fcLabels());
      check(['FDP', 'FDS', 'ED', 'LUM', 'DI', 'PI'].every((t) => labels['tendon:' + t] === t), 'every tendon is named in the scene', JSON.stringify(labels));
      check(labels['axis:x distal'] && labels['axis:y palmar'] && labels['axis:z radial'], 'the base frame\'s axes are named', JSON.stringify(labels));
      const at = await page.evaluate(() => window.fcScreenOf('E', 0.1)); /* ED's, where no other runs */
      await page.mouse.move(at.x, at.y);
      await page.waitForFunction(() => !document.getElementById('tooltip').hidden, null, { timeout: 5000 }).catch(() => {});
      const tip = await page.textContent('#tooltip');
      check(/^ED \(element E\): [0-9.]+ N/.test(tip), 'hovering ED\'s element names it with its tension', tip);
      await page.mouse.move(1, 1);
    }
    {
      /* in contact the tip force is drawn with its value, the command line's */
      await page.selectOption('#contact', 'pin');
      await idle(page);
      const labels = await page.evaluate(() => window.fcLabels());
      const ref = cli('solve', '--from', 'flexed', '--contact', 'pin', 'FDP=weight:20', '--json');
      const f = ref.tip_force_N.base, norm = Math.hypot(f[0], f[1], f[2]);
      check(labels.tipforce === `${norm.toPrecision(3)} N`, 'the tip force is labelled with the command line\'s value', `${labels.tipforce} vs ${norm}`);
      await page.selectOption('#contact', 'none');
      await idle(page);
    }
    // the force set at the current posture: its volume is the command line's
    await page.check('#show_compliant');
    await page.waitForFunction(() => /volume/.test(document.getElementById('forces_info').textContent), null, { timeout: 20000 });
    const info = await page.textContent('#forces_info');
    const vol = Number(info.match(/compliant: volume ([0-9.e+]+)/)[1]);
    const post = ['ab', 'mcp', 'pip', 'dip'].map((j) => after[j].toFixed(4)).join(',');
    const fref = cli('forces', '--posture', post, '--contact', 'pin', '--samples', '1', '--json').compliant.volume_N3;
    check(Math.abs(vol - fref) <= 2e-3 * fref, 'the compliant force set\'s volume is fingercap forces\' (4 digits)', `${vol} vs ${fref}`);
    await page.check('#show_static');
    await page.waitForFunction(() => /static \(torque map of 10 N\): volume/.test(document.getElementById('forces_info').textContent), null, { timeout: 20000 });
    check(true, 'the static force set is drawn');
    {
      /* beside the torque map's maxima, the exact static ones (above it at this posture's palmar) */
      const t = await page.textContent('#forces_info');
      const ex = /exact static strict maxima over the slack patterns \(N\): palmar ([0-9.]+)/.exec(t), tm = /torque map of 10 N\): volume [^;]*; strict maxima \(N\): palmar ([0-9.]+)/.exec(t);
      check(ex && tm && Number(ex[1]) > 0 && Number(tm[1]) > 0, `the exact static maxima shown beside the torque map's (${t})`);
    }
    {
      /* paralysis: the intrinsics taken out, as fingercap forces --without takes them out; the exact palmar
         maximum the page shows is the command line's */
      await page.fill('#without', 'LUM,DI,PI');
      await page.dispatchEvent('#without', 'change');
      await page.waitForFunction(() => /without LUM,DI,PI/.test(document.getElementById('forces_info').textContent), null, { timeout: 20000 });
      await page.waitForFunction(() => /exact static strict maxima/.test(document.getElementById('forces_info').textContent), null, { timeout: 20000 });
      const t = await page.textContent('#forces_info');
      const ref = cli('forces', '--posture', post, '--contact', 'pin', '--samples', '1', '--without', 'LUM,DI,PI', '--json');
      const pv = Number(/compliant: volume ([0-9.e+]+)/.exec(t)[1]);
      check(Math.abs(pv - ref.compliant.volume_N3) <= 2e-3 * ref.compliant.volume_N3,
        'paralysed: the compliant volume is fingercap forces --without\'s', `${pv} vs ${ref.compliant.volume_N3}`);
      const ex = /exact static strict maxima over the slack patterns \(N\): palmar ([0-9.]+|none)/.exec(t);
      const rp = ref.exact.max_strict_N.palmar;
      check(ex && (rp ? Math.abs(Number(ex[1]) - rp.force) < 0.006 : ex[1] === 'none'),
        'paralysed: the exact palmar maximum is the command line\'s', `${ex && ex[1]} vs ${rp && rp.force}`);
      check((await page.inputValue('#cmdline_forces')).includes('--without LUM,DI,PI'), 'the forces command box names the paralysis');
      await page.fill('#without', '');
      await page.dispatchEvent('#without', 'change');
      await page.waitForFunction(() => !/without /.test(document.getElementById('forces_info').textContent), null, { timeout: 20000 });
      /* tension bounds: the same compliant set as a --bounds file */
      await page.fill('#bounds', 'FDP_max_N=20 DI_min_N=2');
      await page.dispatchEvent('#bounds', 'change');
      await page.waitForFunction(() => /bounds FDP_max_N=20/.test(document.getElementById('forces_info').textContent), null, { timeout: 20000 });
      const tb = await page.textContent('#forces_info');
      const bfile = path.join(out, 'b.ini');
      writeFileSync(bfile, '[bounds]\nFDP_max_N = 20\nDI_min_N = 2\n');
      const rb = cli('forces', '--posture', post, '--contact', 'pin', '--samples', '1', '--bounds', bfile, '--json');
      const bv = Number(/compliant: volume ([0-9.e+]+)/.exec(tb)[1]);
      check(Math.abs(bv - rb.compliant.volume_N3) <= 2e-3 * rb.compliant.volume_N3,
        'bounded: the compliant volume is fingercap forces --bounds\'s', `${bv} vs ${rb.compliant.volume_N3}`);
      await page.fill('#bounds', '');
      await page.dispatchEvent('#bounds', 'change');
      await page.waitForFunction(() => !/bounds /.test(document.getElementById('forces_info').textContent), null, { timeout: 20000 });
    }
    await page.check('#show_reach');
    await page.waitForFunction(() => !document.getElementById('reach').hidden, null, { timeout: 20000 });

    // another model and contact
    await page.selectOption('#model', 'brook');
    await idle(page);
    await page.selectOption('#contact', 'weld');
    await idle(page);
    check((await page.textContent('#status')).startsWith('converged'), 'brook, welded: converged', await page.textContent('#status'));
    const bc = (await page.inputValue('#cmdline')).trim();
    check(bc.includes('--model brook') && bc.includes('--contact weld'), 'the command box follows the model and contact', bc);
    check(within(await angles(page), cli(...bc.split(/\s+/).slice(1)).q_deg, 0.01), 'brook, welded: the angles are the command line\'s');
    await page.screenshot({ path: path.join(out, 'explore.png') });
    check(existsSync(path.join(out, 'explore.png')) && statSync(path.join(out, 'explore.png')).size > 10000, 'a screenshot is saved', path.join(out, 'explore.png'));
    // the page's calls go over its WebSocket; without it (closed) they are fetches, the same answers
    check(await page.evaluate(() => window.fcTransport) === 'websocket', 'the page calls the API over its WebSocket');
    const overSocket = await angles(page);
    await page.evaluate(() => window.fcDropSocket());
    await page.waitForFunction(() => window.fcTransport === 'fetch');
    await page.evaluate(() => window.fcSolve());
    await idle(page);
    check((await page.textContent('#status')).startsWith('converged') && within(await angles(page), overSocket, 1e-9), 'without the socket: the same state by fetch');
    await page.waitForFunction(() => window.fcTransport === 'websocket', null, { timeout: 10000 }).catch(() => {});
    check(await page.evaluate(() => window.fcTransport) === 'websocket', 'the page opens a new socket after losing one');
    // a value the server refuses (a pull beyond 100 mm): the error shows, the last state stays drawn
    await page.selectOption('#kind_FDS', 'pull');
    await page.fill('#val_FDS', '150');
    await page.dispatchEvent('#val_FDS', 'change');
    await idle(page);
    check(/error|stale/.test(await page.textContent('#status')), 'a bad value: the status says so, the last state stays drawn', await page.textContent('#status'));
    check(errors.length === 0, 'no script error in the page', errors.join('; '));
  } finally {
    await browser.close();
  }

  // ---------------------------------------------------------------- the API from a script
  const get = async (p) => { const r = await fetch(url + p.replace(/^\//, '')); let body = null; try { body = await r.json(); } catch (e) { /* not JSON */ } return { status: r.status, body }; };
  let r = await get('/api/solve?FDP=weight:abc');
  check(r.status === 400 && /expected weight:N/.test(r.body.error), 'a bad spec: 400 with the message', JSON.stringify(r));
  r = await get('/api/solve?SPAM=1');
  check(r.status === 400 && /unknown argument/.test(r.body.error), 'an unknown argument: 400');
  r = await get('/api/solve?model=../../../etc/passwd');
  check(r.status === 400 && /no path/.test(r.body.error), 'a model path outside the folder: refused');
  r = await get('/api/solve?model=edc_eip&EDC=weight:5');
  check(r.status === 200 && r.body.converged === true, 'a model of the models folder by name');
  r = await get('/api/solve?friction=1&FDP=weight:5');
  check(r.status === 400 && /has no joint friction/.test(r.body.error), 'friction asked of a set without friction values: 400', JSON.stringify(r));
  r = await get('/api/solve?model=act&friction=1&FDP=weight:5');
  check(r.status === 200 && r.body.converged === true, 'friction with the act set: solved', JSON.stringify(r).slice(0, 200));
  for (const p of ['/vendor/addons/../../../../etc/passwd', '/vendor/addons/%2e%2e/%2e%2e/package.json', '/..%2f..%2fetc/passwd', '/web/index.html', '/api/nothing'])
    check((await get(p)).status === 404, 'refused: ' + p);
  r = await get('/api/solve?from=' + 'x'.repeat(100000));
  check(r.status >= 400 && r.status < 500, 'an oversized request: refused', String(r.status));
  check((await get('/api/solve?FDP=weight:3')).status === 200, 'the server keeps serving after bad requests');
  const post = await fetch(url + 'api/solve', { method: 'POST', body: 'x' });
  check(post.status === 405, 'POST: 405');
  // several clients at once: each answer is its own request's
  const loads = [2, 4, 6, 8, 10, 12, 14, 16];
  const par = await Promise.all(loads.map((w) => get(`/api/solve?from=flexed&contact=pin&FDP=weight:${w}`)));
  const seq = [];
  for (const w of loads) seq.push(await get(`/api/solve?from=flexed&contact=pin&FDP=weight:${w}`));
  check(par.every((x, i) => JSON.stringify(x.body.q_deg) === JSON.stringify(seq[i].body.q_deg) && x.body.tension_N.P === loads[i]), 'concurrent requests are independent');
  // the WebSocket: refused from another origin; a session held open while the server stops
  const port = Number(new URL(url).port);
  const upgrade = (origin) => new Promise((res) => {
    const c = net.connect(port, '127.0.0.1', () => c.write(`GET /api/ws HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
      `Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\nOrigin: ${origin}\r\n\r\n`));
    let t = '';
    c.on('data', (d) => { t += d; if (t.includes('\r\n\r\n')) res({ c, status: Number(t.split(' ')[1]) }); });
    c.on('error', () => res({ c, status: 0 }));
  });
  const evil = await upgrade('http://evil.example');
  check(evil.status === 403, 'a WebSocket from another origin: 403', String(evil.status));
  evil.c.destroy();
  const held = await upgrade(`http://127.0.0.1:${port}`);
  check(held.status === 101, 'a WebSocket from the page\'s origin: 101', String(held.status));
  const heldClosed = new Promise((res) => held.c.on('close', res));
  // Ctrl-C stops the server cleanly
  const stopped = new Promise((res) => srv.on('exit', (code, sig) => res({ code, sig })));
  srv.kill('SIGINT');
  const st = await stopped;
  check(st.code === 0, 'Ctrl-C stops the server (exit 0), a WebSocket session open', JSON.stringify(st));
  await heldClosed;
}

run().then(() => {
  if (!bench) console.log(`explore: ${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}).catch((e) => { console.error('explore: ' + (e.stack || e.message)); process.exit(1); });
