// main.js: the viewer. Every catalog metal and coating on a sphere and a ring, nkc's Fresnel against three.js's
// metalness model with the same F0 as base colour. The query string is the whole state (see docs/web.md), so a
// view is a URL; document.title becomes 'ready' when the frame for the current state is drawn.
import * as THREE from 'three';
import {EXRLoader} from 'three/addons/loaders/EXRLoader.js';
import {GLTFLoader} from 'three/addons/loaders/GLTFLoader.js';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';
import {filmAverages, kullaContyFms, lerpR, loadTables} from './nk_tables.js';
import {makeNkMaterial, makeNkUniforms} from './nk_material.js';

const FURNACE = 'furnace';  // a pseudo-material: F = 1 at every angle, the white furnace
const MODELS = ['split', 'nkc', 'three', 'gltf'];

// nkc's glTF presets (generated/metals.gltf) through three's own GLTFLoader: name -> MeshPhysicalMaterial.
// A material library has no scene, so the materials are asked for one by one.
async function loadGltfPresets(url) {
  const gltf = await new GLTFLoader().loadAsync(url).catch((e) => {
    throw new Error(`${url}: ${e.message}`);
  });
  const materials = await gltf.parser.getDependencies('material');
  return new Map(materials.map((m) => [m.name, m]));
}

function readState() {
  const q = new URLSearchParams(location.search);
  const num = (key, fallback) => (q.has(key) && Number.isFinite(Number(q.get(key))) ? Number(q.get(key)) : fallback);
  return {
    metal: q.get('metal') || 'gold', roughness: num('roughness', 0.3), film: num('film', NaN),
    model: q.get('model') || 'split', env: q.get('env') || 'studio', display: q.get('display') || 'aces',
    ms: q.get('ms') !== '0', object: q.get('object') || 'both', tex: q.get('tex') || 'ktx2',
    light: q.has('light') ? q.get('light') !== '0' : null, ui: q.get('ui') !== '0',
  };
}

function check(name, value, allowed) {
  if (!allowed.includes(value)) throw new Error(`?${name}=${value}: expected one of ${allowed.join(', ')}`);
}

// Uniform white or the nkenv studio, prefiltered by PMREM. nkenv's map has −z at its centre, three's +x:
// a quarter turn puts the studio where nkrender has it.
async function loadEnvironment(kind, renderer, scene) {
  const pmrem = new THREE.PMREMGenerator(renderer);
  let equirect;
  if (kind === 'uniform') {
    equirect = new THREE.DataTexture(new Float32Array(8 * 4 * 4).fill(1), 8, 4, THREE.RGBAFormat, THREE.FloatType);
    equirect.needsUpdate = true;
    scene.background = new THREE.Color(1, 1, 1);
  } else {
    equirect = await new EXRLoader().loadAsync('env/studio.exr').catch((e) => {
      throw new Error(`env/studio.exr: ${e.message} (serve with 'node examples/web/serve.mjs --build build')`);
    });
    scene.background = equirect;
    scene.backgroundRotation.y = scene.environmentRotation.y = Math.PI / 2;
  }
  equirect.mapping = THREE.EquirectangularReflectionMapping;
  scene.environment = pmrem.fromEquirectangular(equirect).texture;
  pmrem.dispose();
}

function buildScene(state) {
  const scene = new THREE.Scene();
  const sphere = new THREE.Mesh(new THREE.SphereGeometry(1, 160, 96));
  const ring = new THREE.Mesh(new THREE.TorusGeometry(0.75, 0.25, 96, 192));
  ring.rotation.x = -0.35 * Math.PI;
  const camera = new THREE.PerspectiveCamera(30, 1, 0.1, 100);
  if (state.object === 'sphere') {
    scene.add(sphere);
    camera.position.set(0, 0, 4);
  } else if (state.object === 'ring') {
    scene.add(ring);
    camera.position.set(0, 0, 4);
  } else {
    scene.add(sphere, ring);
    camera.position.set(0, 0.9, 6.2);
  }
  camera.lookAt(0, 0, 0);
  const light = state.light ?? state.env === 'studio';
  if (light) {
    const key = new THREE.DirectionalLight(0xffffff, 1.2);
    key.position.set(-3, 4, 5);
    scene.add(key);
  }
  return {scene, camera, meshes: [sphere, ring]};
}

