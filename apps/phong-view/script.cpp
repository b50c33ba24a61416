// Scripted sessions (script.h): reading and checking the steps; the viewer runs them.
#include "script.h"

#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

#include "phong/error.h"

namespace phong::view {
namespace {

struct Arity {
  int min, max;  // number of words after the command
};

const std::map<std::string, Arity>& commands() {
  static const std::map<std::string, Arity> table = {
      {"set", {2, 1 << 20}}, {"view", {1, 1}},     {"wipe", {2, 3}},  {"click", {2, 2}},
      {"explain", {1, 1}},   {"orbit", {2, 2}},    {"pan", {2, 2}},   {"zoom", {1, 1}},
      {"key", {1, 1}},       {"light", {1, 2}},    {"gizmos", {1, 1}}, {"progressive", {1, 1}},
      {"open", {1, 1}},      {"save", {1, 1}},     {"screenshot", {1, 1}}, {"bench", {1, 1}},
      {"wait", {1, 1}},      {"quit", {0, 0}},     {"drag", {5, 5}},
  };
  return table;
}

std::string arityText(Arity a) {
  const std::string words = a.max == 1 && a.min <= 1 ? " argument" : " arguments";
  if (a.min == a.max) return std::to_string(a.min) + words;
  if (a.max > 100) return std::to_string(a.min) + " or more" + words;
  return std::to_string(a.min) + " to " + std::to_string(a.max) + words;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

bool isNumber(const std::string& word) {
  double value = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  return error == std::errc() && end == word.data() + word.size();
}

}  // namespace

std::vector<ScriptStep> loadScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::FileNotFound, path, "", "cannot open the script");
  std::vector<ScriptStep> steps;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    text = trim(text);
    if (text.empty() || text[0] == '#') continue;
    ScriptStep step;
    step.line = line;
    std::istringstream words(text);
    words >> step.command;
    for (std::string w; words >> w;) step.args.push_back(w);
    step.rest = trim(text.substr(step.command.size()));
    const std::string where = std::to_string(line);
    const auto it = commands().find(step.command);
    if (it == commands().end()) throw Error(ErrorCode::Usage, path, where, "unknown step '" + step.command + "'");
    const int n = static_cast<int>(step.args.size());
    if (n < it->second.min || n > it->second.max)
      throw Error(ErrorCode::Usage, path, where,
                  "'" + step.command + "' takes " + arityText(it->second) + ", got " + std::to_string(n));
    steps.push_back(std::move(step));
  }
  return steps;
}

std::string scriptValue(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  if (words.size() < 2) return trim(text);
  for (const std::string& w : words)
    if (!isNumber(w)) return trim(text);
  std::string array = "[";
  for (std::size_t i = 0; i < words.size(); ++i) array += (i ? ", " : "") + words[i];
  return array + "]";
}

}  // namespace phong::view
