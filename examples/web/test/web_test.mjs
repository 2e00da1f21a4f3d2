// web_test.mjs: the viewer in a real browser (Debian's chromium, headless, WebGL2 on SwiftShader) and nkc's
// KTX2 files read by someone else's reader (npm ktx-parse). Run by ctest (tests/web/CMakeLists.txt):
//   node examples/web/test/web_test.mjs --nkrender BIN --nkenv BIN --out DIR
// Prints one line per check and 'N passed, N failed'; exits non-zero on any failure.
import fs from 'node:fs';
import path from 'node:path';
import {execFileSync} from 'node:child_process';
import {fileURLToPath} from 'node:url';
import * as THREE from 'three';
import {EXRLoader} from 'three/addons/loaders/EXRLoader.js';
import {read as readKtx2, write as writeKtx2} from 'ktx-parse';
import {startServer} from '../serve.mjs';
import {launch, openView} from './browser.mjs';
import {ciede2000, srgbToLab, SHARMA_PAIRS} from './colour.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const generated = path.resolve(here, '..', '..', '..', 'generated');
const SIZE = 128;  // the test views: SIZE x SIZE, a unit sphere at the origin seen from (0, 0, 4), fov 30 degrees
const VK_FORMAT_R16G16B16A16_SFLOAT = 97;

let passed = 0, failed = 0;
const t0 = Date.now();
function check(name, ok, detail) {
  console.log(`${ok ? "PASS" : "FAIL"} ${name}: ${detail} [${((Date.now() - t0) / 1000).toFixed(1)} s]`);
  ok ? ++passed : ++failed;
}

function parseArgs(argv) {
  const opts = {};
  for (let i = 0; i < argv.length; i += 2) {
    if (!['--nkrender', '--nkenv', '--out'].includes(argv[i]) || argv[i + 1] === undefined)
      throw new Error(`web_test.mjs: unknown or incomplete option '${argv[i]}' (expected --nkrender BIN --nkenv BIN --out DIR)`);
    opts[argv[i].slice(2)] = argv[i + 1];
  }
  for (const key of ['nkrender', 'nkenv', 'out']) if (!opts[key]) throw new Error(`web_test.mjs: --${key} is required`);
  return opts;
}

function readExr(file, type) {
  const bytes = fs.readFileSync(file);
  return new EXRLoader().setDataType(type).parse(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length));
}

// Every .ktx2 nkc wrote: ktx-parse reads it, it is one level of RGBA16F, its texels are the half EXR's texels
// (EXRLoader stores the last scanline first: rows compared in file order), and ktx-parse writes it back
// byte-identically.
function checkKtx2() {
  const files = fs.readdirSync(generated).filter((f) => f.endsWith('.ktx2')).sort();
  check('ktx2 files', files.length >= 3, `${files.length} .ktx2 in generated/`);
  for (const file of files) {
    const bytes = new Uint8Array(fs.readFileSync(path.join(generated, file)));
    const c = readKtx2(bytes);
    const exr = readExr(path.join(generated, file.replace(/\.ktx2$/, '.exr')), THREE.HalfFloatType);
    const level = c.levels[0].levelData;
    const texels = new Uint16Array(level.buffer, level.byteOffset, level.byteLength / 2);
    const w = c.pixelWidth, h = c.pixelHeight;
    let mismatches = exr.width === w && exr.height === h && texels.length === w * h * 4 ? 0 : -1;
    for (let y = 0; mismatches >= 0 && y < h; ++y)
      for (let i = 0; i < w * 4; ++i) if (texels[y * w * 4 + i] !== exr.data[(h - 1 - y) * w * 4 + i]) ++mismatches;
    const kv = c.keyValue.KTXorientation;  // ktx-parse decodes the keys it knows into strings
    const orientation = (typeof kv === 'string' ? kv : new TextDecoder().decode(kv)).replace(/\0+$/, '');
    const rewritten = writeKtx2(c, {keepWriter: true});
    const same = rewritten.length === bytes.length && rewritten.every((b, i) => b === bytes[i]);
    check(`ktx-parse ${file}`,
          c.vkFormat === VK_FORMAT_R16G16B16A16_SFLOAT && c.levels.length === 1 && c.supercompressionScheme === 0 &&
              orientation === 'rd' && mismatches === 0 && same,
          `vkFormat ${c.vkFormat}, ${w}x${h}, ${c.levels.length} level, orientation '${orientation}', ` +
              `${mismatches} texels differ from the half EXR, re-serialised ${same ? 'byte-identical' : 'DIFFERENT'}`);
  }
}

