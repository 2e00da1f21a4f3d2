// One table of names per enum: parsing, to_string, the CLI's allowed values, help-text defaults and error
// messages all read it, so no list of spellings is typed twice (pbrt-v4 and SmallVCM keep such tables too).
#pragma once
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace nk {

template <typename E>
class EnumNames {
 public:
  struct Entry {
    E value;
    const char* name;                     // the canonical spelling, written to outputs and shown first
    std::vector<const char*> aliases{};  // extra spellings parse() also takes (a CLI's short names)
  };

  // `what` names the setting in error messages ("integrator", "--param").
  EnumNames(std::string what, std::initializer_list<Entry> entries) : what_(std::move(what)), entries_(entries) {}

  const char* name(E v) const {
    for (const auto& e : entries_)
      if (e.value == v) return e.name;
    throw std::logic_error(what_ + ": a value with no name");
  }

  // Throws std::invalid_argument naming the setting, the value and every accepted spelling.
  E parse(const std::string& s) const {
    for (const auto& e : entries_) {
      if (s == e.name) return e.value;
      for (const char* a : e.aliases)
        if (s == a) return e.value;
    }
    throw std::invalid_argument("unknown " + what_ + " '" + s + "': expected " + expected());
  }

  // The canonical names, in table order (for CLI11's IsMember and for listings).
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.emplace_back(e.name);
    return out;
  }

  // Canonical names and aliases, for a CLI that accepts both.
  std::vector<std::string> all_spellings() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) {
      out.emplace_back(e.name);
      for (const char* a : e.aliases) out.emplace_back(a);
    }
    return out;
  }

  // "a, b or c" (aliases in parentheses after their name).
  std::string expected() const {
    std::string out;
    for (size_t i = 0; i < entries_.size(); ++i) {
      if (i) out += i + 1 == entries_.size() ? " or " : ", ";
      out += entries_[i].name;
      for (size_t j = 0; j < entries_[i].aliases.size(); ++j)
        out += (j ? ", " : " (") + std::string(entries_[i].aliases[j]) + (j + 1 == entries_[i].aliases.size() ? ")" : "");
    }
    return out;
  }

  const std::string& what() const { return what_; }

 private:
  std::string what_;
  std::vector<Entry> entries_;
};

}  // namespace nk
