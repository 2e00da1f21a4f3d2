#include "vcm.h"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <string>
#include <thread>

#include "bdpt.h"
#include "hash_grid.h"
#include "path_vertex.h"
#include "pcg.h"
#include "pixel_integrator.h"
#include "spectral.h"
#include "surface_hit.h"

namespace nkr {
namespace {

constexpr int kTile = 16;

long long thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1000000000LL + t.tv_nsec;
}

// The light pass draws only the light subpath's dimensions, so they come first: a structured sampler then
// serves its light point, first direction and first bounces from its own sets. The camera pass draws as
// BDPT's camera side (the path tracer's layout).
SampleLayout light_pass_layout() {
  SampleLayout l;
  l[Dim::emit_point] = {0, 0}, l[Dim::emit_dir] = {1, 0};
  l[Dim::light_bsdf_dir] = {2, 2}, l[Dim::lens_point] = {3, 2};
  l[Dim::emit_pick] = {0, 0}, l[Dim::light_bsdf_pick] = {1, 2}, l[Dim::light_roulette] = {2, 2};
  return l;
}

// Which strategies a mode weighs and uses, and the merges' density factor η = π r² N_light (Georgiev et al.
// 2012: a merge at x_j has density p_conn(s = j) · p→(x_j) · π r², N_light of them per camera path).
struct Mis {
  bool connect, merge;
  double eta;
};

// A light-subpath vertex as an iteration keeps it for joins and merges: the Vertex less its material, remade
// from the scene's by index (resolve_material: the same film thickness, the same lanes within the iteration),
// and its emitted radiance, which no strategy reads from a light subpath's vertex. A third of the Vertex.
struct StoredVertex {
  V3 p, ng, ns, wo;
  Color beta;
  float pdf_fwd, pdf_rev;
  int32_t material, light;
  uint8_t type, flags;  // Vertex's front, delta, infinite and hero_only: the bits below
};
enum : uint8_t { kFront = 1, kDelta = 2, kInfinite = 4, kHeroOnly = 8 };

StoredVertex store(const Vertex& v) {
  return {v.p,
          v.ng,
          v.ns,
          v.wo,
          v.beta,
          v.pdf_fwd,
          v.pdf_rev,
          v.material,
          v.light,
          v.type,
          static_cast<uint8_t>((v.front ? kFront : 0) | (v.delta ? kDelta : 0) | (v.infinite ? kInfinite : 0) |
                               (v.hero_only ? kHeroOnly : 0))};
}

Vertex expand(const Scene& s, const StoredVertex& x) {
  Vertex v;
  v.type = static_cast<Vertex::Type>(x.type);
  v.p = x.p, v.ng = x.ng, v.ns = x.ns, v.wo = x.wo, v.beta = x.beta;
  v.pdf_fwd = x.pdf_fwd, v.pdf_rev = x.pdf_rev, v.light = x.light, v.material = x.material;
  v.front = x.flags & kFront, v.delta = x.flags & kDelta, v.infinite = x.flags & kInfinite;
  v.hero_only = x.flags & kHeroOnly;
  if (x.material >= 0) v.m = resolve_material(s, x.material, x.p);
  return v;
}

// Every pixel's light subpath of one iteration, kept in the tiles' own arrays (no copy into one: the pass's
// memory is the vertices once), and the vertices among them that merges gather.
struct LightPaths {
  std::vector<std::vector<StoredVertex>> tiles;  // tile t's subpaths, pixel after pixel
  std::vector<const StoredVertex*> path;         // per pixel: its subpath's light vertex
  std::vector<uint16_t> count;                   // and its vertex count
  std::vector<const StoredVertex*> merge_v;      // per grid point: its vertex
  std::vector<uint16_t> merge_j;                 // and that vertex's index in its subpath (≥ 1)
  HashGrid grid;
  long long vertices() const {
    long long n = 0;
    for (const auto& t : tiles) n += static_cast<long long>(t.size());
    return n;
  }
};

// stored[0 .. n) as full vertices, into a buffer of the calling thread's (valid until its next call).
const Vertex* expanded(const Scene& s, const StoredVertex* stored, int n) {
  thread_local std::vector<Vertex> buffer;
  if (buffer.size() < static_cast<size_t>(n)) buffer.resize(n);
  for (int i = 0; i < n; ++i) buffer[i] = expand(s, stored[i]);
  return buffer.data();
}

struct Pass {
  PathContext pc;
  Mis mis;
  int width, height;
  float radius;
  const LightPaths* light = nullptr;
  // Spectral transport: the iteration's wavelengths, shared by all its light and camera subpaths, so that a
  // camera vertex merges only with light vertices that carry the same lanes. Null in RGB transport.
  const PathSpectrum* spectrum = nullptr;
  Color to_rgb(Color l) const { return spectrum ? spectrum->transport->to_rgb(l, *spectrum) : l; }
};

// A subpath's own copy of the iteration's wavelengths, current for its scope. A dispersive refraction on the
// subpath terminates the copy's secondary lanes, which its later vertices record (Vertex::hero_only); a
// joined or merged path that lost them on either side is read through hero_lanes, once (the film keeps the
// iteration's lanes, which every other path of the iteration shares).
struct OwnLanes {
  PathSpectrum copy;
  PathSpectrumScope scope;
  explicit OwnLanes(const PathSpectrum* shared)
      : copy(shared ? *shared : PathSpectrum{}), scope(shared ? &copy : nullptr) {}
};

Color lanes_of(Color l, bool hero_only) { return hero_only ? hero_lanes(l) : l; }

// The densities of one full path x_0 (on a light) ... x_{n−1} (the camera) as the strategies sample it: fwd
// from the light's side, rev from the camera's, per unit area (pbrt-v3 §16.3.4's pdfFwd / pdfRev).
struct Chain {
  int n = 0;
  std::vector<double> fwd, rev;
  std::vector<uint8_t> delta;
  double nee0 = 0;  // x_0's density under next-event estimation from x_1 (0 when x_1 is not a surface)
};

// The path light[0 .. s) followed by cam[t − 1] ... cam[0]; `sampled` stands for light[0] when s = 1 and
// for cam[0] when t = 1 (as mis_weight's). The four densities the join changes are recomputed.
void build_chain(const PathContext& c, const Vertex* light, int s, const Vertex* cam, int t, const Vertex& sampled,
                 Chain& ch) {
  const int n = s + t;
  ch.n = n, ch.fwd.assign(n, 0), ch.rev.assign(n, 0), ch.delta.assign(n, 0);
  auto v = [&](int i) -> const Vertex& {
    if (i < s) return s == 1 ? sampled : light[i];
    const int j = n - 1 - i;
    return t == 1 ? sampled : cam[j];
  };
  for (int i = 0; i < n; ++i) {
    const Vertex& x = v(i);
    ch.delta[i] = x.delta;
    ch.fwd[i] = i < s ? x.pdf_fwd : x.pdf_rev;
    ch.rev[i] = i < s ? x.pdf_rev : x.pdf_fwd;
  }
  if (s > 0) {
    const Vertex &a = v(s - 1), &b = v(s);
    const Vertex* a_prev = s > 1 ? &v(s - 2) : nullptr;
    const Vertex* b_prev = t > 1 ? &v(s + 1) : nullptr;
    ch.fwd[s] = pdf(c, a, a_prev, b);
    ch.rev[s - 1] = pdf(c, b, b_prev, a);
    if (b_prev) ch.fwd[s + 1] = pdf(c, b, &a, *b_prev);
    if (a_prev) ch.rev[s - 2] = pdf(c, a, &b, *a_prev);
  } else {
    ch.fwd[0] = pdf_light_origin(c, v(0));
    if (n > 1) ch.fwd[1] = pdf_emit(c, v(0), v(1));
  }
  ch.nee0 = n > 1 && v(1).type == Vertex::kSurface ? pdf_nee(c.s, v(0), v(1)) : 0;
}

// The power-heuristic weight of one strategy of the chain's path: the join with s = ref light vertices, or
// with `merge`, the merge at x_ref. Densities relative to p_conn(ref) are walked outwards from it (a specular
// direction counts 1 per unit solid angle both ways, as path_vertex.cpp's walk has it; a 0 left stands for 1,
// pbrt's remap0); next-event estimation (s = 1) draws x_0 with nee0 instead of the light subpath's density.
double mis_weight_vcm(const Chain& ch, const Mis& m, int ref, bool merge) {
  const int n = ch.n;
  thread_local std::vector<double> r;
  r.assign(n, 0);
  auto remap = [](double x) { return x != 0 ? x : 1; };
  r[ref] = 1;
  for (int s = ref + 1; s < n; ++s) r[s] = r[s - 1] * remap(ch.fwd[s - 1]) / remap(ch.rev[s - 1]);
  for (int s = ref - 1; s >= 0; --s) r[s] = r[s + 1] * remap(ch.rev[s]) / remap(ch.fwd[s]);
  const double k = ch.fwd[0] > 0 ? ch.nee0 / ch.fwd[0] : 0;
  auto conn = [&](int s) { return s == 1 ? r[1] * k : r[s]; };
  auto mrg = [&](int j) { return r[j] * remap(ch.fwd[j]) * m.eta; };
  const double own = merge ? mrg(ref) : conn(ref);
  if (!(own > 0)) return 0;
  double sum = 0;
  for (int s = 0; s < n; ++s)
    if (s == 0 || (m.connect && !ch.delta[s - 1] && !ch.delta[s])) {
      const double q = conn(s) / own;
      sum += q * q;
    }
  if (m.merge)
    for (int j = 1; j + 1 < n; ++j)
      if (!ch.delta[j]) {
        const double q = mrg(j) / own;
        sum += q * q;
      }
  return sum > 0 ? 1 / sum : 0;
}

double weigh(const Pass& p, const Vertex* light, int s, const Vertex* cam, int t, const Vertex& sampled) {
  thread_local Chain ch;
  build_chain(p.pc, light, s, cam, t, sampled, ch);
  return mis_weight_vcm(ch, p.mis, s, false);
}

Color finite_or_zero(Color c) { return finite(c) ? c : Color{}; }

// t = 1: light vertex si − 1 joined to a lens point and splatted; false when it does not reach the film.
bool light_tracing(const Pass& p, const Vertex* light, int si, Sampler& sampler, Splat& splat) {
  const Scene& s = p.pc.s;
  const P2 u = sampler.get2d(Dim::lens_point);
  const Vertex& qs = light[si - 1];
  if (qs.delta) return false;
  Vertex cam;
  cam.type = Vertex::kCamera, cam.p = s.camera.lens_point(u);
  P2 raster;
  if (!s.camera.raster(cam.p, qs.p, p.pc.aspect, raster)) return false;
  const V3 d = cam.p - qs.p;
  const float d2 = dot(d, d);
  const V3 w = d / std::sqrt(d2);
  // We / pdf with pdf = d² / (cos θ · lens area) per unit solid angle at qs (pbrt-v3's Sample_Wi).
  const float cos_cam = dot(w, normalize(s.camera.position - s.camera.look_at));
  const float we = s.camera.importance(-w, p.pc.aspect) * cos_cam * s.camera.lens_area() / d2;
  const Color contrib = qs.beta * bsdf_f(s, qs, w, true) * (std::abs(dot(w, qs.ns)) * we);
  if (!nonzero(contrib) || !visible(s, qs, cam)) return false;
  const int px = std::min(p.width - 1, static_cast<int>(raster.x * p.width)),
            py = std::min(p.height - 1, static_cast<int>(raster.y * p.height));
  splat = {static_cast<uint32_t>(py * p.width + px),
           finite_or_zero(lanes_of(contrib, qs.hero_only) * static_cast<float>(weigh(p, light, si, nullptr, 1, cam)))};
  return true;
}

// s = 1, next-event estimation from camera vertex t − 1 (BDPT's), area lights and the environment map alike.
// Merging alone has none: its strategies are s = 0 and the merges (light subpaths start on the map too).
Color next_event(const Pass& p, const Vertex* cam, int t, Sampler& sampler) {
  const Scene& s = p.pc.s;
  const Vertex& pt = cam[t - 1];
  const float u_pick = sampler.get1d(Dim::light_pick);
  const P2 u = sampler.get2d(Dim::light_point);
  if (pt.delta) return {};
  const V3 x = pt.p + pt.ng * kRayEpsilon;
  LightSample ls;
  if (!p.mis.connect || !sample_light(s, x, u_pick, u, ls)) return {};
  const Color contrib = pt.beta * bsdf_f(s, pt, ls.wi, false) * ls.le * (std::abs(dot(ls.wi, pt.ns)) / ls.pdf);
  if (!nonzero(contrib) || s.occluded({x, ls.wi}, ls.dist * (1 - 1e-4f))) return {};
  Vertex sampled;
  sampled.type = Vertex::kLight, sampled.le = ls.le;
  if (ls.light < 0) {  // the environment map, at infinity (as bdpt.cpp's)
    sampled.infinite = true, sampled.light = p.pc.emitters.env;
    sampled.p = x + ls.wi, sampled.ng = sampled.ns = -ls.wi;
  } else {
    sampled.light = ls.light, sampled.p = ls.p, sampled.ng = sampled.ns = ls.n;
  }
  sampled.pdf_fwd = pdf_light_origin(p.pc, sampled);
  return lanes_of(contrib, pt.hero_only) * static_cast<float>(weigh(p, nullptr, 1, cam, t, sampled));
}

// s, t ≥ 2: light vertex si − 1 joined to camera vertex t − 1.
Color connect(const Pass& p, const Vertex* light, int si, const Vertex* cam, int t) {
  const Vertex &qs = light[si - 1], &pt = cam[t - 1];
  if (qs.delta || pt.delta) return {};
  const V3 w = normalize(pt.p - qs.p);
  const Color contrib =
      qs.beta * bsdf_f(p.pc.s, qs, w, true) * bsdf_f(p.pc.s, pt, -w, false) * pt.beta * geometry(qs, pt);
  if (!nonzero(contrib) || !visible(p.pc.s, qs, pt)) return {};
  return lanes_of(contrib, qs.hero_only || pt.hero_only) * static_cast<float>(weigh(p, light, si, cam, t, Vertex{}));
}

// The merges at camera vertex t − 1: every stored light vertex y within the radius, as the density estimate
// f(z, y.wo) · y.beta / (π r² N_light), each weighed as the merge at x_j of the path light[0 .. j) z cam....
Color merge(const Pass& p, const Vertex* cam, int t) {
  const Vertex& z = cam[t - 1];
  if (z.delta) return {};
  const LightPaths& lp = *p.light;
  const double norm = p.mis.eta;  // π r² N_light
  Color sum{};
  thread_local Chain ch;
  lp.grid.for_each_near(z.p, p.radius, [&](uint32_t i) {
    const int j = lp.merge_j[i];
    if (j + t > p.pc.set.max_depth + 2) return;
    const StoredVertex& y = *lp.merge_v[i];
    if (dot(y.ng, z.ng) <= 0) return;  // the other side of a thin wall
    const Color f = bsdf_f(p.pc.s, z, y.wo, false);
    if (!nonzero(f)) return;
    const Vertex* light = expanded(p.pc.s, &y - j, j);
    build_chain(p.pc, light, j, cam, t, light[0], ch);
    ch.fwd[j] = y.pdf_fwd;  // the merged vertex as the light subpath sampled it
    const Color c = lanes_of(z.beta * f * y.beta, z.hero_only || (y.flags & kHeroOnly)) *
                    static_cast<float>(mis_weight_vcm(ch, p.mis, j, true) / norm);
    if (finite(c)) sum += c;
  });
  return sum;
}

// One camera subpath of pixel `pixel` joined to that pixel's light subpath and merged with the grid.
Color camera_estimate(const Pass& p, const Ray& ray, Sampler& sampler, uint32_t pixel) {
  const IntegratorSettings& set = p.pc.set;
  thread_local std::vector<Vertex> cam_path;
  cam_path.resize(set.max_depth + 2);
  const Vertex* cam = cam_path.data();
  Color l{};
  const int nc = camera_subpath(p.pc, ray, sampler, cam_path.data(), l);
  const PathSpectrum* own = own_path_spectrum();
  l = lanes_of(l, own && own->hero_only);  // the uniform environment's, found after the last vertex
  const int nl = p.light->count[pixel];
  thread_local std::vector<Vertex> light_path;  // the pixel's light subpath, for its joins
  light_path.resize(set.max_depth + 1);
  for (int i = 0; i < nl; ++i) light_path[i] = expand(p.pc.s, p.light->path[pixel][i]);
  const Vertex* light = light_path.data();
  const bool nee = p.pc.s.light_count() > 0;
  for (int t = 2; t <= nc; ++t) {
    const Vertex& pt = cam[t - 1];
    if (nonzero(pt.le)) {  // s = 0
      const float w = pt.light < 0 ? 1 : static_cast<float>(weigh(p, nullptr, 0, cam, t, Vertex{}));
      l += finite_or_zero(lanes_of(pt.beta * pt.le, pt.hero_only) * w);
    }
    if (pt.infinite) break;  // the environment vertex ends the path: only s = 0
    if (nee && t - 1 <= set.max_depth) l += finite_or_zero(next_event(p, cam, t, sampler));
    if (p.mis.connect)
      for (int si = 2; si <= nl && si + t - 2 <= set.max_depth; ++si)
        l += finite_or_zero(connect(p, light, si, cam, t));
    if (p.mis.merge) l += merge(p, cam, t);
  }
  return finite_or_zero(l);
}

struct Tiles {
  int x, y, count;
  Tiles(int width, int height) : x((width + kTile - 1) / kTile), y((height + kTile - 1) / kTile), count(x * y) {}
  template <typename F>
  void for_each_pixel(int t, int width, int height, F&& f) const {
    const int x0 = (t % x) * kTile, y0 = (t / x) * kTile;
    for (int py = y0; py < std::min(y0 + kTile, height); ++py)
      for (int px = x0; px < std::min(x0 + kTile, width); ++px) f(px, py);
  }
};

// job(tile, worker) for every tile, from `threads` workers; the caller's thread reports progress meanwhile.
// Returns the workers' CPU time in ns.
template <typename Job>
long long for_each_tile(int threads, int tiles, const std::atomic<bool>* cancel, const std::function<void(int)>& tick,
                        Job&& job) {
  std::atomic<int> next{0}, done{0}, running{threads};
  std::atomic<long long> cpu{0};
  std::mutex mutex;
  std::condition_variable finished;
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w)
    pool.emplace_back([&, w] {
      const long long start = thread_cpu_ns();
      for (int t; (t = next.fetch_add(1)) < tiles && !(cancel && cancel->load()); done.fetch_add(1)) job(t, w);
      cpu.fetch_add(thread_cpu_ns() - start);
      std::lock_guard<std::mutex> lock(mutex);
      if (--running == 0) finished.notify_one();
    });
  {  // woken when the last worker ends, not at the next tick: an iteration of a small image takes milliseconds
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(100), [&] { return running.load() == 0; }))
      if (tick) tick(done.load());
  }
  for (auto& th : pool) th.join();
  return cpu.load();
}