function checkCiede2000() {
  const worst = Math.max(...SHARMA_PAIRS.map((p) => Math.abs(ciede2000(p.slice(0, 3), p.slice(3, 6)) - p[6])));
  check('CIEDE2000 on Sharma et al.\'s pairs', worst < 5e-5, `${SHARMA_PAIRS.length} pairs, worst error ${worst.toExponential(2)}`);
}

// Where pixel (i, j) (j from the bottom) of the test view meets the unit sphere: null outside `inner` of its
// radius, else the cosine between the normal and the view direction.
function sphereMu(i, j, inner = 0.97) {
  const t = Math.tan((15 * Math.PI) / 180);
  const d = new THREE.Vector3(((2 * (i + 0.5)) / SIZE - 1) * t, ((2 * (j + 0.5)) / SIZE - 1) * t, -1).normalize();
  const o = new THREE.Vector3(0, 0, 4);
  const b = o.dot(d), miss = o.lengthSq() - b * b;
  if (miss > inner * inner) return null;
  const hit = o.clone().addScaledVector(d, -b - Math.sqrt(1 - miss));
  return -hit.dot(d);
}

const pixel = (img, i, j) => [0, 1, 2].map((c) => img.data[(j * img.width + i) * 4 + c]);
const centre = (img) => pixel(img, img.width / 2, img.height / 2);  // a texel next to the exact centre: μ > 0.9999
const fmt = (v) => v.map((x) => x.toFixed(4)).join(', ');

const UNIFORM = 'env=uniform&object=sphere&ui=0&display=off';

function checkErrors(what, errors) {
  check(`no console error (${what})`, errors.length === 0, errors.length ? errors.join(' | ') : 'none');
}

async function checkStudio(browser, url, out) {
  const {page, errors} = await openView(browser, `${url}?metal=gold&roughness=0.35&model=split&env=studio`, {width: 800, height: 450});
  await page.screenshot({path: path.join(out, 'viewer_split_gold.png')});
  await page.evaluate(() => window.nk.show({metal: 'anodised_titanium', film: 60, roughness: 0.2}));
  await page.screenshot({path: path.join(out, 'viewer_split_anodised_titanium.png')});
  const materials = await page.evaluate(() => window.nk.manifest.materials.length);
  await page.close();
  checkErrors(`studio, split view, ${materials} materials, screenshots in ${out}`, errors);
}

// Every catalog metal and coating draws through nkc's tables: finite values, and the sphere's centre lit
// (neither black nor the white background).
async function checkEveryMaterial(page) {
  const stats = await page.evaluate(() => window.nk.manifest.materials.map((m) => m.name).map((metal) => {
    window.nk.show({metal, roughness: 0.4, model: 'nkc', ms: true});
    const {width, height, data} = window.nk.readLinear();
    const centre = [0, 1, 2].map((c) => data[((height / 2) * width + width / 2) * 4 + c]);
    return {metal, finite: data.every(Number.isFinite), centre};
  }));
  const lit = (rgb) => rgb.some((v) => v > 0.02) && rgb.some((v) => v < 0.999);
  const bad = stats.filter((s) => !s.finite || !lit(s.centre));
  check('every material draws', stats.length > 30 && bad.length === 0,
        `${stats.length} materials, ${bad.length} with non-finite or unlit pixels ${bad.map((s) => s.metal).join(' ')}`);
}

// A smooth metal in a uniform white environment reads its F0 at the centre.
async function checkF0(show, manifest) {
  for (const metal of ['gold', 'copper', 'silver', 'chromium', 'iron']) {
    const img = await show({metal, roughness: 0, model: 'nkc', ms: true});
    const got = centre(img), want = manifest.materials.find((m) => m.name === metal).f0;
    const worst = Math.max(...got.map((g, c) => Math.abs(g / want[c] - 1)));
    check(`F0 at the centre, ${metal}`, worst < 0.01, `page ${fmt(got)}, manifest ${fmt(want)}, worst ${(100 * worst).toFixed(2)}%`);
  }
  // A coating through nk_film: anodised titanium at 150 nm (a row of its table) reads that row's μ = 1 texel.
  const coated = manifest.materials.find((m) => m.name === 'anodised_titanium').film;
  const film = readKtx2(new Uint8Array(fs.readFileSync(path.join(generated, 'anodised_titanium_film_half.ktx2'))));
  const row = ((150 - coated.thickness_nm[0]) / (coated.thickness_nm[1] - coated.thickness_nm[0])) * (film.pixelHeight - 1);
  const lv = film.levels[0].levelData, texels = new DataView(lv.buffer, lv.byteOffset);
  const want = [0, 1, 2].map((c) => halfBits(texels.getUint16((row * film.pixelWidth * 4 + c) * 2, true)));
  const got = centre(await show({metal: 'anodised_titanium', film: 150, roughness: 0, model: 'nkc', ms: true}));
  const worst = Math.max(...got.map((g, c) => Math.abs(g / want[c] - 1)));
  check('F0 at the centre, anodised titanium at 150 nm', Number.isInteger(row) && worst < 0.01,
        `page ${fmt(got)}, film table row ${row} ${fmt(want)}, worst ${(100 * worst).toFixed(2)}%`);
}

