// The documentation cannot drift from the tools. Every option list in docs/ (a Markdown table between
// "<!-- options: TOOL [SUBCOMMAND] -->" and "<!-- end options -->", first column the option's names, then its
// values, its default and what it does) is compared with that command's --help, both ways: the option names,
// the choices of options whose help lists them ("TEXT:{a,b}"), and the defaults. Every command is required
// to have such a list. And every relative link and image in README.md, docs/ and lib/*/README.md resolves,
// #anchors included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace nk {
namespace {

namespace fs = std::filesystem;

const std::string kSource = NKC_SOURCE_DIR;

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) out.push_back(trim(part));
  return out;
}

// "[32,32] x 2", "[16,50,256] ...", "1" → "32,32", "16,50,256", "1": a default as the docs print it.
std::string normalise_default(std::string d) {
  d = std::regex_replace(d, std::regex(R"( x \d+$| \.\.\.$)"), "");
  std::string out;
  for (char c : d)
    if (c != '[' && c != ']' && c != ' ' && c != '`') out += c;
  return out;
}

// One option as a help text or a docs table gives it.
struct Option {
  std::vector<std::string> names;  // "-o", "--output"
  std::set<std::string> choices;   // empty: not a choice option (help) or none listed (docs)
  std::string default_value;       // normalised; empty: none
};

// The "Options:" section of a CLI11 help text. An option's first line is "  -x,--name SPEC  description";
// SPEC is "TEXT:{a,b}=a", "INT:INT in [2 - 4096]=[32,32] x 2", "TEXT=out", or a flag's "{false}".
std::vector<Option> help_options(const std::string& help) {
  std::vector<Option> out;
  std::istringstream in(help);
  std::string line;
  while (std::getline(in, line) && line != "Options:" && line != "OPTIONS:") {  // CLI11 2.3; 2.4 shouts
  }
  const std::regex first(R"(^  (-[^ ]+)(.*)$)"), choices(R"(^ [A-Z]+:\{([^}]*)\})"),
      dflt(R"(=([^ ].*?)( {2,}|$| [A-Za-z(]))");
  while (std::getline(in, line) && !line.empty()) {
    std::smatch m;
    if (!std::regex_match(line, m, first)) continue;  // a description's continuation
    Option o;
    std::string names = m[1].str(), rest = m[2].str();
    const size_t brace = names.find('{');  // "--no-noise-floor{false}": a flag's default, not a choice
    if (brace != std::string::npos) names = names.substr(0, brace);
    for (const auto& n : split(names, ','))
      if (n != "-h" && n != "--help") o.names.push_back(n);
    if (o.names.empty()) continue;
    std::smatch c;
    if (std::regex_search(rest, c, choices))
      for (const auto& v : split(c[1].str(), ',')) o.choices.insert(v);
    std::smatch d;
    if (brace == std::string::npos && std::regex_search(rest, d, dflt)) o.default_value = normalise_default(d[1].str());
    out.push_back(o);
  }
  return out;
}

// The code spans of a table cell: "`a`, `b`" → {"a", "b"}.
std::vector<std::string> code_spans(const std::string& cell) {
  std::vector<std::string> out;
  const std::regex span("`([^`]*)`");
  for (std::sregex_iterator i(cell.begin(), cell.end(), span), end; i != end; ++i) out.push_back((*i)[1].str());
  return out;
}

struct OptionList {
  std::string file;  // relative to the source tree
  int line = 0;      // of the marker
  std::vector<Option> options;
};

