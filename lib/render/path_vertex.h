// Path vertices and what bidirectional methods compute on them (Veach 1997 ch. 10, laid out as pbrt-v3
// §16.3): subpath walks from the camera and from a light, the densities of each vertex per unit area in both
// directions, the BSDF between two vertices, visibility, and the MIS weight of a connection strategy (s light
// vertices, t camera vertices) by the power heuristic. BDPT (bdpt.h) is built from these; a vertex-merging
// integrator would add its merge terms to mis_weight's two sums.
#pragma once
#include <cstdint>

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
  bool front = true;   // the path arrived on the shape's front (dielectrics care)
  bool delta = false;  // specular (or stochastic) scattering here: no connection possible
  int light = -1;      // index into Scene::lights of the emitter at this vertex, when strategies s ≥ 1 can find it
  float pdf_fwd = 0, pdf_rev = 0;
};

// Which connection strategies an estimator uses: all, or only path tracing's (s ≤ 1) and light tracing's
// (t = 1); the MIS weights sum over the strategies in use only, so either set is unbiased.
enum class Strategies { all, path_and_light };

struct PathContext {
  const Scene& s;
  const IntegratorSettings& set;
  float aspect;  // the film's width / height (the camera's densities depend on it)
  Strategies strategies = Strategies::all;
  bool uses(int s, int t) const { return strategies == Strategies::all || s <= 1 || t == 1; }
};

// A solid-angle density at `from` towards `to` as a density per unit area at `to` (pbrt-v3's ConvertDensity).
float to_area(float pdf, const Vertex& from, const Vertex& to);
// Emission leaves a light cosine-distributed about its normal (pdf cos θ / π), as a density at `to`.
float pdf_emit(const Vertex& light, const Vertex& to);
// Density of a light subpath's first vertex on light l: the light's choice, then a uniform point on it.
float pdf_light_origin(const Scene& s, int l);
// Density per unit area at light vertex x0 of next-event estimation (sample_light) from x1.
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
// returns its length. `escaped` receives the environment it escapes to (see walk in path_vertex.cpp).
// Draws its numbers as Dim::bsdf_dir, bsdf_pick and roulette, one of each per vertex.
int camera_subpath(const PathContext& c, const Ray& ray, Sampler& sampler, Vertex* path, Color& escaped);
// A light subpath into path[0 ...] (at most max_depth + 1 vertices, the light first); returns its length
// (0 without area lights). Draws Dim::emit_pick, emit_point and emit_dir, then light_bsdf_dir,
// light_bsdf_pick and light_roulette per vertex.
int light_subpath(const PathContext& c, Sampler& sampler, Vertex* path);

// The MIS weight of strategy (s, t) by the power heuristic: 1 / Σ_i (p_i / p_s)², the ratios walked outwards
// from the connection (pbrt-v3's MISWeight, squared). `sampled` replaces light[0] (s = 1) or camera[0] (t = 1).
float mis_weight(const PathContext& c, const Vertex* light, int s, const Vertex* cam, int t, const Vertex& sampled);

}  // namespace nkr
