// nk_material.js: three.js's physical material with its Fresnel replaced by nkc's tables (through onBeforeCompile).
//   direct light:  F = the metal's LUT at the microfacet's angle (dot(V, H)), plus Kulla-Conty's lobe
//                  F_ms (1 − E(μo))(1 − E(μi)) / (π (1 − E_avg)) (Kulla & Conty 2017, eq. 15-17);
//   image light:   the metal's E_F(μ, r) as the split-sum DFG term (its single-scattering albedo with the exact
//                  Fresnel) plus F_ms (1 − E(μ, r)), the albedo of the same lobe, so rough metals keep their energy.
// The lookups are the generated nk_lut.glsl, fetched as nkc wrote it and pasted in front of three's lighting
// chunk; nothing here knows the texture layout beyond the functions that file declares.
import * as THREE from 'three';

// Our functions, on top of the generated include's nk_lut / nk_rough_ef / nk_ggx_albedo / nk_film.
const nkFunctions = /* glsl */ `
uniform sampler2D nkLut;
uniform sampler2D nkRough;
uniform sampler2D nkFilm;
uniform int nkMode;        // 0 bare metal, 1 coated metal, 2 white furnace (F = 1)
uniform int nkRow;         // NK_ROW_<NAME>: the metal's row (a coated metal's bare substrate)
uniform int nkBlock;       // NK_BLOCK_<NAME>: its E_F block in the rough tables
uniform float nkFilmNm;
uniform ivec2 nkFilmSize;  // NK_FILM_SIZE_<NAME>
uniform vec2 nkFilmRange;  // NK_FILM_RANGE_NM_<NAME>
uniform vec3 nkFms;        // Kulla-Conty's F_ms at this roughness, 0 without compensation
uniform float nkEavg;      // E_avg(r) of the GGX lobe

vec3 nkFresnel( float cosTheta ) {
	if ( nkMode == 2 ) return vec3( 1.0 );
	if ( nkMode == 1 ) return nk_film( nkFilm, cosTheta, nkFilmNm, nkFilmSize, nkFilmRange );
	return nk_lut( nkLut, nkRow, cosTheta );
}

// Single-scattering albedo with the material's Fresnel: the split-sum DFG term. A coated metal has no compiled
// E_F(μ, r, d) yet: its substrate's E_F is scaled by film/bare at μ (exact at r = 0, an approximation when rough).
vec3 nkSingleAlbedo( float mu, float r ) {
	if ( nkMode == 2 ) return vec3( nk_ggx_albedo( nkRough, mu, r ) );
	vec3 ef = nk_rough_ef( nkRough, nkBlock, mu, r );
	if ( nkMode == 1 ) ef *= nkFresnel( mu ) / max( nk_lut( nkLut, nkRow, mu ), vec3( 1e-4 ) );
	return ef;
}

// Directional albedo of Kulla-Conty's lobe: F_ms (1 − E(μ, r)).
vec3 nkMultiAlbedo( float mu, float r ) {
	return nkFms * ( 1.0 - nk_ggx_albedo( nkRough, mu, r ) );
}

// Kulla-Conty's lobe itself, for direct light.
vec3 nkMultiBRDF( float muO, float muI, float r ) {
	float eo = nk_ggx_albedo( nkRough, muO, r ), ei = nk_ggx_albedo( nkRough, muI, r );
	return nkFms * ( 1.0 - eo ) * ( 1.0 - ei ) / ( PI * max( 1.0 - nkEavg, 1e-4 ) );
}
`;

// Replaces `from` by `to` once, after `anchor` when given; a three.js whose chunks moved fails loudly here.
function replaceOnce(source, from, to, anchor = null) {
  const start = anchor === null ? 0 : source.indexOf(anchor);
  const at = start < 0 ? -1 : source.indexOf(from, start);
  if (at < 0) throw new Error(`nk_material: three's shader no longer contains '${from.trim().slice(0, 60)}'`);
  return source.slice(0, at) + to + source.slice(at + from.length);
}

function patchLighting(chunk) {
  let s = replaceOnce(chunk, 'vec3 F = F_Schlick( f0, f90, dotVH );', 'vec3 F = nkFresnel( dotVH );',
                      'vec3 BRDF_GGX( const in vec3 lightDir');
  s = replaceOnce(s, 'reflectedLight.directSpecular += irradiance * specularBRDF * material.multiScatteringCompensation;',
                  'reflectedLight.directSpecular += irradiance * ( specularBRDF + nkMultiBRDF( ' +
                      'saturate( dot( geometryNormal, geometryViewDir ) ), dotNL, material.roughness ) );');
  // The metal's E_F and Kulla-Conty's F_ms replace three's DFG and Fdez-Agüera's estimate (three's build strips
  // the chunks' comments: the anchors are code).
  const diffuseLine = 'vec3 totalScatteringDielectric = singleScatteringDielectric + multiScatteringDielectric;';
  s = replaceOnce(s, diffuseLine, `{
		float nkMu = saturate( dot( geometryNormal, geometryViewDir ) );
		singleScattering = nkSingleAlbedo( nkMu, material.roughness );
		multiScattering = nkMultiAlbedo( nkMu, material.roughness );
	}
	${diffuseLine}`);
  return s;
}

// The uniforms one nkc material reads; main.js updates their values.
export function makeNkUniforms(tables) {
  return {
    nkLut: {value: tables.lut}, nkRough: {value: tables.rough}, nkFilm: {value: tables.lut},
    nkMode: {value: 0}, nkRow: {value: 0}, nkBlock: {value: 1}, nkFilmNm: {value: 0},
    nkFilmSize: {value: new THREE.Vector2(1, 1)}, nkFilmRange: {value: new THREE.Vector2(0, 1)},
    nkFms: {value: new THREE.Vector3()}, nkEavg: {value: 1},
  };
}

// A MeshPhysicalMaterial (metalness 1) whose Fresnel is nkc's. `glsl` is nk_lut.glsl's text as served.
export function makeNkMaterial(glsl, uniforms) {
  const material = new THREE.MeshPhysicalMaterial({metalness: 1, roughness: 0.5});
  material.onBeforeCompile = (shader) => {
    Object.assign(shader.uniforms, uniforms);
    const lighting = THREE.ShaderChunk.lights_physical_pars_fragment;
    shader.fragmentShader = replaceOnce(shader.fragmentShader, '#include <lights_physical_pars_fragment>',
                                        `${glsl}\n${nkFunctions}\n${patchLighting(lighting)}`);
  };
  material.customProgramCacheKey = () => 'nkc-fresnel';
  return material;
}
