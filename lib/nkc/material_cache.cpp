#include "material_cache.h"

#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <type_traits>

#include "atomic_file.h"
#include "parallel.h"
#include "sha256.h"

namespace nk {
namespace fs = std::filesystem;
namespace {

// A cached type's fields, in stored order, written once for both directions: T is the type (reading) or the
// const type (writing), A the Writer or the Reader below. A field added to one of these types must be added
// here, and kCacheFormat bumped (the size checks at the end of this file fail until it is).
template <class T, class U>
using Is = std::enable_if_t<std::is_same_v<std::remove_const_t<T>, U>>;

template <class A, class T>
Is<T, NkRow> fields(A& a, T& x) {
  a(x.wavelength_nm, x.n, x.k, x.r0, x.line);
}
template <class A, class T>
Is<T, NkTable> fields(A& a, T& x) {
  a(x.source, x.format, x.unit, x.citation, x.description, x.rows, x.warnings);
}
template <class A, class T>
Is<T, FilmSpec> fields(A& a, T& x) {
  a(x.dataset, x.d_min_nm, x.d_max_nm);
}
template <class A, class T>
Is<T, CatalogEntry> fields(A& a, T& x) {
  a(x.name, x.display_name, x.dataset, x.why, x.film);
}
template <class A, class T>
Is<T, Resampled> fields(A& a, T& x) {
  a(x.n, x.k, x.clamped);
}
template <class A, class T>
Is<T, R0Validation> fields(A& a, T& x) {
  a(x.rows_checked, x.max_abs_dr, x.max_line, x.warned_lines, x.inconsistent);
}
template <class A, class T>
Is<T, F82Tint> fields(A& a, T& x) {
  a(x.f0, x.f82, x.tint, x.a);
}
template <class A, class T>
Is<T, RgbIor> fields(A& a, T& x) {
  a(x.n, x.k);
}
template <class A, class T>
Is<T, ModelError> fields(A& a, T& x) {
  a(x.max_de, x.mean_de, x.angle_of_max_deg, x.max_de_below_60);
}
template <class A, class T>
Is<T, CheapModels> fields(A& a, T& x) {
  a(x.f82, x.projected, x.sampled, x.schlick_error, x.f82_error, x.projected_error, x.sampled_error);
}
template <class A, class T>
Is<T, RoughTables> fields(A& a, T& x) {
  a(x.e_f, x.f_avg, x.f_ms, x.f_ms_rgb, x.f_ms_de);
}
template <class A, class T>
Is<T, FilmAxes> fields(A& a, T& x) {
  a(x.mu_count, x.d_min_nm, x.d_max_nm, x.d_count);
}
template <class A, class T>
Is<T, FilmLutError> fields(A& a, T& x) {
  a(x.worst, x.worst_mu, x.worst_d_nm, x.angle_only, x.thickness_only, x.points);
}
template <class A, class T>
Is<T, FilmTables> fields(A& a, T& x) {
  a(x.table, x.sha256, x.axes, x.rgb, x.error, x.met);
}
template <class A, class T>
Is<T, MaterialLut> fields(A& a, T& x) {
  a(x.entry, x.table, x.sha256, x.nk, x.rgb, x.f0, x.f82, x.negative, x.above_one, x.r0, x.models);
}
template <class A, class T>
Is<T, AlbedoTables> fields(A& a, T& x) {
  a(x.mu_count, x.r_count, x.e, x.e_avg);
}

// Numbers as their bytes (exact), sizes as 8 bytes, then the elements.
struct Writer {
  std::string out;
  template <class T>
  std::enable_if_t<std::is_arithmetic_v<T>> io(const T& x) {
    out.append(reinterpret_cast<const char*>(&x), sizeof x);
  }
  void io(const std::string& s) { io(static_cast<uint64_t>(s.size())), out += s; }
  template <class T, size_t N>
  void io(const std::array<T, N>& v) {
    for (const T& x : v) io(x);
  }
  template <class T>
  void io(const std::vector<T>& v) {
    io(static_cast<uint64_t>(v.size()));
    for (const T& x : v) io(x);
  }
  template <class T>
  void io(const std::optional<T>& o) {
    io(o.has_value());
    if (o) io(*o);
  }
  template <class T>
  auto io(const T& x) -> decltype(fields(*this, x)) {
    fields(*this, x);
  }
  template <class... T>
  void operator()(const T&... x) {
    (io(x), ...);
  }
};

// The inverse, checking every length against what is left: bytes that are not a whole value throw.
struct Reader {
  const char *at, *end;
  void need(uint64_t bytes) const {
    if (bytes > static_cast<uint64_t>(end - at)) throw std::runtime_error("the payload ends inside a value");
  }
  template <class T>
  std::enable_if_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>> io(T& x) {
    need(sizeof x);
    std::memcpy(&x, at, sizeof x);
    at += sizeof x;
  }
  void io(bool& b) {
    uint8_t v = 0;
    io(v);
    if (v > 1) throw std::runtime_error("a flag is neither 0 nor 1");
    b = v == 1;
  }
  uint64_t size() {
    uint64_t n = 0;
    io(n);
    need(n);  // every element takes at least one byte: a wild size cannot ask for a wild allocation
    return n;
  }
  void io(std::string& s) {
    const uint64_t n = size();
    s.assign(at, n);
    at += n;
  }
  template <class T, size_t N>
  void io(std::array<T, N>& v) {
    for (T& x : v) io(x);
  }
  template <class T>
  void io(std::vector<T>& v) {
    v.resize(size());
    for (T& x : v) io(x);
  }
  template <class T>
  void io(std::optional<T>& o) {
    bool has = false;
    io(has);
    if (!has) return o.reset();
    T x{};
    io(x);
    o = std::move(x);
  }
  template <class T>
  auto io(T& x) -> decltype(fields(*this, x)) {
    fields(*this, x);
  }
  template <class... T>
  void operator()(T&... x) {
    (io(x), ...);
  }
};

template <class T>
std::string bytes_of(const T& x) {
  Writer w;
  w.io(x);
  return std::move(w.out);
}

template <class T>
T from_bytes(const std::string& bytes) {
  Reader r{bytes.data(), bytes.data() + bytes.size()};
  T x{};
  r.io(x);
  if (r.at != r.end) throw std::runtime_error("the payload goes on after its last value");
  return x;
}

constexpr char kMagic[8] = {'N', 'K', 'C', 'C', 'A', 'C', 'H', 'E'};
constexpr size_t kHashSize = 64;  // hex SHA-256
constexpr size_t kHeaderSize = sizeof kMagic + 4 + kHashSize + 8 + kHashSize;

std::string entry_text(const std::string& key, const std::string& payload) {
  Writer w;
  w.out.append(kMagic, sizeof kMagic);
  w.io(static_cast<uint32_t>(kCacheFormat));
  w.out += key;
  w.io(static_cast<uint64_t>(payload.size()));
  w.out += sha256_text(payload);
  return w.out + payload;
}

// The payload of the entry at `path` if it is whole and has `key`; nullopt if there is none; throws saying
// what is wrong with one that is there.
std::optional<std::string> read_entry(const std::string& path, const std::string& key) {
  const std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!f) return std::nullopt;
  char header[kHeaderSize];
  struct stat st {};
  if (::fstat(fileno(f.get()), &st) != 0) throw std::runtime_error("unreadable");
  if (std::fread(header, 1, kHeaderSize, f.get()) != kHeaderSize) throw std::runtime_error("truncated header");
  if (std::memcmp(header, kMagic, sizeof kMagic) != 0) throw std::runtime_error("not a cache entry");
  Reader r{header + sizeof kMagic, header + kHeaderSize};
  uint32_t format = 0;
  uint64_t size = 0;
  r.io(format);
  if (format != kCacheFormat)
    throw std::runtime_error("format " + std::to_string(format) + ", not " + std::to_string(kCacheFormat));
  if (key.compare(0, kHashSize, r.at, kHashSize) != 0) throw std::runtime_error("another key");
  r.at += kHashSize;
  r.io(size);
  const std::string sum(r.at, kHashSize);
  if (size != static_cast<uint64_t>(st.st_size) - kHeaderSize)
    throw std::runtime_error("truncated or extended payload");
  std::string payload(size, '\0');  // read in place: the payload is most of the file
  if (std::fread(payload.data(), 1, size, f.get()) != size) throw std::runtime_error("truncated payload");
  if (sha256_text(payload) != sum) throw std::runtime_error("checksum mismatch");
  return payload;
}

// Written to a temporary and renamed into place; no fsync: an entry a crash cut short fails its checksum.
void write_entry(const std::string& path, const std::string& key, const std::string& payload) {
  const std::string text = entry_text(key, payload);
  write_atomically(path, [&](const std::string& tmp) {
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !ok) throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
  });
}