struct Workers {
  std::vector<std::unique_ptr<Sampler>> camera, light;
};

// Iteration `it`'s sample: sample `it` of a set of the next power of two above it + 1 points (2^(r + 1) for
// the iterations 2^r − 1 ... 2^(r + 1) − 2), so that it does not depend on how many iterations follow: the
// first k are the same whether k is --spp or what --time reached. The random sampler's streams are those of
// sample `it` whatever the count; a structured sampler's stratification then holds within a set only.
struct IterationSample {
  int index, count;
};
IterationSample sample_of(int it) {
  int count = 2;
  while (count <= it + 1) count *= 2;
  return {it, count};
}

// The light pass of iteration `it`: every pixel's light subpath (in tile order), its light-tracing splats
// into `film`, and the grid of its mergeable vertices.
long long light_pass(const Pass& p, const RenderSettings& rs, IterationSample sample, int threads, Workers& w,
                     LightPaths& lp, SplatFilm* film, const std::atomic<bool>* cancel,
                     const std::function<void(int)>& tick) {
  const Tiles tiles(rs.width, rs.height);
  struct PathRecord {
    uint32_t pixel, offset;
    uint16_t count;
  };
  std::vector<std::vector<PathRecord>> records(tiles.count);
  lp.tiles.resize(tiles.count);
  const int max_n = p.pc.set.max_depth + 1;
  const long long cpu = for_each_tile(threads, tiles.count, cancel, tick, [&](int t, int wi) {
    Sampler& sampler = *w.light[wi];
    std::vector<StoredVertex>& v = lp.tiles[t];
    v.clear();
    std::vector<Splat> splats;
    std::vector<Vertex> path(max_n);
    tiles.for_each_pixel(t, rs.width, rs.height, [&](int x, int y) {
      sampler.start(x, y, sample.index, sample.count);
      const OwnLanes lanes(p.spectrum);
      const int n = light_subpath(p.pc, sampler, path.data());
      records[t].push_back(
          {static_cast<uint32_t>(y * rs.width + x), static_cast<uint32_t>(v.size()), static_cast<uint16_t>(n)});
      for (int i = 0; i < n; ++i) v.push_back(store(path[i]));
      if (!film) return;
      Splat splat;
      for (int si = 2; si <= n; ++si)
        if (light_tracing(p, path.data(), si, sampler, splat) && nonzero(splat.l))
          splat.l = p.to_rgb(splat.l), splats.push_back(splat);
    });
    v.shrink_to_fit();
    if (film) film->submit(t, std::move(splats));
  });
  lp.merge_v.clear(), lp.merge_j.clear();
  lp.path.assign(static_cast<size_t>(rs.width) * rs.height, nullptr), lp.count.assign(lp.path.size(), 0);
  std::vector<V3> points;
  for (int t = 0; t < tiles.count; ++t)
    for (const PathRecord& r : records[t]) {
      const StoredVertex* path = lp.tiles[t].data() + r.offset;
      lp.path[r.pixel] = path, lp.count[r.pixel] = r.count;
      for (int j = 1; p.mis.merge && j < r.count; ++j)
        if (!(path[j].flags & kDelta))
          lp.merge_v.push_back(&path[j]), lp.merge_j.push_back(static_cast<uint16_t>(j)), points.push_back(path[j].p);
    }
  // Cells of twice the radius: a query visits 2 × 2 × 2 of them, not 3 × 3 × 3 (SmallVCM's choice; one
  // 128 × 96 × 8 render of smallpt_quad_light, one thread: 5.6 s against 6.4 s with cells of the radius).
  if (p.mis.merge) lp.grid.build(points, 2 * p.radius);
  return cpu;
}

