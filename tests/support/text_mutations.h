#pragma once
// Malformed variants of a well-formed text file, for the readers' fuzz tests: each line
// deleted, replaced by a stray word, each token replaced by a wrong-typed, non-finite, huge or
// negative value, and the file cut inside each line.

#include <sstream>
#include <string>
#include <vector>

namespace tumbler::test {

struct Mutation {
  std::string what;  ///< e.g. "line 7 deleted"
  std::string text;
  std::size_t line = 0, token = 0;  ///< 1-based, of a token replaced (0: another change)
  bool numeric = false;             ///< the token was replaced by a finite number
};

inline std::vector<Mutation> text_mutations(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    lines.push_back(l);
  auto join = [&](std::size_t skip, const std::string* replace) {
    std::string out;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (i == skip && !replace)
        continue;
      out += (i == skip ? *replace : lines[i]) + "\n";
    }
    return out;
  };
  std::vector<Mutation> m;
  const std::string stray = "banana";
  const char* const tokens[] = {"banana", "nan", "inf", "-1", "1e300", "-99999999999"};
  std::size_t offset = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string at = "line " + std::to_string(i + 1);
    m.push_back({at + " deleted", join(i, nullptr)});
    m.push_back({at + " replaced by a stray word", join(i, &stray)});
    m.push_back({"cut in the middle of " + at, text.substr(0, offset + lines[i].size() / 2)});
    // Each token of the line in turn.
    std::istringstream words(lines[i]);
    std::vector<std::string> w;
    for (std::string x; words >> x;)
      w.push_back(x);
    for (std::size_t k = 0; k < w.size(); ++k)
      for (const char* t : tokens) {
        std::string line;
        for (std::size_t j = 0; j < w.size(); ++j)
          line += (j ? " " : "") + (j == k ? std::string(t) : w[j]);
        const std::string tk(t);
        m.push_back({at + " token " + std::to_string(k + 1) + " -> " + t, join(i, &line), i + 1,
                     k + 1, tk != "banana" && tk != "nan" && tk != "inf"});
      }
    offset += lines[i].size() + 1;
  }
  return m;
}

}  // namespace tumbler::test