// The value of the entry at `path` with `key` (decoded), or compute() (stored there, encoded).
template <class T>
T cached(const std::string& path, const std::string& key, const std::function<T()>& compute,
         T (*decode)(const std::string&), std::string (*encode)(const T&), bool& hit, std::string& note) {
  std::optional<T> x;  // a CompiledMaterial has no default: it exists once decoded or computed
  try {
    if (const auto payload = read_entry(path, key)) x.emplace(decode(*payload));
  } catch (const std::exception& ex) {
    note = path + ": entry ignored (" + ex.what() + ")";
  }
  hit = x.has_value();
  if (hit) return std::move(*x);
  x.emplace(compute());
  try {
    write_entry(path, key, encode(*x));
  } catch (const std::exception& ex) {
    note += (note.empty() ? "" : "; ") + std::string("not stored: ") + ex.what();
  }
  return std::move(*x);
}

// The GNU build-id note of the main program (the first object dl_iterate_phdr reports).
int find_build_id(dl_phdr_info* info, size_t, void* out) {
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_NOTE) continue;
    const size_t align = ph.p_align == 8 ? 8 : 4;
    auto pad = [&](size_t n) { return (n + align - 1) / align * align; };
    const char* p = reinterpret_cast<const char*>(info->dlpi_addr + ph.p_vaddr);
    const char* end = p + ph.p_memsz;
    while (p + sizeof(ElfW(Nhdr)) <= end) {
      const auto* n = reinterpret_cast<const ElfW(Nhdr)*>(p);
      const char* name = p + sizeof(ElfW(Nhdr));
      const unsigned char* desc = reinterpret_cast<const unsigned char*>(name + pad(n->n_namesz));
      if (n->n_type == NT_GNU_BUILD_ID && n->n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0) {
        static const char* hex = "0123456789abcdef";
        auto& id = *static_cast<std::string*>(out);
        for (size_t k = 0; k < n->n_descsz; ++k) id += hex[desc[k] >> 4], id += hex[desc[k] & 15];
        return 1;
      }
      p = reinterpret_cast<const char*>(desc) + pad(n->n_descsz);
    }
  }
  return 1;  // only the main program counts
}