long long camera_pass(const Pass& p, const RenderSettings& rs, IterationSample sample, int threads, Workers& w,
                      std::vector<double>& sum, const std::atomic<bool>* cancel, const std::function<void(int)>& tick) {
  const Tiles tiles(rs.width, rs.height);
  return for_each_tile(threads, tiles.count, cancel, tick, [&](int t, int wi) {
    Sampler& sampler = *w.camera[wi];
    tiles.for_each_pixel(t, rs.width, rs.height, [&](int x, int y) {
      sampler.start(x, y, sample.index, sample.count);
      const OwnLanes lanes(p.spectrum);
      const P2 pixel = sampler.get2d(Dim::pixel), lens = sampler.get2d(Dim::lens);
      const Ray ray = p.pc.s.camera.ray((x + pixel.x) / rs.width, (y + pixel.y) / rs.height, p.pc.aspect, lens);
      const uint32_t px = static_cast<uint32_t>(y * rs.width + x);
      const Color l = p.to_rgb(camera_estimate(p, ray, sampler, px));
      double* d = &sum[px * 3];
      d[0] += l.r, d[1] += l.g, d[2] += l.b;
    });
  });
}

Pass make_pass(const Scene& scene, const RenderSettings& rs, const IntegratorSettings& set, VcmMode mode, int it,
               float base_radius) {
  const float aspect = static_cast<float>(rs.width) / rs.height;
  Pass p{PathContext{scene, set, aspect}, {}, rs.width, rs.height, 0};
  // Knaus & Zwicker 2011: r_i² ∝ i^(α − 1) keeps the estimate consistent.
  p.radius = base_radius * std::pow(static_cast<float>(it + 1), (set.vcm_alpha - 1) / 2);
  const double n_light = static_cast<double>(rs.width) * rs.height;
  p.mis = {mode != VcmMode::vm, mode != VcmMode::bpt, kPi * static_cast<double>(p.radius) * p.radius * n_light};
  return p;
}

