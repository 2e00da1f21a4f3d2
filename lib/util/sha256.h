// SHA-256 of a file's bytes (OpenSSL), hex-encoded: pins each LUT to the exact dataset it came from.
#pragma once
#include <string>

namespace nk {

std::string sha256_file(const std::string& path);
std::string sha256_text(const std::string& text);

}  // namespace nk
