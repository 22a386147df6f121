#pragma once
// Errors in a scenario file: one line, "FILE: KEY: problem (line N)".
#include <stdexcept>
#include <string>
#include <vector>

namespace cosim {

/// A scenario that cannot be used. what() is one line: "FILE: KEY: problem".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, const std::string& key, const std::string& problem);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

/// Throws ScenarioError with " (line N)" after the problem when `line` > 0.
[[noreturn]] void fail_scenario(const std::string& file, const std::string& key,
                                const std::string& problem, int line);

/// `text` in backticks, as messages quote keys and names.
std::string ticked(const std::string& text);

/// The words with `separator` between them ("a, b, c").
std::string join(const std::vector<std::string>& words, const std::string& separator = ", ");

/// "; did you mean `X`?" for the candidate closest to `word` (at most two edits away:
/// insertions, deletions, substitutions, adjacent transpositions), else "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace cosim