Workers make_workers(const RenderSettings& rs, uint64_t seed, int threads, const SampleLayout& camera,
                     const SampleLayout& light) {
  Workers w;
  // Each iteration visits every pixel once: a structured sampler's per-pixel tables (made for a pixel's run
  // of consecutive samples) would be remade per sample, so its points are computed per call instead.
  SamplerOptions options = rs.sampler_options;
  options.max_table = 0;
  for (int i = 0; i < threads; ++i) {
    w.camera.push_back(make_sampler(rs.sampler, seed, options));
    w.camera.back()->set_layout(camera);
    // Another seed: the light subpaths must not be correlated with the camera subpaths they are joined to.
    w.light.push_back(make_sampler(rs.sampler, seed ^ 0x9e3779b97f4a7c15ULL, options));
    w.light.back()->set_layout(light);
  }
  return w;
}

int thread_count(const RenderSettings& rs) {
  return rs.threads > 0 ? rs.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// A run of iterations: what they share (samplers, the light pass's storage) and the sum of their images.
struct Run {
  Run(const Scene& sc, const RenderSettings& r, const IntegratorSettings& st, VcmMode m)
      : scene(sc), rs(r), set(st), mode(m) {}
  const Scene& scene;
  const RenderSettings& rs;
  const IntegratorSettings& set;
  VcmMode mode;
  int threads = thread_count(rs), tiles = Tiles(rs.width, rs.height).count;
  float base_radius = vcm_base_radius(scene, set, rs.width, rs.height);
  SampleLayout camera_layout = bdpt_layout(set), light_layout = light_pass_layout();
  Workers workers;
  LightPaths lp;
  std::vector<double> sum = std::vector<double>(static_cast<size_t>(rs.width) * rs.height * 3, 0.0);
  long long cpu = 0;
  int done = 0;  // iterations summed
};

// Iteration run.done, added to run.sum unless `cancel` stops it (then dropped whole); false when stopped.
// tick(phase, tiles done) reports progress (phase 0: the light pass, 1: the camera pass).
bool iterate(Run& run, const std::atomic<bool>* cancel, const std::function<void(int, int)>& tick) {
  const int it = run.done;
  const IterationSample sample = sample_of(it);
  if (run.workers.camera.empty())
    run.workers = make_workers(run.rs, run.rs.seed, run.threads, run.camera_layout, run.light_layout);
  auto phase = [&](int ph) {
    return std::function<void(int)>([&, ph](int d) {
      if (tick) tick(ph, d);
    });
  };
  Pass p = make_pass(run.scene, run.rs, run.set, run.mode, it, run.base_radius);
  PathSpectrum spectrum;
  if (run.scene.spectral) {
    // One wavelength set per iteration, stratified over the iterations (the golden-ratio sequence, offset
    // per seed by a hash: neighbouring seeds must not start on neighbouring wavelengths), since merging needs
    // every subpath of an iteration on the same lanes.
    const double u = (it + 1) * 0.6180339887498949 + static_cast<double>(mix64(run.rs.seed) >> 11) * 0x1p-53;
    spectrum = run.scene.spectral->path(static_cast<float>(u - std::floor(u)));
    p.spectrum = &spectrum;
  }
  const RenderSettings& rs = run.rs;
  SplatFilm film(rs.width, rs.height);
  run.cpu +=
      light_pass(p, rs, sample, run.threads, run.workers, run.lp, p.mis.connect ? &film : nullptr, cancel, phase(0));
  Pass q = p;
  q.light = &run.lp;
  std::vector<double> pass_sum(run.sum.size(), 0.0);
  run.cpu += camera_pass(q, rs, sample, run.threads, run.workers, pass_sum, cancel, phase(1));
  if (cancel && cancel->load()) return false;
  for (size_t i = 0; i < run.sum.size(); ++i) run.sum[i] += pass_sum[i] + film.sum()[i];
  ++run.done;
  return true;
}

Image average(const Run& run) {
  Image img{run.rs.width, run.rs.height, std::vector<float>(run.sum.size(), 0.0f)};
  for (size_t i = 0; run.done > 0 && i < run.sum.size(); ++i) img.rgb[i] = static_cast<float>(run.sum[i] / run.done);
  return img;
}

class Vcm final : public Integrator {
 public:
  Vcm(const IntegratorSettings& settings, VcmMode mode) : settings_(settings), mode_(mode) {}
  Image render(const Scene& scene, const RenderSettings& rs, RenderStats& stats, const ProgressFn& progress,
               const std::atomic<bool>* cancel) const override;
  Image render_for(double seconds, const Scene& scene, const RenderSettings& rs, RenderStats& stats,
                   const ProgressFn& progress, const PassFn& on_pass, const std::atomic<bool>* cancel) const override;

 private:
  IntegratorSettings settings_;
  VcmMode mode_;
};

void fill_stats(const Run& run, double seconds, RenderStats& stats) {
  stats.seconds = seconds;
  stats.cpu_seconds = static_cast<double>(run.cpu) * 1e-9;
  stats.paths = static_cast<long long>(run.rs.width) * run.rs.height * run.done;
  stats.spp = run.done;
}

Image Vcm::render(const Scene& scene, const RenderSettings& rs, RenderStats& stats, const ProgressFn& progress,
                  const std::atomic<bool>* cancel) const {
  const auto start = std::chrono::steady_clock::now();
  Run run(scene, rs, settings_, mode_);
  const int tiles = run.tiles;
  auto tick = [&](int phase, int d) {
    if (progress) progress((2 * run.done + phase) * tiles + d, 2 * rs.spp * tiles);
  };
  while (run.done < rs.spp && iterate(run, cancel, tick)) {
  }
  if (progress) progress(2 * run.done * tiles, 2 * rs.spp * tiles);
  fill_stats(run, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), stats);
  stats.interrupted = run.done < rs.spp;
  return average(run);
}

