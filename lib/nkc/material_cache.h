// The incremental-compile cache: one file per material holding its CompiledMaterial exactly (every double as
// its 8 bytes), under a key of everything that determines it, so that an unchanged material is read, not
// computed, and a compile from the cache writes the same bytes as a clean one.
//
// A material's key is the SHA-256 of: the cache's format (kCacheFormat), the running program's identity (its
// GNU build-id: a hash of the linked executable, so any change to nkc's code, its version included, is a new
// key), the recipe as followed (recipe_json, which the manifest records), the colorimetry tables' SHA-256, the
// material's catalog entry (every field) and the path and SHA-256 of each dataset it reads.
//
// An entry file: "NKCCACHE", the format (4 bytes), the key (64 hex digits), the payload's size (8 bytes) and its
// SHA-256 (64 hex digits), then the payload. One that is truncated, corrupted, of another key (another
// material's file, an old recipe) or of another format is ignored and recomputed, never trusted. Entries are
// written atomically (a temporary, then rename), so concurrent compiles sharing a folder see whole entries.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compile_catalog.h"

namespace nk {

constexpr int kCacheFormat = 1;  // bump when the entry layout or a cached type's fields change

// The running program's GNU build-id (hex), or, for an executable linked without one, its file's SHA-256.
const std::string& program_identity();

// One compile's cache: its folder and the part of every key the materials share.
struct MaterialCache {
  std::string dir;
  std::string shared_key;  // format, program, recipe, colorimetry tables
};

// The cache in `dir` (created if missing) for a compile following `r` with colorimetry `c`. Throws
// std::runtime_error naming the folder when it cannot be created or written (a file in its place, no
// permission): the compile then runs without it.
MaterialCache open_cache(const std::string& dir, const Recipe& r, const Colorimetry& c);
// The same, or nullopt for an empty `dir` or (with `why` set) one that cannot be used.
std::optional<MaterialCache> open_cache_if(const std::string& dir, const Recipe& r, const Colorimetry& c,
                                           std::string& why);

// Where the entry of material `name` lives, and the albedo tables' (the one entry every material shares).
std::string entry_path(const MaterialCache&, const std::string& name);
std::string albedo_entry_path(const MaterialCache&);

// The key of one material: the shared key, its entry, and each file it reads (path and SHA-256).
std::string material_key(const MaterialCache&, const CatalogEntry& e, const std::vector<std::string>& files);

// What the cache did for one material: read it (cached) or not, its key, and why an existing entry was
// ignored or a new one not stored (note).
struct CacheOutcome {
  bool cached = false;
  std::string key, note;
};

// The material from the cache when its entry is whole and has its key; otherwise `compile()`, stored for the
// next compile.
CompiledMaterial cached_material(const MaterialCache&, const CatalogEntry& e, const std::vector<std::string>& files,
                                 const std::function<CompiledMaterial()>& compile, CacheOutcome& outcome);

// The same for the albedo tables of the recipe's rough grid.
AlbedoTables cached_albedo(const MaterialCache&, const std::function<AlbedoTables()>& compute, std::string& note);

// The key of a whole compile: the shared key and every material's, in catalog order (two compiles with the same
// one have the same CompileResult).
std::string compile_key(const MaterialCache&, const std::vector<std::string>& material_keys);

// The outputs stamp: what a compile wrote into `out_dir` (every file directly in it, by SHA-256), recorded in the
// cache under its compile key. A compile that read every material from the cache need not write its outputs
// again when out_dir still holds, byte for byte, what the stamp of its compile key lists: outputs_current
// checks that, and then touches the files (modified now, as a write would, so that make and Ninja see them
// newer than their inputs). Both are false / do nothing for an empty key.
bool outputs_current(const std::string& cache_dir, const std::string& compile_key, const std::string& out_dir,
                     int threads = 0);  // files hashed on `threads` workers (0: all cores)
void stamp_outputs(const std::string& cache_dir, const std::string& compile_key, const std::string& out_dir);

// The payload format, exposed for the tests: a material as bytes and back (throws std::runtime_error for bytes
// that are not a whole material).
std::string material_bytes(const CompiledMaterial&);
CompiledMaterial material_from_bytes(const std::string& bytes);

}  // namespace nk