// A file as a key names it: its absolute path (the same from any working directory) and its bytes' SHA-256.
std::string file_id(const std::string& path) {
  return fs::absolute(path).lexically_normal().string() + " " + sha256_file(path);
}

// One output as the stamp records it: its bytes' SHA-256, and the file's size, times and inode when the stamp
// was made. Any write to a file changes its ctime, which no program can set back: a file with the same size,
// mtime, ctime and inode has not been written since, and needs no reading; any other is hashed.
struct FileStamp {
  std::string name, sha256;
  int64_t size = 0, mtime_ns = 0, ctime_ns = 0;
  uint64_t inode = 0;
};
template <class A, class T>
Is<T, FileStamp> fields(A& a, T& x) {
  a(x.name, x.sha256, x.size, x.mtime_ns, x.ctime_ns, x.inode);
}
using Listing = std::vector<FileStamp>;  // every regular file directly in the output folder, by name

// The file's size, times and inode; false for anything but a regular file.
bool stat_into(const std::string& path, FileStamp& f) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  f.size = st.st_size, f.inode = st.st_ino;
  f.mtime_ns = st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec;
  f.ctime_ns = st.st_ctim.tv_sec * 1000000000LL + st.st_ctim.tv_nsec;
  return true;
}

bool unwritten_since(const FileStamp& now, const FileStamp& then) {
  return now.size == then.size && now.mtime_ns == then.mtime_ns && now.ctime_ns == then.ctime_ns &&
         now.inode == then.inode;
}