// Iterations add up, so the time is spent on one run of them: the first always finishes, each next one
// starts while time is left, and the one still running when it is up is dropped. The image is the --spp
// render of the iterations done (an iteration's samples do not depend on how many follow: sample_of).
Image Vcm::render_for(double seconds, const Scene& scene, const RenderSettings& rs, RenderStats& stats,
                      const ProgressFn& progress, const PassFn& on_pass, const std::atomic<bool>* cancel) const {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  std::atomic<bool> stop{false}, finished{false}, first{true};
  std::thread watch([&] {  // stops the iteration running at the end of the budget (not the first)
    while (!finished.load()) {
      if ((cancel && cancel->load()) || (!first.load() && elapsed() >= seconds)) stop.store(true);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  Run run(scene, rs, settings_, mode_);
  int estimate = 1;  // the iterations expected to fit, for the progress bar
  auto tick = [&](int phase, int d) {
    if (progress) progress((2 * run.done + phase) * run.tiles + d, 2 * estimate * run.tiles);
  };
  if (on_pass) on_pass(1, 1, seconds);
  iterate(run, &stop, tick);
  first.store(false);
  if (run.done > 0 && elapsed() < seconds) {
    estimate = std::max(2, static_cast<int>(seconds / elapsed()));
    if (on_pass) on_pass(2, estimate, seconds - elapsed());
    while (!stop.load() && elapsed() < seconds && iterate(run, &stop, tick)) estimate = std::max(estimate, run.done);
  }
  finished.store(true);
  watch.join();
  fill_stats(run, elapsed(), stats);
  stats.passes = run.done + (stop.load() && !(cancel && cancel->load()) ? 1 : 0);
  stats.interrupted = run.done == 0 && cancel && cancel->load();
  return average(run);
}

}  // namespace

float vcm_scene_radius(const Scene& s, float aspect) {
  V3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  bool any = false;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      Hit h;
      if (!s.intersect(s.camera.ray((i + 0.5f) / 16, (j + 0.5f) / 16, aspect, {0.5f, 0.5f}), 1e30f, h)) continue;
      lo = {std::min(lo.x, h.p.x), std::min(lo.y, h.p.y), std::min(lo.z, h.p.z)};
      hi = {std::max(hi.x, h.p.x), std::max(hi.y, h.p.y), std::max(hi.z, h.p.z)};
      any = true;
    }
  const float r = any ? length(hi - lo) / 2 : 0;
  return r > 0 ? r : 1;
}

float vcm_pixel_footprint(const Scene& s, int width, int height) {
  const float aspect = static_cast<float>(width) / height;
  double sum = 0;
  int hits = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      const float sx = (i + 0.5f) / 16, sy = (j + 0.5f) / 16;
      const Ray r = s.camera.ray(sx, sy, aspect, {0.5f, 0.5f});
      const V3 d1 = s.camera.ray(sx + 1.0f / width, sy, aspect, {0.5f, 0.5f}).d;
      Hit h;
      if (!s.intersect(r, 1e30f, h)) continue;
      sum += static_cast<double>(length(h.p - r.o)) * length(d1 - r.d), ++hits;
    }
  const float f = hits > 0 ? static_cast<float>(sum / hits) : 0;
  return f > 0 ? f : vcm_scene_radius(s, aspect) / std::max(width, height);
}

