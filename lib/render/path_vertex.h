// Path vertices and what bidirectional methods compute on them (Veach 1997 ch. 10, laid out as pbrt-v3
// §16.3): subpath walks from the camera and from a light, the densities of each vertex per unit area in both
// directions, the BSDF between two vertices, visibility, and the MIS weight of a connection strategy (s light
// vertices, t camera vertices) by the power heuristic. BDPT (bdpt.h) is built from these; a vertex-merging
// integrator would add its merge terms to mis_weight's two sums.
#pragma once
#include <cstdint>
#include <vector>

#include "integrator.h"
#include "sampler.h"
#include "scene.h"

namespace nkr {

// A path vertex. Densities are per unit area at this vertex: pdf_fwd as the subpath it belongs to sampled
// it, pdf_rev as the other direction would (pbrt-v3 §16.3.1).
struct Vertex {
  enum Type : uint8_t { kCamera, kLight, kSurface } type = kSurface;
  V3 p;
  V3 ng, ns;   // geometric and shading normals on the side the path arrived from; a light's: its emitting side
  V3 wo;       // towards the previous vertex (surfaces)
  Color beta;  // the subpath's throughput up to here
  Color le;    // radiance a surface emits towards the previous vertex
  Material m;
  int material = -1;   // surfaces: m's index in Scene::materials (what vcm's stored light vertices keep)
  bool front = true;   // the path arrived on the shape's front (dielectrics care)
  bool delta = false;  // specular (or stochastic) scattering here: no connection possible
  int light = -1;      // index into Scene::lights of the emitter at this vertex, when strategies s ≥ 1 can find it
  // The environment map, at infinity (type kLight, light = Scene::lights.size()): ng = ns is the direction
  // its light travels (into the scene), p is only a ray origin. As in pbrt-v3's BDPT, its "area" density is
  // per unit solid angle, and the next vertex's density from it is per unit area of the disk it starts on.
  bool infinite = false;
  // Spectral transport: the subpath's secondary lanes were terminated before this vertex (a dispersive
  // refraction earlier on it, lanes.h), so beta and le hold the hero wavelength alone. vcm reads it: its
  // subpaths share the iteration's wavelengths and only the joined path knows whether it lost them.
  bool hero_only = false;
  float pdf_fwd = 0, pdf_rev = 0;
};

// How light subpaths choose where to start: each of Scene::lights and the environment map (last, index
// lights.size(), when it emits) with probability ∝ its power, luminance-weighted: Le π A for an area light
// (one-sided quads; spheres 4π r²), π R² ∫ L dω for the map, R the radius of the scene's bounding sphere
// (pbrt-v3's InfiniteAreaLight::Power). Next-event estimation keeps its uniform choice (scene.h); the MIS
// weights use both densities.
// The map's light subpaths start on a disk perpendicular to their direction, drawn from a mixture: with
// probability scene_fraction the disk of radius R covering the whole scene (pbrt-v3's Sample_Le), else one
// covering the bounding sphere of a non-diffuse shape (metal, glass), chosen by its projected area π r²: few
// subpaths from the big disk would reach a small metal object and its caustics. The density of an emitted
// line is the mixture's (line_density), whichever component drew it.
struct EmitterChoice {
  struct Aim {
    V3 center;
    float radius;
  };
  std::vector<float> cdf;  // cdf[i] = P(choice ≤ i); empty: nothing emits
  int env = -1;            // the map's index, or -1
  V3 center;
  float radius = 0, pdf_pos = 0;  // pdf_pos = 1 / (π R²), the big disk's density
  float scene_fraction = 1;       // 1 when there is nothing to aim at
  std::vector<Aim> aims;          // the non-diffuse shapes' bounding spheres (one around all, beyond kMaxAims)
  std::vector<float> aim_cdf;     // by π r²
  float aim_area = 0;             // Σ π r²
  static constexpr int kMaxAims = 16;
  // scene_fraction in (0, 1] (a zero density for lines missing every aim would break the MIS weights).
  static EmitterChoice of(const Scene& s, float scene_fraction = 1);
  float prob(int l) const { return l < 0 || l >= static_cast<int>(cdf.size()) ? 0 : cdf[l] - (l > 0 ? cdf[l - 1] : 0); }
  int sample(float u, float& prob) const;
  // The map's positional density, per unit area perpendicular to w, of a light subpath along the line
  // through x with direction w.
  float line_density(V3 x, V3 w) const;
};

// Which connection strategies an estimator uses: all, or only path tracing's (s ≤ 1) and light tracing's
// (t = 1); the MIS weights sum over the strategies in use only, so either set is unbiased.
enum class Strategies { all, path_and_light };

struct PathContext {
  const Scene& s;
  const IntegratorSettings& set;
  float aspect;  // the film's width / height (the camera's densities depend on it)
  Strategies strategies = Strategies::all;
  EmitterChoice emitters = EmitterChoice::of(s, set.env_scene_fraction);
  bool uses(int s, int t) const { return strategies == Strategies::all || s <= 1 || t == 1; }
};

// The unit direction from a to b (either may be the environment vertex).
V3 direction(const Vertex& a, const Vertex& b);
// A solid-angle density at `from` towards `to` as a density per unit area at `to` (pbrt-v3's ConvertDensity;
// unchanged towards the environment vertex, whose density is per solid angle).
float to_area(float pdf, const Vertex& from, const Vertex& to);
// The density at `to` of a light subpath leaving light vertex `light`: an area light emits cosine-distributed
// about its normal (pdf cos θ / π, made per unit area at `to`); the environment from a disk perpendicular to
// its direction (the mixture's line_density × |cos θ_to|, pbrt-v3's PdfLight).
float pdf_emit(const PathContext& c, const Vertex& light, const Vertex& to);
// Density of a light subpath's first vertex x0: the light's choice (EmitterChoice), then a uniform point on
// it (per unit area), or for the environment its direction (per unit solid angle; pbrt-v3's PdfLightOrigin).
float pdf_light_origin(const PathContext& c, const Vertex& x0);
// Density at light vertex x0 of next-event estimation (sample_light) from x1: per unit area, or per unit solid
// angle for the environment.
float pdf_nee(const Scene& s, const Vertex& x0, const Vertex& x1);
// Solid-angle density with which surface vertex v (reached from `prev`) samples direction wn (unit).
float pdf_dir(const PathContext& c, const Vertex& v, const Vertex& prev, V3 wn);
// Density per unit area at `next` with which vertex v (reached from `prev`) samples next (pbrt-v3's Vertex::Pdf).
float pdf(const PathContext& c, const Vertex& v, const Vertex* prev, const Vertex& next);

// The BSDF f (no cosine) at surface vertex v for scattering between v.wo and wi (unit, world); with
// `importance`, the adjoint (light paths: Veach 1997 §5.3's shading-normal correction).
Color bsdf_f(const Scene& s, const Vertex& v, V3 wi, bool importance);
// Cosines at both ends over the squared distance (the geometry term; shading normals at surfaces).
float geometry(const Vertex& a, const Vertex& b);
bool visible(const Scene& s, const Vertex& a, const Vertex& b);

// The camera subpath of camera ray `ray` into path[0 ...] (at most max_depth + 2 vertices, the camera first);
// returns its length. A path escaping to an emitting environment map ends on an environment vertex (counted);
// `escaped` receives the uniform environment it escapes to (found by camera paths alone, weight 1).
// Draws its numbers as Dim::bsdf_dir, bsdf_pick and roulette, one of each per vertex.
int camera_subpath(const PathContext& c, const Ray& ray, Sampler& sampler, Vertex* path, Color& escaped);
// A light subpath into path[0 ...] (at most max_depth + 1 vertices, the light first); returns its length
// (0 when nothing emits). Draws Dim::emit_pick, emit_point (an area light's point; the map's direction) and
// emit_dir (an area light's direction; the point on the map's disk), then light_bsdf_dir, light_bsdf_pick and
// light_roulette per vertex. The map's disk (whole scene or an aim) is chosen by emit_pick's remainder.
int light_subpath(const PathContext& c, Sampler& sampler, Vertex* path);

// The MIS weight of strategy (s, t) by the power heuristic: 1 / Σ_i (p_i / p_s)², the ratios walked outwards
// from the connection (pbrt-v3's MISWeight, squared). `sampled` replaces light[0] (s = 1) or camera[0] (t = 1).
float mis_weight(const PathContext& c, const Vertex* light, int s, const Vertex* cam, int t, const Vertex& sampled);

}  // namespace nkr