// Whether `now` (already stat'ed) holds the bytes `then` recorded: unwritten since, or hashed to the same.
bool same_file(const std::string& path, const FileStamp& now, const FileStamp& then) {
  if (unwritten_since(now, then)) return true;
  return now.size == then.size && sha256_file(path) == then.sha256;
}

Listing listing_of(const std::string& dir) {
  Listing out;
  for (const auto& e : fs::directory_iterator(dir)) {
    FileStamp f{e.path().filename().string(), sha256_file(e.path().string())};
    if (stat_into(e.path().string(), f)) out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const FileStamp& a, const FileStamp& b) { return a.name < b.name; });
  return out;
}

std::string stamp_path(const std::string& cache_dir) { return (fs::path(cache_dir) / "outputs.stamp").string(); }
std::string stamp_key(const std::string& compile_key, const std::string& out_dir) {
  return sha256_text("outputs of " + compile_key + " in " + fs::absolute(out_dir).lexically_normal().string());
}

}  // namespace

const std::string& program_identity() {
  static const std::string id = [] {
    std::string build_id;
    dl_iterate_phdr(find_build_id, &build_id);
    return build_id.empty() ? "sha256 " + sha256_file("/proc/self/exe") : "build-id " + build_id;
  }();
  return id;
}

MaterialCache open_cache(const std::string& dir, const Recipe& r, const Colorimetry& c) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": cannot be the cache folder (not a folder)");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw std::runtime_error(dir + ": cannot be the cache folder: " + std::strerror(errno));
  remove_stale_staging(dir);  // the temporaries of entries a killed compile was writing
  MaterialCache cache{dir, "nkc material cache " + std::to_string(kCacheFormat) + "\n"};
  cache.shared_key += "program " + program_identity() + "\nbyte order " + std::to_string(__BYTE_ORDER__) + "\n";
  cache.shared_key += "recipe " + recipe_json(r, "/").dump() + "\n";
  for (const std::string& f : c.files) cache.shared_key += "colorimetry " + file_id(f) + "\n";
  return cache;
}

std::optional<MaterialCache> open_cache_if(const std::string& dir, const Recipe& r, const Colorimetry& c,
                                           std::string& why) {
  if (dir.empty()) return std::nullopt;
  try {
    return open_cache(dir, r, c);
  } catch (const std::exception& ex) {
    why = ex.what();
    return std::nullopt;
  }
}

std::string entry_path(const MaterialCache& c, const std::string& name) {
  return (fs::path(c.dir) / (name + ".material")).string();
}
std::string albedo_entry_path(const MaterialCache& c) { return (fs::path(c.dir) / "albedo.shared").string(); }

std::string material_key(const MaterialCache& c, const CatalogEntry& e, const std::vector<std::string>& files) {
  std::string key = c.shared_key + "entry " + bytes_of(e) + "\n";
  for (const std::string& f : files)
    if (!f.empty()) key += "file " + file_id(f) + "\n";
  return sha256_text(key);
}

CompiledMaterial cached_material(const MaterialCache& c, const CatalogEntry& e, const std::vector<std::string>& files,
                                 const std::function<CompiledMaterial()>& compile, CacheOutcome& out) {
  out = {};
  try {
    out.key = material_key(c, e, files);
  } catch (const std::exception&) {  // a dataset that cannot be read: the compile says so, in its own words
    return compile();
  }
  return cached(entry_path(c, e.name), out.key, compile, material_from_bytes, material_bytes, out.cached, out.note);
}