float vcm_base_radius(const Scene& s, const IntegratorSettings& settings, int width, int height) {
  return settings.vcm_radius > 0 ? settings.vcm_radius
                                 : settings.vcm_radius_pixels * vcm_pixel_footprint(s, width, height);
}

VcmLightPassStats vcm_light_pass_stats(const Scene& s, const RenderSettings& rs) {
  const Pass p =
      make_pass(s, rs, rs.integrator, VcmMode::vcm, 0, vcm_base_radius(s, rs.integrator, rs.width, rs.height));
  const int threads = thread_count(rs);
  const SampleLayout camera_layout = bdpt_layout(rs.integrator), light_layout = light_pass_layout();
  Workers w = make_workers(rs, rs.seed, threads, camera_layout, light_layout);
  LightPaths lp;
  light_pass(p, rs, sample_of(0), threads, w, lp, nullptr, nullptr, {});
  VcmLightPassStats st;
  st.vertices = lp.vertices(), st.merge_points = static_cast<long long>(lp.merge_v.size());
  st.vertex_bytes = sizeof(StoredVertex);
  st.grid_bytes = lp.grid.bytes() + lp.merge_v.size() * (sizeof(const StoredVertex*) + sizeof(uint16_t)) +
                  lp.path.size() * (sizeof(const StoredVertex*) + sizeof(uint16_t));
  return st;
}