// Every "<!-- options: COMMAND -->" table under docs/, by command.
std::map<std::string, OptionList> docs_option_lists() {
  std::map<std::string, OptionList> out;
  const std::regex begin(R"(^<!-- options: (.+) -->$)"), name(R"((^|[\s`,(])(--?[A-Za-z][A-Za-z0-9+-]*))");
  for (const auto& e : fs::recursive_directory_iterator(kSource + "/docs")) {
    if (e.path().extension() != ".md") continue;
    const std::string rel = fs::relative(e.path(), kSource).string();
    std::istringstream in(test::read_file(e.path().string()));
    std::string line, command;
    int number = 0;
    OptionList* list = nullptr;
    while (std::getline(in, line)) {
      ++number;
      std::smatch m;
      if (std::regex_match(line, m, begin)) {
        command = m[1].str();
        EXPECT_EQ(out.count(command), 0u) << rel << ":" << number << ": a second options list for '" << command << "'";
        list = &out[command];
        *list = {rel, number, {}};
      } else if (line == "<!-- end options -->") {
        list = nullptr;
      } else if (list && line.rfind("| `-", 0) == 0) {  // a row (not the header or the |---| line)
        const auto cells = split(line.substr(1), '|');
        if (cells.size() < 4) {
          ADD_FAILURE() << rel << ":" << number << ": an options row needs 4 columns: " << line;
          continue;
        }
        Option o;
        for (std::sregex_iterator i(cells[0].begin(), cells[0].end(), name), end; i != end; ++i)
          o.names.push_back((*i)[2].str());
        for (const auto& v : code_spans(cells[1])) o.choices.insert(v);
        const auto d = code_spans(cells[2]);
        if (!d.empty()) o.default_value = normalise_default(d[0]);
        list->options.push_back(o);
      }
    }
    EXPECT_EQ(list, nullptr) << rel << ": options list for '" << command << "' has no <!-- end options -->";
  }
  return out;
}

std::string exe_of(const std::string& tool) {
  static const std::map<std::string, std::string> exes = {
      {"nkc", NKC_EXE}, {"nkrender", NKRENDER_EXE}, {"nkenv", NKENV_EXE}, {"nksampling", NKSAMPLING_EXE}};
  const auto it = exes.find(tool);
  return it == exes.end() ? "" : it->second;
}

// `TOOL [SUBCOMMAND] --help`, which must succeed.
std::string help_of(const std::string& command) {
  const auto words = split(command, ' ');
  const std::string exe = exe_of(words[0]);
  if (exe.empty()) {
    ADD_FAILURE() << "unknown tool in options list '" << command << "'";
    return "";
  }
  test::ScratchDir dir("docs_help");
  std::string out;
  const int rc = test::run_capturing(exe + command.substr(words[0].size()) + " --help", dir, out);
  EXPECT_EQ(rc, 0) << command << " --help failed:\n" << out;
  return out;
}

const Option* find(const std::vector<Option>& options, const std::string& name) {
  for (const auto& o : options)
    if (std::find(o.names.begin(), o.names.end(), name) != o.names.end()) return &o;
  return nullptr;
}

std::string joined(const std::set<std::string>& s) {
  std::string out;
  for (const auto& v : s) out += (out.empty() ? "" : ", ") + v;
  return out;
}

// The docs' list against the help, both ways; each mismatch names the file, the option and what differs.
void expect_same(const std::string& command, const OptionList& doc, const std::vector<Option>& help) {
  const std::string where = doc.file + ":" + std::to_string(doc.line) + " (options list '" + command + "')";
  for (const auto& h : help)
    for (const auto& name : h.names)
      if (!find(doc.options, name))
        ADD_FAILURE() << where << ": missing " << name << ", which `" << command << " --help` lists";
  for (const auto& d : doc.options)
    for (const auto& name : d.names) {
      const Option* h = find(help, name);
      if (!h) {
        ADD_FAILURE() << where << ": lists " << name << ", which `" << command << " --help` does not have";
        continue;
      }
      if (!h->choices.empty() && d.choices != h->choices)
        ADD_FAILURE() << where << ": " << name << " values are {" << joined(d.choices) << "}, `" << command
                      << " --help` says {" << joined(h->choices) << "}";
      const bool same_default = d.default_value == h->default_value ||
                                (!d.default_value.empty() && h->default_value.size() > d.default_value.size() &&
                                 h->default_value.compare(h->default_value.size() - d.default_value.size() - 1,
                                                          std::string::npos, "/" + d.default_value) == 0);
      if (!same_default && name.rfind("--", 0) == 0)
        ADD_FAILURE() << where << ": " << name << " default is '" << d.default_value << "', `" << command
                      << " --help` says '" << h->default_value << "'";
    }
}

// The subcommands a help text lists ("Subcommands:" section).
std::vector<std::string> subcommands(const std::string& help) {
  std::vector<std::string> out;
  std::istringstream in(help);
  std::string line;
  while (std::getline(in, line) && line != "Subcommands:" && line != "SUBCOMMANDS:") {
  }
  while (std::getline(in, line) && !line.empty())
    if (line.rfind("  ", 0) == 0 && line[2] != ' ') out.push_back(split(trim(line), ' ')[0]);
  return out;
}