std::string compile_key(const MaterialCache& c, const std::vector<std::string>& material_keys) {
  std::string key = c.shared_key;
  for (const std::string& k : material_keys) key += "material " + k + "\n";
  return sha256_text(key);
}

bool outputs_current(const std::string& cache_dir, const std::string& compile_key, const std::string& out_dir,
                     int threads) {
  if (compile_key.empty()) return false;
  try {
    const std::string key = stamp_key(compile_key, out_dir);
    const auto payload = read_entry(stamp_path(cache_dir), key);
    if (!payload) return false;
    Listing files = from_bytes<Listing>(*payload);
    std::vector<char> same(files.size(), 0);  // not vector<bool>: workers write neighbouring items
    parallel_for(files.size(), threads, [&](size_t i) {
      const std::string path = (fs::path(out_dir) / files[i].name).string();
      FileStamp now;
      try {
        same[i] = stat_into(path, now) && same_file(path, now, files[i]);
      } catch (const std::exception&) {  // unreadable: not the same
      }
    });
    if (files.empty() || std::count(same.begin(), same.end(), 0) > 0) return false;
    // Touched as a write would (make and Ninja then see them newer than their inputs), and stamped again.
    for (FileStamp& f : files) {
      const std::string path = (fs::path(out_dir) / f.name).string();
      if (::utimensat(AT_FDCWD, path.c_str(), nullptr, 0) != 0 || !stat_into(path, f)) return false;
    }
    write_entry(stamp_path(cache_dir), key, bytes_of(files));
    return true;
  } catch (const std::exception&) {
    return false;  // a damaged stamp, an unreadable file, a stamp that cannot be rewritten: written again
  }
}

void stamp_outputs(const std::string& cache_dir, const std::string& compile_key, const std::string& out_dir) {
  if (compile_key.empty()) return;
  write_entry(stamp_path(cache_dir), stamp_key(compile_key, out_dir), bytes_of(listing_of(out_dir)));
}

AlbedoTables cached_albedo(const MaterialCache& c, const std::function<AlbedoTables()>& compute, std::string& note) {
  bool hit = false;
  return cached(albedo_entry_path(c), sha256_text(c.shared_key + "albedo\n"), compute, from_bytes<AlbedoTables>,
                bytes_of<AlbedoTables>, hit, note);
}

std::string material_bytes(const CompiledMaterial& m) {
  Writer w;
  w(static_cast<const MaterialLut&>(m), m.rough, m.film);
  return std::move(w.out);
}

CompiledMaterial material_from_bytes(const std::string& bytes) {
  Reader r{bytes.data(), bytes.data() + bytes.size()};
  MaterialLut lut;
  RoughTables rough;
  std::optional<FilmTables> film;
  r(lut, rough, film);
  if (r.at != r.end) throw std::runtime_error("the payload goes on after its last value");
  return CompiledMaterial(std::move(lut), std::move(rough), std::move(film));  // checks the parts fit together
}

// A new field in a cached type changes its size: add it to fields() above and bump kCacheFormat, then these.
// (MaterialLut::times is not cached: a material read from the cache cost no stage any time.)
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(NkRow) == 48 && sizeof(NkTable) == 208 && sizeof(CatalogEntry) == 184, "cached type changed");
static_assert(sizeof(Resampled) == 56 && sizeof(R0Validation) == 56 && sizeof(CheapModels) == 320,
              "cached type changed");
static_assert(sizeof(RoughTables) == 120 && sizeof(FilmTables) == 352 && sizeof(MaterialLut) == 960,
              "cached type changed");
static_assert(sizeof(AlbedoTables) == 56 && sizeof(CompiledMaterial) == 1440, "cached type changed");
#endif

}  // namespace nk
