// Vertex connection and merging (Georgiev, Křivánek, Davidovič & Slusallek 2012; SmallVCM is the authors'
// reference code), in iterations: each traces one light subpath per pixel (from a light chosen by power, an
// area light or the environment map, as BDPT's),
// splats its light-tracing strategy (t = 1), stores its vertices on non-delta surfaces in a hash grid
// (hash_grid.h), then traces one camera subpath per pixel that both connects to its pixel's light subpath
// (every BDPT strategy: s = 0, next-event estimation s = 1, inner joins) and merges with the stored vertices
// within radius r_i of each non-delta vertex (a photon-density estimate with a constant kernel). All of them
// are weighed by the power heuristic over VCM's extended path space: a merge at vertex x_j counts as a
// strategy of density p_conn(s = j) · p→(x_j) · π r² · N_light (the paper's n_VM = N_light),
// so the recursive partial weights of the technical report are the same sums; here they are summed along
// the path's stored forward and reverse area densities (path_vertex.h). The radius shrinks per iteration,
// r_i = r_1 · i^((α − 1)/2) (Knaus & Zwicker 2011), so the merges' bias vanishes as iterations grow.
// Modes, through the same code: vcm (all), vm (merging only: s = 0 and merges; progressive photon mapping
// with MIS) and bpt (connections only: BDPT). Environment maps emit as in BDPT: camera paths that escape to
// them, next-event estimation of them (not in vm) and light subpaths that start on them.
#pragma once
#include <memory>

#include "integrator.h"
#include "path_vertex.h"

namespace nkr {

enum class VcmMode { vcm, vm, bpt };

// The scene's radius as the camera sees it: half the diagonal of the bounding box of the first hits of a
// 16 × 16 grid of camera rays (a bounding sphere of the geometry would be useless for smallpt's 1e5 walls).
float vcm_scene_radius(const Scene& s, float aspect);
// A pixel's footprint at the first hit, in scene units: over the same 16 × 16 grid of camera rays, the mean
// of the distance to the first hit times the angle between the rays of two neighbouring pixels.
float vcm_pixel_footprint(const Scene& s, int width, int height);
// The first iteration's merge radius: settings.vcm_radius, or settings.vcm_radius_pixels pixel footprints.
// A radius of a few pixels gathers the same number of light vertices per merge at any resolution (one light
// subpath per pixel: about π k² · (vertices per pixel) of them on a surface facing the camera), and its bias
// is a blur of the diffuse light over k pixels, which the radius's shrinking then removes; SmallVCM's
// 0.003 × the scene's radius is about one footprint at 512², a tenth of one at 64².
float vcm_base_radius(const Scene& s, const IntegratorSettings& settings, int width, int height);

// What one iteration's light pass stores (for the memory report): light-subpath vertices kept for the
// connections, and how many of them are in the grid for merging.
struct VcmLightPassStats {
  long long vertices = 0, merge_points = 0;
  size_t vertex_bytes = 0;  // per stored vertex (vcm.cpp: StoredVertex, the Vertex less its material)
  size_t grid_bytes = 0;    // the hash grid's own memory
  size_t total_bytes() const { return static_cast<size_t>(vertices) * vertex_bytes + grid_bytes; }
};
VcmLightPassStats vcm_light_pass_stats(const Scene& s, const RenderSettings& rs);

// For tests: the weights the integrator gives each strategy that can sample the full path v[0] (on a light)
// ... v[n − 1] (the camera), whose vertices carry pdf_fwd (sampled from the light's side) and pdf_rev (from
// the camera's): join[s] for s light vertices (0 ≤ s < n; 0 where the mode or a delta end rules it out, and
// for s = 1 when n = 2), merge[j] for a merge at v[j] (0 < j < n − 1; 0 where ruled out). Each is computed
// from that strategy's own split of the path into a light and a camera subpath, as the integrator splits it.
struct VcmStrategyWeights {
  std::vector<double> join, merge;
};
VcmStrategyWeights vcm_path_weights(const Scene& s, const IntegratorSettings& settings, VcmMode mode, float aspect,
                                    double eta, const std::vector<Vertex>& v);

// Throws std::invalid_argument naming --vcm-radius or --vcm-alpha for a negative or non-finite radius or an
// alpha outside (0, 1].
std::unique_ptr<Integrator> make_vcm(const IntegratorSettings& settings, VcmMode mode);

}  // namespace nkr
