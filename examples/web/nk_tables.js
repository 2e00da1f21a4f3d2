// nk_tables.js: nkc's compiled tables as three.js textures, plus the few numbers the shader needs per frame.
// The textures are bound as lib/gpu/README.md says: RGBA16F, linear filtering, clamp to edge, one level,
// row 0 at v = 0. Two loaders: the half-float EXR through EXRLoader into a DataTexture (as three builds its
// own dfgLUT), or the .ktx2 through KTX2Loader (raw RGBA16F; it defaults to nearest filtering: set linear).
import * as THREE from 'three';
import {EXRLoader} from 'three/addons/loaders/EXRLoader.js';
import {KTX2Loader} from 'three/addons/loaders/KTX2Loader.js';

// EXRLoader stores the last scanline first (three's v = 0 at the image bottom); nkc's layout puts row 0 at
// v = 0, so the rows are put back in file order.
function flipRows(data, width, height) {
  const stride = width * 4;
  const out = new data.constructor(data.length);
  for (let y = 0; y < height; ++y) out.set(data.subarray((height - 1 - y) * stride, (height - y) * stride), y * stride);
  return out;
}

function asLinearTable(texture) {
  texture.minFilter = THREE.LinearFilter;
  texture.magFilter = THREE.LinearFilter;
  texture.wrapS = texture.wrapT = THREE.ClampToEdgeWrapping;
  texture.generateMipmaps = false;
  texture.flipY = false;
  texture.colorSpace = THREE.NoColorSpace;
  texture.needsUpdate = true;
  return texture;
}

async function loadExrTable(url) {
  const loader = new EXRLoader().setDataType(THREE.HalfFloatType);
  const exr = await loader.loadAsync(url);
  const {width, height, data} = exr.image;
  if (data.length !== width * height * 4) throw new Error(`${url}: expected RGBA half data, got ${data.length} values`);
  const texture = new THREE.DataTexture(flipRows(data, width, height), width, height, THREE.RGBAFormat, THREE.HalfFloatType);
  return asLinearTable(texture);
}

async function loadKtx2Table(loader, url) {
  const texture = await loader.loadAsync(url);
  if (texture.type !== THREE.HalfFloatType || texture.format !== THREE.RGBAFormat)
    throw new Error(`${url}: expected RGBA16F, got type ${texture.type} format ${texture.format}`);
  return asLinearTable(texture);
}

// Half float bits -> number (IEEE 754 binary16).
export function halfToFloat(h) {
  const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 0x1f, f = h & 0x3ff;
  if (e === 0) return s * f * 2 ** -24;
  if (e === 31) return f ? NaN : s * Infinity;
  return s * (1 + f / 1024) * 2 ** (e - 15);
}

// A texture's texel (x, y) as [r, g, b] numbers, y counted from v = 0.
export function texel(texture, x, y) {
  const {width, data} = texture.image;
  const i = (y * width + x) * 4;
  return [halfToFloat(data[i]), halfToFloat(data[i + 1]), halfToFloat(data[i + 2])];
}

// Loads everything from `base` (the served generated/ folder). kind: 'exr' or 'ktx2'.
export async function loadTables(base, kind, renderer) {
  const manifest = await (await fetch(base + 'manifest.json')).json();
  const glslResponse = await fetch(base + 'nk_lut.glsl');
  if (!glslResponse.ok) throw new Error(`${base}nk_lut.glsl: HTTP ${glslResponse.status}`);
  const glsl = await glslResponse.text();
  let load;
  if (kind === 'ktx2') {
    const ktx2 = new KTX2Loader().detectSupport(renderer);
    load = (name) => loadKtx2Table(ktx2, base + name + '.ktx2');
  } else if (kind === 'exr') {
    load = (name) => loadExrTable(base + name + '.exr');
  } else {
    throw new Error(`tex=${kind}: expected exr or ktx2`);
  }
  const coated = manifest.materials.filter((m) => m.film);
  const [lut, rough, ...films] = await Promise.all(
      [load('metals_lut_half'), load('metals_rough_half'), ...coated.map((m) => load(m.name + '_film_half'))]);
  const film = new Map(coated.map((m, i) => [m.name, films[i]]));
  return {manifest, glsl, lut, rough, film, kind};
}

// Linear interpolation of a table given at r_i = i/(n - 1).
export function lerpR(values, r) {
  const t = Math.min(Math.max(r, 0), 1) * (values.length - 1);
  const i = Math.min(Math.floor(t), values.length - 2), w = t - i;
  const a = values[i], b = values[i + 1];
  return Array.isArray(a) ? a.map((x, c) => x + (b[c] - x) * w) : a + (b - a) * w;
}

// A coated material's reflectance at normal incidence and its hemispherical average F_avg = 2 ∫ F(μ) μ dμ
// under a film d_nm thick, from the film table's own texels (angle entry i at μ = (1 − i/(w − 1))²), d linear
// between rows. Used for three's F0 and for Kulla-Conty's F_ms on a coated metal.
export function filmAverages(texture, rangeNm, dNm) {
  const {width, height} = texture.image;
  const t = (Math.min(Math.max(dNm, rangeNm[0]), rangeNm[1]) - rangeNm[0]) / (rangeNm[1] - rangeNm[0]) * (height - 1);
  const j = Math.min(Math.floor(t), height - 2), w = t - j;
  const at = (i) => texel(texture, i, j).map((a, c) => a + (texel(texture, i, j + 1)[c] - a) * w);
  const favg = [0, 0, 0];
  for (let i = 0; i + 1 < width; ++i) {  // trapezoids in μ: μ dμ over each interval
    const s0 = 1 - i / (width - 1), s1 = 1 - (i + 1) / (width - 1);
    const m0 = s0 * s0, m1 = s1 * s1, f0 = at(i), f1 = at(i + 1);
    for (let c = 0; c < 3; ++c) favg[c] += (f0[c] * m0 + f1[c] * m1) * (m0 - m1);
  }
  return {f0: at(0), favg};
}

// Kulla & Conty 2017 (Revisiting physically based shading at Imageworks), eq. 17: F_ms = F_avg² E_avg / (1 − F_avg (1 − E_avg)).
export function kullaContyFms(favg, eavg) {
  return favg.map((f) => f * f * eavg / (1 - f * (1 - eavg)));
}