VcmStrategyWeights vcm_path_weights(const Scene& s, const IntegratorSettings& settings, VcmMode mode, float aspect,
                                    double eta, const std::vector<Vertex>& v) {
  const int n = static_cast<int>(v.size());
  const PathContext pc{s, settings, aspect};
  const Mis mis{mode != VcmMode::vm, mode != VcmMode::bpt, eta};
  // The camera subpath of a split: the path's tail reversed, its densities swapped to the camera's convention.
  std::vector<Vertex> cam(v.rbegin(), v.rend());
  for (Vertex& x : cam) std::swap(x.pdf_fwd, x.pdf_rev);
  VcmStrategyWeights w{std::vector<double>(n, 0), std::vector<double>(n, 0)};
  Chain ch;
  for (int si = 0; si < n; ++si) {
    const int t = n - si;
    const bool valid = si == 0 ? v[0].light >= 0 : mis.connect && !v[si - 1].delta && !v[si].delta && n > 2;
    if (!valid) continue;
    build_chain(pc, v.data(), si, cam.data(), t, si == 1 ? v[0] : cam[0], ch);
    w.join[si] = mis_weight_vcm(ch, mis, si, false);
  }
  for (int j = 1; mis.merge && j + 1 < n; ++j) {
    if (v[j].delta) continue;
    build_chain(pc, v.data(), j, cam.data(), n - j, v[0], ch);
    ch.fwd[j] = v[j].pdf_fwd;
    w.merge[j] = mis_weight_vcm(ch, mis, j, true);
  }
  return w;
}

std::unique_ptr<Integrator> make_vcm(const IntegratorSettings& settings, VcmMode mode) {
  if (!(settings.vcm_radius >= 0) || !std::isfinite(settings.vcm_radius))
    throw std::invalid_argument("--vcm-radius: expected a non-negative number (0: from the scene), got " +
                                std::to_string(settings.vcm_radius));
  if (!(settings.vcm_alpha > 0 && settings.vcm_alpha <= 1))
    throw std::invalid_argument("--vcm-alpha: expected a number in (0, 1], got " + std::to_string(settings.vcm_alpha));
  if (!(settings.vcm_radius_pixels > 0) || !std::isfinite(settings.vcm_radius_pixels))
    throw std::invalid_argument("--vcm-radius-pixels: expected a positive number, got " +
                                std::to_string(settings.vcm_radius_pixels));
  return std::make_unique<Vcm>(settings, mode);
}

}  // namespace nkr
