// FreeSnell .nk tables (people.csail.mit.edu/jaffer/FreeSnell), in both layouts its distribution uses:
// column heads ("eV n k R(th=0) ; description") and the SOPRA layout ("unit start end count", then n k).
#pragma once
#include <string>

#include "nk_table.h"

namespace nk {

NkTable parse_freesnell(const std::string& path);
// The same from the file's text; `name` is used in messages.
NkTable parse_freesnell_text(const std::string& name, const std::string& text);

}  // namespace nk
