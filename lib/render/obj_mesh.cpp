#include "obj_mesh.h"

#include <ostream>
#include <filesystem>

#include "input_error.h"
#include "text_fields.h"

namespace nkr {
namespace {
bool degenerate(const Triangle& t) {
  const float area2 = length(cross(t.b - t.a, t.c - t.a));
  return !(area2 > 0) || !std::isfinite(area2);
}
}  // namespace

std::vector<Triangle> load_obj(const std::string& path, int material, float scale, V3 translate,
                               std::ostream* warnings) {
  std::error_code ec;
  if (const auto bytes = std::filesystem::file_size(path, ec); !ec && bytes > kMaxObjBytes)
    throw nk::InputError(
        path, 0,
        "file of " + std::to_string(bytes) + " bytes: at most " + std::to_string(kMaxObjBytes) + " bytes are read");
  const auto lines = nk::read_text_lines(path);
  long dropped = 0;
  std::vector<V3> v, vn;
  std::vector<Triangle> tris;
  auto numbers3 = [&](const std::vector<std::string>& f, int ln) {
    float c[3];
    for (int k = 0; k < 3; ++k) {
      auto x = nk::parse_number(f[k + 1]);
      if (!x) throw nk::InputError(path, ln, "expected a number, got '" + f[k + 1] + "'");
      c[k] = static_cast<float>(*x);
      if (!std::isfinite(c[k])) throw nk::InputError(path, ln, "expected a finite number, got '" + f[k + 1] + "'");
    }
    return V3{c[0], c[1], c[2]};
  };
  // A 1-based or negative (relative) index into a list of `size` so far; -1 when the field is empty.
  auto index = [&](const std::string& field, size_t size, const char* what, int ln) -> long {
    if (field.empty()) return -1;
    auto x = nk::parse_number(field);
    if (!x || *x != std::floor(*x) || *x == 0)
      throw nk::InputError(path, ln, std::string("expected a ") + what + " index, got '" + field + "'");
    const double limit = static_cast<double>(size);  // checked in double: a long cannot hold every number read
    const long n = std::fabs(*x) <= limit ? static_cast<long>(*x) : 0, i = n > 0   ? n - 1
                                                                           : n < 0 ? static_cast<long>(size) + n
                                                                                   : -1;
    if (i < 0 || i >= static_cast<long>(size))
      throw nk::InputError(
          path, ln, std::string(what) + " index " + field + " out of range (" + std::to_string(size) + " so far)");
    return i;
  };
  for (size_t i = 0; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    const auto f = nk::split_fields(lines[i].substr(0, lines[i].find('#')));
    if (f.empty()) continue;
    if (f[0] == "v") {
      if (f.size() < 4) throw nk::InputError(path, ln, "expected 'v x y z'");
      v.push_back(numbers3(f, ln) * scale + translate);
    } else if (f[0] == "vn") {
      if (f.size() < 4) throw nk::InputError(path, ln, "expected 'vn x y z'");
      const V3 n = numbers3(f, ln);
      if (!(length(n) > 0) || !finite(n)) throw nk::InputError(path, ln, "expected a normal of non-zero length");
      vn.push_back(normalize(n) * (scale < 0 ? -1.0f : 1.0f));
    } else if (f[0] == "f") {
      if (f.size() < 4) throw nk::InputError(path, ln, "expected a face of at least three vertices");
      std::vector<long> idx, nidx;  // position and normal (-1: none) of each corner: v, v/vt, v//vn, v/vt/vn
      for (size_t k = 1; k < f.size(); ++k) {
        const std::string& c = f[k];
        const size_t s1 = c.find('/'), s2 = s1 == std::string::npos ? s1 : c.find('/', s1 + 1);
        const long p = index(c.substr(0, s1), v.size(), "vertex", ln);
        if (p < 0) throw nk::InputError(path, ln, "expected a vertex index, got '" + c + "'");
        idx.push_back(p);
        nidx.push_back(s2 == std::string::npos ? -1 : index(c.substr(s2 + 1), vn.size(), "normal", ln));
      }
      for (size_t k = 2; k < idx.size(); ++k) {
        Triangle t{v[idx[0]], v[idx[k - 1]], v[idx[k]], material};
        const long n0 = nidx[0], n1 = nidx[k - 1], n2 = nidx[k];
        if (n0 >= 0 && n1 >= 0 && n2 >= 0) {  // a face with a normal at every corner is shaded smooth
          t.smooth = true, t.na = vn[n0], t.nb = vn[n1], t.nc = vn[n2];
          t.ta = t.tb = t.tc = t.b - t.a;
        }
        if (degenerate(t)) {
          ++dropped;
          continue;
        }
        if (tris.size() == kMaxTriangles)
          throw nk::InputError(path, ln, "more than " + std::to_string(kMaxTriangles) + " triangles");
        tris.push_back(t);
      }
    }
  }
  if (dropped > 0 && warnings)  // one line for the whole file: a scanned mesh can hold thousands of slivers
    *warnings << "warning: " << path << ": dropped " << dropped << " degenerate (zero-area) triangle"
              << (dropped == 1 ? "" : "s") << "\n";
  if (tris.empty())
    throw nk::InputError(path, 0,
                         dropped > 0 ? "every face is degenerate (zero area)" : "no faces: expected 'v' and 'f' lines");
  return tris;
}

}  // namespace nkr
