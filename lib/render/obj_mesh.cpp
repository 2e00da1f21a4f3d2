#include "obj_mesh.h"

#include "input_error.h"
#include "text_fields.h"

namespace nkr {

std::vector<Triangle> load_obj(const std::string& path, int material, float scale, V3 translate) {
  const auto lines = nk::read_text_lines(path);
  std::vector<V3> v;
  std::vector<Triangle> tris;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    const auto f = nk::split_fields(lines[i].substr(0, lines[i].find('#')));
    if (f.empty()) continue;
    if (f[0] == "v") {
      if (f.size() < 4) throw nk::InputError(path, ln, "expected 'v x y z'");
      float c[3];
      for (int k = 0; k < 3; ++k) {
        auto x = nk::parse_number(f[k + 1]);
        if (!x) throw nk::InputError(path, ln, "expected a number, got '" + f[k + 1] + "'");
        c[k] = static_cast<float>(*x);
      }
      v.push_back(V3{c[0], c[1], c[2]} * scale + translate);
    } else if (f[0] == "f") {
      if (f.size() < 4) throw nk::InputError(path, ln, "expected a face of at least three vertices");
      std::vector<int> idx;
      for (size_t k = 1; k < f.size(); ++k) {
        auto x = nk::parse_number(f[k].substr(0, f[k].find('/')));
        if (!x || *x != std::floor(*x) || *x == 0) throw nk::InputError(path, ln, "expected a vertex index, got '" + f[k] + "'");
        const long n = static_cast<long>(*x), index = n > 0 ? n - 1 : static_cast<long>(v.size()) + n;
        if (index < 0 || index >= static_cast<long>(v.size()))
          throw nk::InputError(path, ln, "vertex index " + f[k] + " out of range (" + std::to_string(v.size()) + " vertices so far)");
        idx.push_back(static_cast<int>(index));
      }
      for (size_t k = 2; k < idx.size(); ++k) tris.push_back({v[idx[0]], v[idx[k - 1]], v[idx[k]], material});
    }
  }
  if (tris.empty()) throw nk::InputError(path, 0, "no faces: expected 'v' and 'f' lines");
  return tris;
}

}  // namespace nkr
