#include "io/scene_diff.hpp"

#include "io/scene.hpp"

#include <toml.hpp>

#include <algorithm>
#include <charconv>
#include <sstream>
#include <stdexcept>

namespace pfsph::io {

namespace {

using Value = toml::value;

/// The value's TOML text on one line (arrays inline).
std::string text_of(const Value& v) {
  if (v.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.as_array().size(); ++i) s += (i ? ", " : "") + text_of(v.as_array()[i]);
    return s + "]";
  }
  if (v.is_floating()) {  // the shortest text that reads back as the same double
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, v.as_floating());
    return std::string(b, r.ptr);
  }
  std::ostringstream o;
  o << toml::format(v, 0);
  std::string s = o.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

bool is_table_array(const Value& v) {
  return v.is_array() && !v.as_array().empty() &&
         std::all_of(v.as_array().begin(), v.as_array().end(), [](const Value& e) { return e.is_table(); });
}

/// Dotted key -> value text; [[particles]] and [[schedule]] entries are numbered from 0.
void flatten(const Value& v, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  if (v.is_table()) {
    for (const auto& [k, x] : v.as_table()) flatten(x, prefix.empty() ? k : prefix + "." + k, out);
    return;
  }
  if (is_table_array(v)) {
    for (std::size_t i = 0; i < v.as_array().size(); ++i)
      flatten(v.as_array()[i], prefix + "." + std::to_string(i), out);
    return;
  }
  out.emplace_back(prefix, text_of(v));
}

std::vector<std::pair<std::string, std::string>> flat(const std::string& text, const std::string& name) {
  Value root;
  if (const auto bad = toml_text_problem(text); !bad.empty())
    throw std::invalid_argument(name + " is not a readable resolved scene: " + bad);
  try {
    std::istringstream in(text);
    root = toml::parse(in, name);
  } catch (const std::exception& e) {
    throw std::invalid_argument(name + " is not a readable resolved scene: " + e.what());
  }
  std::vector<std::pair<std::string, std::string>> out;
  flatten(root, "", out);
  std::sort(out.begin(), out.end());  // key order: the merge below walks both lists once
  return out;
}

}  // namespace

std::string SceneChange::text() const { return key + ": " + before + " -> " + after; }

bool free_to_change(const std::string& key) {
  return key.rfind("output.", 0) == 0 || key == "run.steps" || key == "run.end_time" || key == "scene.name" ||
         key == "scene.description";
}

std::vector<SceneChange> scene_changes(const std::string& before, const std::string& after,
                                       const std::string& before_name, const std::string& after_name, bool all) {
  const auto a = flat(before, before_name), b = flat(after, after_name);
  std::vector<SceneChange> out;
  const std::string absent = "(absent)";
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    SceneChange c;
    if (j == b.size() || (i < a.size() && a[i].first < b[j].first)) {
      c = {a[i].first, a[i].second, absent};
      ++i;
    } else if (i == a.size() || b[j].first < a[i].first) {
      c = {b[j].first, absent, b[j].second};
      ++j;
    } else {
      c = {a[i].first, a[i].second, b[j].second};
      ++i, ++j;
      if (c.before == c.after) continue;
    }
    if (all || !free_to_change(c.key)) out.push_back(std::move(c));
  }
  return out;
}

std::vector<std::string> resolved_keys(const std::string& text, const std::string& name) {
  std::vector<std::string> out;
  for (auto& kv : flat(text, name)) out.push_back(std::move(kv.first));
  return out;
}

std::string resolved_part(const std::string& text) {
  const std::string mark = "# resolved scene";
  const auto p = text.find(mark);
  if (p == std::string::npos || (p > 0 && text[p - 1] != '\n')) return {};
  return text.substr(p);
}

}  // namespace pfsph::io