// The query string alone chooses the view, and the EXR path (EXRLoader into a half-float DataTexture) gives the
// same texels as the KTX2 path.
async function checkQueryAndLoaders(browser, url, show) {
  const query = `metal=copper&roughness=0.5&model=nkc&${UNIFORM}&tex=exr`;
  const {page, errors} = await openView(browser, `${url}?${query}`, {width: SIZE, height: SIZE});
  const fromQuery = await page.evaluate(() => window.nk.readLinear());
  await page.close();
  checkErrors(query, errors);
  const shown = await show({metal: 'copper', roughness: 0.5, model: 'nkc', ms: true});
  const differ = fromQuery.data.filter((v, i) => v !== shown.data[i]).length;
  check('?query view (EXR tables) = nk.show view (KTX2 tables)', differ === 0, `${differ} of ${shown.data.length} values differ`);
}

// nkrender's view of the same sphere: same camera, uniform white environment, roughness α = r². At 256 spp its
// noise is most of the difference when rough (64 spp: mean ΔE00 0.68 at r = 0.5, 256: 0.38).
function renderReference(opts, metal, r) {
  const scene = {
    camera: {position: [0, 0, 4], look_at: [0, 0, 0], up: [0, 1, 0], fov: 30},
    environment: [1, 1, 1],
    objects: [{type: 'sphere', center: [0, 0, 0], radius: 1, material: {metal, roughness: r * r}}],
  };
  const base = path.join(opts.out, `nkrender_${metal}_r${r}`);
  fs.writeFileSync(base + '.json', JSON.stringify(scene, null, 1));
  execFileSync(opts.nkrender, [base + '.json', '--materials', path.join(generated, 'manifest.json'), '--width', String(SIZE),
                               '--height', String(SIZE), '--spp', r === 0 ? '4' : '256', '-q', '-o', base]);
  return readExr(base + '.exr', THREE.FloatType);
}

async function checkAgainstNkrender(show, opts) {
  for (const [metal, roughnesses] of [['gold', [0, 0.5, 1]], ['copper', [0, 0.5]]]) {
    for (const r of roughnesses) {
      const ref = renderReference(opts, metal, r);
      const img = await show({metal, roughness: r, model: 'nkc', ms: true});
      let sum = 0, n = 0, worst = 0;
      for (let j = 0; j < SIZE; ++j)
        for (let i = 0; i < SIZE; ++i) {
          if (sphereMu(i, j) === null) continue;
          const de = ciede2000(srgbToLab(pixel(img, i, j)), srgbToLab(pixel(ref, i, j)));
          sum += de;
          ++n;
          worst = Math.max(worst, de);
        }
      check(`page vs nkrender, ${metal} r = ${r}`, n > 5000 && sum / n < 1,
            `mean ΔE00 ${(sum / n).toFixed(3)} over ${n} sphere pixels (max ${worst.toFixed(2)})`);
      const three = await show({metal, roughness: r, model: 'three', ms: true});
      console.log(`INFO ${metal} r = ${r} at the centre: page (nkc) ${fmt(centre(img))}, nkrender ${fmt(centre(ref))}, ` +
                  `three.js metalness ${fmt(centre(three))}`);
    }
  }
}