TEST(Docs, HelpParserReadsCli11Options) {
  const auto o = help_options(
      "Options:\n"
      "  -h,--help                   Print this help message and exit\n"
      "  -o,--output TEXT=out/render output path\n"
      "  --param TEXT:{cos,theta}=cos\n"
      "                              LUT spacing\n"
      "  --rough-size INT:INT in [2 - 4096]=[32,32] x 2\n"
      "  --cie TEXT=cie/catalog.json colorimetry catalog\n"
      "  --no-noise-floor{false}     skip\n"
      "  --crop INT x 4              x,y,w,h\n"
      "\n"
      "  --after-the-section TEXT\n");
  ASSERT_EQ(o.size(), 6u);
  EXPECT_EQ(o[0].names, (std::vector<std::string>{"-o", "--output"}));
  EXPECT_EQ(o[0].default_value, "out/render");
  EXPECT_EQ(o[1].choices, (std::set<std::string>{"cos", "theta"}));
  EXPECT_EQ(o[1].default_value, "cos");
  EXPECT_EQ(o[2].default_value, "32,32");
  EXPECT_EQ(o[3].default_value, "cie/catalog.json");
  EXPECT_EQ(o[4].names, (std::vector<std::string>{"--no-noise-floor"}));
  EXPECT_EQ(o[4].default_value, "");
  EXPECT_EQ(o[5].default_value, "");
}

// Each command's options list, checked against its --help.
TEST(Docs, OptionListsAreTheHelp) {
  const auto lists = docs_option_lists();
  ASSERT_FALSE(lists.empty()) << "no <!-- options: ... --> lists under docs/";
  for (const auto& [command, doc] : lists) {
    const auto help = help_options(help_of(command));
    EXPECT_FALSE(help.empty()) << command << " --help lists no options";
    expect_same(command, doc, help);
  }
}

// Every command has a list: those named here, and every subcommand a tool's --help shows.
TEST(Docs, EveryCommandHasAnOptionsList) {
  const auto lists = docs_option_lists();
  std::set<std::string> required = {"nkc compile",           "nkc info",     "nkc report", "nkc film-report",
                                    "nkc compensation",      "nkc rgb-cost", "nkrender",   "nkrender compare",
                                    "nkrender fresnel-maps", "nkenv studio", "nkenv sky",  "nksampling"};
  for (const std::string tool : {"nkc", "nkrender", "nkenv"})
    for (const auto& sub : subcommands(help_of(tool))) required.insert(tool + " " + sub);
  for (const auto& command : required)
    EXPECT_EQ(lists.count(command), 1u) << "no docs page has an options list for '" << command
                                        << "': add <!-- options: " << command << " --> ... <!-- end options -->";
}

// The keywords of nkc_add_luts as docs/using-the-luts.md spells its signature, "nkc_add_luts(<target> CATALOG
// <file> [OUTPUT_DIR <dir>] ...)", are those cmake/nkc_add_luts.cmake parses (cmake_parse_arguments).
std::set<std::string> upper_words(const std::string& text) {
  std::set<std::string> out;
  const std::regex word(R"(\b[A-Z][A-Z0-9]*(_[A-Z0-9]+)*\b)");
  for (std::sregex_iterator i(text.begin(), text.end(), word), end; i != end; ++i) out.insert((*i)[0].str());
  return out;
}

TEST(Docs, NkcAddLutsSignatureIsTheFunctions) {
  const std::string doc = test::read_file(kSource + "/docs/using-the-luts.md");
  const size_t begin = doc.find("`nkc_add_luts(<target>"), end = doc.find(")`", begin);
  ASSERT_NE(begin, std::string::npos) << "docs/using-the-luts.md: no `nkc_add_luts(<target> ...)` signature";
  std::set<std::string> documented = upper_words(doc.substr(begin, end - begin));
  for (const char* value : {"D65", "E", "A"}) documented.erase(value);  // ILLUMINANT's values
  const std::string cmake = test::read_file(kSource + "/cmake/nkc_add_luts.cmake");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"re(cmake_parse_arguments\(PARSE_ARGV 1 NKC "" "([A-Z_;]+)")re")))
      << "cmake/nkc_add_luts.cmake: its cmake_parse_arguments line changed shape";
  std::set<std::string> parsed;
  for (const auto& k : split(m[1].str(), ';')) parsed.insert(k);
  for (const auto& k : parsed)
    EXPECT_TRUE(documented.count(k)) << "docs/using-the-luts.md: nkc_add_luts signature is missing " << k
                                     << ", which cmake/nkc_add_luts.cmake accepts";
  for (const auto& k : documented)
    EXPECT_TRUE(parsed.count(k)) << "docs/using-the-luts.md: nkc_add_luts signature lists " << k
                                 << ", which cmake/nkc_add_luts.cmake does not accept";
}

