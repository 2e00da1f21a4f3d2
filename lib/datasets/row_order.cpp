#include "row_order.h"

#include <algorithm>

#include "input_error.h"
#include "text_format.h"

namespace nk {
namespace {

constexpr size_t kNone = static_cast<size_t>(-1);

struct Defect {
  size_t dropped, kept;  // the row dropped, and the earlier kept row it conflicts with (kNone: its values are bad)
  bool repeat;           // an exact repeat of `kept`
};

}  // namespace

std::vector<size_t> monotonic_rows(const std::string& file, const std::vector<RowKey>& rows,
                                   const std::function<bool(size_t, size_t)>& same, std::vector<std::string>& warnings,
                                   double lo, double hi) {
  std::vector<size_t> order(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) order[i] = i;
  // The file's direction is that of most of its steps, so one typo at an end cannot flip it.
  long up = 0;
  for (size_t i = 1; i < rows.size(); ++i) up += rows[i].nm > rows[i - 1].nm ? 1 : rows[i].nm < rows[i - 1].nm ? -1 : 0;
  if (up < 0 || (up == 0 && rows.size() > 1 && rows.back().nm < rows.front().nm))
    std::reverse(order.begin(), order.end());

  std::vector<size_t> kept;
  std::vector<Defect> defects;
  for (size_t i : order) {
    if (!rows[i].defect.empty()) {
      defects.push_back({i, kNone, false});
      continue;
    }
    if (kept.empty() || rows[i].nm > rows[kept.back()].nm) {
      kept.push_back(i);
      continue;
    }
    defects.push_back({i, kept.back(), rows[i].nm == rows[kept.back()].nm && same(i, kept.back())});
  }
  // The rows the compile reads: those inside [lo, hi] and the nearest beyond each end.
  double used_lo = lo, used_hi = hi;
  for (size_t i : kept) {
    if (rows[i].nm < lo) used_lo = rows[i].nm;
    if (rows[i].nm > hi && used_hi == hi) used_hi = rows[i].nm;
  }
  auto used = [&](size_t i) { return rows[i].nm >= used_lo && rows[i].nm <= used_hi; };
  for (const Defect& d : defects) {
    const RowKey& a = rows[d.dropped];
    if (d.kept == kNone) {
      if (used(d.dropped)) throw InputError(file, a.line, a.defect);
      warnings.push_back(
          fmt::format("{}:{}: {} at {:.6g} nm, outside the {:g}-{:g} nm the compile uses; the row is dropped", file,
                      a.line, a.defect, a.nm, lo, hi));
      continue;
    }
    const RowKey& b = rows[d.kept];
    if (d.repeat) {
      warnings.push_back(fmt::format("{}:{}: repeats line {} exactly; the repeat is dropped", file, a.line, b.line));
      continue;
    }
    const std::string what =
        a.nm == b.nm ? fmt::format("the same wavelength ({:.6g} nm) as line {} with other values", a.nm, b.line)
                     : fmt::format("wavelength {:.6g} nm out of order after {:.6g} nm on line {}", a.nm, b.nm, b.line);
    if (used(d.dropped) || used(d.kept))
      throw InputError(file, a.line,
                       what + ": rows must be strictly monotonic in wavelength (inside the range the compile uses, " +
                           fmt::format("{:g}-{:g} nm, every row counts)", lo, hi));
    warnings.push_back(fmt::format("{}:{}: {}, outside the {:g}-{:g} nm the compile uses; the row is dropped", file,
                                   a.line, what, lo, hi));
  }
  return kept;
}

}  // namespace nk