// Both objects: side by side in a wide viewport, one above the other in a narrow one (each half of the split).
function layout(view, aspect) {
  if (view.state.object !== 'both') return;
  const [sphere, ring] = view.meshes;
  const stacked = aspect < 1.3;
  sphere.position.set(stacked ? 0 : -1.15, stacked ? 0.72 : 0, 0);
  ring.position.set(stacked ? 0 : 1.15, stacked ? -0.8 : 0, 0);
  for (const mesh of view.meshes) mesh.scale.setScalar(stacked ? 0.66 : 1);
}

function materialList(manifest) {
  return [...manifest.materials.map((m) => ({name: m.name, label: m.display_name + (m.film ? ' (film)' : ''), m})),
          {name: FURNACE, label: 'white furnace (F = 1)', m: null}];
}

// Puts the state into the two materials: nkc's uniforms and three's base colour = F0.
function applyMaterial(state, tables, uniforms, nkMaterial, threeMaterial, gltfMaterials) {
  const entry = tables.manifest.materials.find((m) => m.name === state.metal);
  const r = state.roughness, eavg = lerpR(tables.manifest.ggx_albedo.e_avg, r);
  let f0 = [1, 1, 1], fms = kullaContyFms([1, 1, 1], eavg);
  const u = uniforms;
  u.nkEavg.value = eavg;
  if (!entry) {
    u.nkMode.value = 2;
  } else {
    u.nkRow.value = entry.exr_row;
    u.nkBlock.value = entry.rough_exr_block;
    u.nkMode.value = entry.film ? 1 : 0;
    f0 = entry.f0;
    fms = lerpR(entry.rough.f_ms, r);  // the spectral F_ms per r_i, as nkrender uses it
    if (entry.film) {
      const range = entry.film.thickness_nm, tex = tables.film.get(entry.name);
      const d = Number.isFinite(state.film) ? state.film : 0.5 * (range[0] + range[1]);
      const avg = filmAverages(tex, range, d);
      u.nkFilm.value = tex;
      u.nkFilmNm.value = d;
      u.nkFilmSize.value.set(tex.image.width, tex.image.height);
      u.nkFilmRange.value.set(range[0], range[1]);
      f0 = avg.f0;
      fms = kullaContyFms(avg.favg, eavg);
    }
  }
  u.nkFms.value.set(...(state.ms ? fms : [0, 0, 0]));
  nkMaterial.roughness = threeMaterial.roughness = r;
  for (const m of gltfMaterials.values()) m.roughness = r;  // the presets' 0 is for polished samples
  nkMaterial.color.setRGB(f0[0], f0[1], f0[2], THREE.LinearSRGBColorSpace);
  threeMaterial.color.setRGB(f0[0], f0[1], f0[2], THREE.LinearSRGBColorSpace);
  return {f0, fms};
}

function setDisplay(renderer, display) {
  renderer.toneMapping = display === 'aces' ? THREE.ACESFilmicToneMapping : THREE.NoToneMapping;
  renderer.outputColorSpace = display === 'off' ? THREE.LinearSRGBColorSpace : THREE.SRGBColorSpace;
}

// The one material of a single-model view: the glTF preset of the metal (three.js's metalness one for the
// furnace, which has no preset).
function single(view) {
  const {state, nkMaterial, threeMaterial, gltfMaterials} = view;
  if (state.model === 'nkc') return nkMaterial;
  if (state.model === 'gltf' && gltfMaterials.has(state.metal)) return gltfMaterials.get(state.metal);
  return threeMaterial;
}