// The README's example scene (its first ```json block) loads and renders.
TEST(Docs, ReadmeSceneRenders) {
  const std::string readme = test::read_file(kSource + "/README.md");
  const size_t begin = readme.find("```json\n"), end = readme.find("```", begin + 8);
  ASSERT_NE(begin, std::string::npos) << "README.md has no ```json scene";
  test::ScratchDir dir("docs_scene");
  const std::string scene = test::write_file(dir, "scene.json", readme.substr(begin + 8, end - begin - 8));
  std::string out;
  EXPECT_EQ(test::run_capturing(
                std::string(NKRENDER_EXE) + " " + scene + " --width 16 --height 12 --spp 2 -q -o " + (dir / "render"),
                dir, out),
            0)
      << "README.md's scene does not render:\n"
      << out;
  EXPECT_TRUE(fs::exists(dir / "render.exr")) << out;
}

// GitHub's heading anchors: lower case, punctuation dropped, spaces to '-', repeats suffixed "-1", "-2".
std::set<std::string> anchors(const std::string& path) {
  std::set<std::string> out;
  std::map<std::string, int> seen;
  std::istringstream in(test::read_file(path));
  std::string line;
  bool code = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) code = !code;
    if (code || line.empty() || line[0] != '#') continue;
    const size_t text = line.find_first_not_of('#');
    if (text == std::string::npos || line[text] != ' ') continue;
    std::string slug;
    for (unsigned char c : line.substr(text + 1)) {
      if (std::isalnum(c) || c == '-' || c == '_' || c >= 0x80) slug += static_cast<char>(std::tolower(c));
      if (c == ' ') slug += '-';
    }
    const int n = seen[slug]++;
    out.insert(n == 0 ? slug : slug + "-" + std::to_string(n));
  }
  return out;
}

std::vector<std::string> checked_pages() {
  std::vector<std::string> out = {kSource + "/README.md"};
  for (const auto& e : fs::recursive_directory_iterator(kSource + "/docs"))
    if (e.path().extension() == ".md") out.push_back(e.path().string());
  for (const auto& e : fs::directory_iterator(kSource + "/lib"))
    if (fs::exists(e.path() / "README.md")) out.push_back((e.path() / "README.md").string());
  return out;
}

// Every "[text](target)" and "![alt](image)" outside code blocks whose target is not a URL: the file exists,
// and a "#anchor" is a heading of the target page.
TEST(Docs, RelativeLinksResolve) {
  const std::regex link(R"(\]\(([^)\s]+)\))");
  int checked = 0;
  for (const auto& page : checked_pages()) {
    std::istringstream in(test::read_file(page));
    std::string line;
    bool code = false;
    for (int number = 1; std::getline(in, line); ++number) {
      if (line.rfind("```", 0) == 0) code = !code;
      if (code) continue;
      for (std::sregex_iterator i(line.begin(), line.end(), link), end; i != end; ++i) {
        const std::string target = (*i)[1].str();
        if (std::regex_search(target, std::regex("^[a-z]+:"))) continue;  // https:, mailto:
        const size_t hash = target.find('#');
        const std::string file = target.substr(0, hash);
        const fs::path resolved = file.empty() ? fs::path(page) : fs::path(page).parent_path() / file;
        const std::string where = fs::relative(page, kSource).string() + ":" + std::to_string(number);
        ++checked;
        if (!fs::exists(resolved)) {
          ADD_FAILURE() << where << ": link target " << target << " does not exist";
          continue;
        }
        if (hash != std::string::npos && resolved.extension() == ".md" &&
            !anchors(resolved.string()).count(target.substr(hash + 1)))
          ADD_FAILURE() << where << ": " << target << ": no such heading in "
                        << fs::relative(resolved, kSource).string();
      }
    }
  }
  EXPECT_GT(checked, 50) << "the link check found almost no links: is the pattern wrong?";
}

}  // namespace
}  // namespace nk