// The white furnace, F = 1 at roughness 1: with Kulla-Conty's lobe every angle reads 1; without it the centre
// reads E(μ = 1, r = 1), the GGX albedo, here from the rough KTX2's block 0 through ktx-parse.
async function checkFurnace(show, manifest) {
  const furnace = {metal: 'furnace', roughness: 1};
  const line = (img) => {
    const samples = [];
    for (let i = SIZE / 2; i < SIZE; ++i) {
      const mu = sphereMu(i, SIZE / 2, 0.999);
      if (mu !== null) samples.push({mu, v: pixel(img, i, SIZE / 2)[1]});
    }
    return samples;
  };
  const comp = line(await show({...furnace, model: 'nkc', ms: true}));
  const worst = comp.reduce((a, s) => (Math.abs(s.v - 1) > Math.abs(a.v - 1) ? s : a));
  check('furnace with compensation', comp.length > 30 && Math.abs(worst.v - 1) < 0.02,
        `${comp.length} angles from μ = 1 to ${comp[comp.length - 1].mu.toFixed(3)}, worst ${worst.v.toFixed(4)} at μ = ${worst.mu.toFixed(3)}`);

  const rough = readKtx2(new Uint8Array(fs.readFileSync(path.join(generated, 'metals_rough_half.ktx2'))));
  const w = rough.pixelWidth, lv = rough.levels[0].levelData;
  const rCount = rough.pixelHeight / (manifest.materials.length + 1);  // block 0's last row is r = 1, its last column μ = 1
  const e11 = halfBits(new DataView(lv.buffer, lv.byteOffset).getUint16((rCount * w - 1) * 8, true));
  const none = centre(await show({...furnace, model: 'nkc', ms: false}))[1];
  check('furnace without compensation = E(1, 1)', Math.abs(none - e11) < 0.003 && Math.abs(e11 - 0.307) < 0.002,
        `centre ${none.toFixed(4)}, E(1, 1) from the table ${e11.toFixed(4)}`);

  const three = line(await show({...furnace, model: 'three', ms: true}));
  const at = (mu) => three.reduce((a, s) => (Math.abs(s.mu - mu) < Math.abs(a.mu - mu) ? s : a));
  console.log(`INFO three.js's own furnace (F0 = 1, roughness 1): ` +
              [1, 0.5, 0.2].map((mu) => `${at(mu).v.toFixed(4)} at μ = ${at(mu).mu.toFixed(3)}`).join(', '));
  for (const metal of ['gold', 'copper']) {
    const nk = centre(await show({metal, roughness: 1, model: 'nkc', ms: true}));
    const th = centre(await show({metal, roughness: 1, model: 'three', ms: true}));
    console.log(`INFO ${metal}, roughness 1, uniform white, centre: nkc ${fmt(nk)}, three.js metalness ${fmt(th)}`);
  }
}

function halfBits(h) {
  const e = (h >> 10) & 0x1f, f = h & 0x3ff, s = h & 0x8000 ? -1 : 1;
  return e === 0 ? s * f * 2 ** -24 : s * (1 + f / 1024) * 2 ** (e - 15);
}

// nkc's glTF presets through three's GLTFLoader: the loaded base colour is the manifest's F0 clamped to [0, 1],
// and a smooth preset renders as three's metalness model with that colour (KHR_materials_specular leaves metals
// alone, in three as in the glTF spec).
async function checkGltf(page, show, manifest) {
  for (const metal of ['gold', 'copper', 'silver', 'chromium', 'iron']) {
    const got = await page.evaluate((m) => window.nk.gltfColor(m), metal);
    const want = manifest.materials.find((m) => m.name === metal).f0.map((v) => Math.min(Math.max(v, 0), 1));
    const worst = got ? Math.max(...got.map((g, c) => Math.abs(g - want[c]))) : Infinity;
    check(`glTF preset's base colour, ${metal}`, worst < 1e-6, `GLTFLoader ${got && fmt(got)}, clamped manifest F0 ${fmt(want)}`);
  }
  for (const metal of ['copper', 'silver', 'chromium']) {  // F0 inside [0, 1]: the same colour as ?model=three
    const gltf = centre(await show({metal, roughness: 0, model: 'gltf', ms: true}));
    const three = centre(await show({metal, roughness: 0, model: 'three', ms: true}));
    const worst = Math.max(...gltf.map((g, c) => Math.abs(g / three[c] - 1)));
    check(`glTF preset renders as three.js metalness, ${metal}`, worst < 0.005,
          `gltf ${fmt(gltf)}, three ${fmt(three)}, worst ${(100 * worst).toFixed(2)}%`);
  }
}

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  fs.mkdirSync(opts.out, {recursive: true});
  const envDir = path.join(opts.out, 'env');
  fs.mkdirSync(envDir, {recursive: true});
  execFileSync(opts.nkenv, ['studio', '--width', '512', '--height', '256', '-o', path.join(envDir, 'studio.exr')], {stdio: 'ignore'});
  const manifest = JSON.parse(fs.readFileSync(path.join(generated, 'manifest.json'), 'utf8'));
  checkCiede2000();
  checkKtx2();
  const {server, url} = await startServer({generated, env: envDir});
  const {browser, close} = await launch();
  try {
    await checkStudio(browser, url, opts.out);
    const {page, errors, show} = await openView(browser, `${url}?metal=gold&model=nkc&${UNIFORM}`, {width: SIZE, height: SIZE});
    await checkEveryMaterial(page);
    await checkF0(show, manifest);
    await checkGltf(page, show, manifest);
    await checkQueryAndLoaders(browser, url, show);
    await checkAgainstNkrender(show, opts);
    await checkFurnace(show, manifest);
    checkErrors('uniform views', errors);
    await page.close();
  } finally {
    await close();
    server.close();
  }
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}

main().catch((e) => {
  console.error(`web_test: ${e.stack || e}`);
  process.exit(1);
});