// Draws the view into `target` (null: the canvas): one model over the whole view, or the split: nkc in the left
// half and three.js in the right, the same camera and objects in each.
function draw(view, target) {
  const {renderer, scene, camera, meshes, nkMaterial, threeMaterial, state} = view;
  const w = target ? target.width : renderer.domElement.width, h = target ? target.height : renderer.domElement.height;
  const half = Math.floor(w / 2);
  const parts = state.model === 'split' ? [[nkMaterial, 0, half], [threeMaterial, half, w - half]]
                                        : [[single(view), 0, w]];
  const dpr = target ? 1 : renderer.getPixelRatio();
  renderer.setRenderTarget(target);
  renderer.setScissorTest(!target);
  for (const [material, x, width] of parts) {
    for (const mesh of meshes) mesh.material = material;
    camera.aspect = width / h;
    camera.updateProjectionMatrix();
    layout(view, camera.aspect);
    if (target) {
      target.viewport.set(x, 0, width, h);
      target.scissor.set(x, 0, width, h);
      target.scissorTest = true;
    } else {
      renderer.setViewport(x / dpr, 0, width / dpr, h / dpr);
      renderer.setScissor(x / dpr, 0, width / dpr, h / dpr);
    }
    renderer.render(scene, camera);
  }
  renderer.setScissorTest(false);
  renderer.setRenderTarget(null);
}

// Linear, un-tone-mapped RGBA floats of the current view (row 0 at the bottom): what the tests read.
function readLinear(view) {
  const {renderer} = view;
  const w = renderer.domElement.width, h = renderer.domElement.height;
  const target = new THREE.WebGLRenderTarget(w, h, {type: THREE.FloatType, samples: 0});
  draw(view, target);
  const data = new Float32Array(w * h * 4);
  renderer.readRenderTargetPixels(target, 0, 0, w, h, data);
  target.dispose();
  return {width: w, height: h, data: Array.from(data)};
}

function setupControls(view, tables, redraw) {
  const {state} = view;
  const $ = (id) => document.getElementById(id);
  const select = $('metal');
  for (const {name, label} of materialList(tables.manifest)) select.add(new Option(label, name));
  const sync = () => {
    const entry = tables.manifest.materials.find((m) => m.name === state.metal);
    $('film-row').classList.toggle('hidden', !entry?.film);
    if (entry?.film) {
      const [lo, hi] = entry.film.thickness_nm;
      Object.assign($('film'), {min: lo, max: hi});
      if (!Number.isFinite(state.film) || state.film < lo || state.film > hi) state.film = 0.5 * (lo + hi);
      $('film').value = state.film;
      $('film-out').value = state.film.toFixed(0);
    }
    Object.assign(select, {value: state.metal});
    $('roughness').value = state.roughness;
    $('roughness-out').value = state.roughness.toFixed(2);
    for (const id of ['model', 'env', 'display']) $(id).value = state[id];
    $('ms').checked = state.ms;
  };
  const onInput = (key, parse) => (e) => {
    state[key] = parse(e.target);
    const q = new URLSearchParams(location.search);
    q.set(key, key === 'ms' ? (state.ms ? '1' : '0') : String(state[key]));
    history.replaceState(null, '', '?' + q.toString());
    if (key === 'env') location.reload();  // a new environment: simplest to start again
    else {
      sync();
      redraw();
    }
  };
  select.addEventListener('change', onInput('metal', (t) => t.value));
  $('roughness').addEventListener('input', onInput('roughness', (t) => Number(t.value)));
  $('film').addEventListener('input', onInput('film', (t) => Number(t.value)));
  for (const id of ['model', 'env', 'display']) $(id).addEventListener('change', onInput(id, (t) => t.value));
  $('ms').addEventListener('change', onInput('ms', (t) => t.checked));
  sync();
  $('controls').classList.toggle('hidden', !state.ui);
  return sync;
}

function updateTags(state, f0) {
  const left = document.getElementById('tag-left'), right = document.getElementById('tag-right');
  const nk = `nkc: exact Fresnel LUT, E_F${state.ms ? ' + Kulla-Conty F_ms' : ' (no compensation)'}`;
  const three = `three.js metalness, color = F0 (${f0.map((v) => v.toFixed(3)).join(', ')})`;
  const gltf = 'glTF preset (generated/metals.gltf) through GLTFLoader';
  left.textContent = state.model === 'three' ? three : state.model === 'gltf' ? gltf : nk;
  right.textContent = state.model === 'split' ? three : '';
  right.classList.toggle('hidden', state.model !== 'split' || !state.ui);
  left.classList.toggle('hidden', !state.ui);
  document.getElementById('split-line').classList.toggle('hidden', state.model !== 'split');
}

async function main() {
  const state = readState();
  check('model', state.model, MODELS);
  check('env', state.env, ['studio', 'uniform']);
  check('display', state.display, ['aces', 'srgb', 'off']);
  check('object', state.object, ['both', 'sphere', 'ring']);
  const renderer = new THREE.WebGLRenderer({antialias: state.ui, preserveDrawingBuffer: true});
  renderer.setPixelRatio(state.ui ? Math.min(window.devicePixelRatio, 2) : 1);
  const container = document.getElementById('view');
  if (!state.ui) document.getElementById('controls').classList.add('hidden');
  renderer.setSize(container.clientWidth, container.clientHeight);
  container.prepend(renderer.domElement);
  const tables = await loadTables('generated/', state.tex, renderer);
  check('metal', state.metal, materialList(tables.manifest).map((m) => m.name));
  const {scene, camera, meshes} = buildScene(state);
  await loadEnvironment(state.env, renderer, scene);
  const uniforms = makeNkUniforms(tables);
  const nkMaterial = makeNkMaterial(tables.glsl, uniforms);
  const threeMaterial = new THREE.MeshPhysicalMaterial({metalness: 1});
  const gltfMaterials = await loadGltfPresets('generated/metals.gltf');
  const view = {renderer, scene, camera, meshes, nkMaterial, threeMaterial, gltfMaterials, state};
  const drawNow = () => {
    const {f0} = applyMaterial(state, tables, uniforms, nkMaterial, threeMaterial, gltfMaterials);
    setDisplay(renderer, state.display);
    updateTags(state, f0);
    draw(view, null);
    document.title = 'ready';
  };
  let frame = 0;
  const redraw = () => {
    document.title = 'drawing';
    cancelAnimationFrame(frame);
    frame = requestAnimationFrame(drawNow);
  };
  const syncControls = setupControls(view, tables, redraw);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.addEventListener('change', redraw);
  window.addEventListener('resize', () => {
    renderer.setSize(container.clientWidth, container.clientHeight);
    redraw();
  });
  // For automation: nk.show({metal, roughness, film, model, ms, display}) redraws at once, without reloading the
  // tables or the environment; nk.readLinear() reads the view back as linear floats.
  const show = (params) => {
    for (const [key, value] of Object.entries(params)) {
      if (!['metal', 'roughness', 'film', 'model', 'ms', 'display'].includes(key)) throw new Error(`nk.show: no state '${key}'`);
      state[key] = value;
    }
    check('metal', state.metal, materialList(tables.manifest).map((m) => m.name));
    check('model', state.model, MODELS);
    check('display', state.display, ['aces', 'srgb', 'off']);
    syncControls();
    drawNow();
  };
  // gltfColor(name): the loaded preset's base colour, linear sRGB, as GLTFLoader read it.
  const gltfColor = (name) => {
    const m = gltfMaterials.get(name);
    return m ? [m.color.r, m.color.g, m.color.b] : null;
  };
  window.nk = {state, show, readLinear: () => readLinear(view), manifest: tables.manifest, gltfColor};
  redraw();
}

window.addEventListener('error', (e) => {
  document.title = 'error: ' + e.message;
});
main().catch((e) => {
  console.error(`nkc viewer: ${e.message}`);
  document.title = 'error: ' + e.message;
});
