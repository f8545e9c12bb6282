#include "experiments/presets.h"

#include <set>

#include <toml++/toml.h>

#include "gaitspace/base/xml_escape.h"
#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/motion/bvh_reader.h"

namespace gaitspace::experiments {

namespace {

std::string Where(std::string_view source, const toml::source_region& r) {
  return std::string(source) + ":" + std::to_string(r.begin.line);
}

}  // namespace

Expected<std::vector<WeightPreset>> ParsePresets(std::string_view text, std::string_view source,
                                                 std::span<const std::string> names) {
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    return Error{Where(source, e.source()) + ": " + std::string(e.description())};
  }
  std::vector<WeightPreset> out;
  std::set<std::string> seen;
  auto add = [&](const std::string& name, const toml::node* weights, const toml::source_region& where) -> Status {
    if (!weights || !weights->is_string()) return Error{Where(source, where) + ": preset '" + name + "': weights must be a string like \"tired=1.5\""};
    if (name.empty()) return Error{Where(source, where) + ": a preset needs a name"};
    if (!seen.insert(name).second) return Error{Where(source, where) + ": preset '" + name + "' is given twice"};
    Expected<std::vector<gait::GaitWeight>> w = gait::ParseWeights(weights->as_string()->get());
    if (!w) return Error{Where(source, weights->source()) + ": preset '" + name + "': " + w.error()};
    WeightPreset p{name, std::vector<double>(names.size(), 0.0)};
    for (const gait::GaitWeight& gw : *w) {
      size_t i = 0;
      while (i < names.size() && names[i] != gw.name) ++i;
      if (i == names.size()) {
        std::string all;
        for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
        return Error{Where(source, weights->source()) + ": preset '" + name + "': unknown gait '" + gw.name +
                     "' (the set has: " + all + ")"};
      }
      p.weights[i] = gw.weight;
    }
    out.push_back(std::move(p));
    return Status::Ok();
  };
  for (const auto& [key, node] : doc) {
    const std::string k(key.str());
    if (k == "presets") {
      const toml::table* t = node.as_table();
      if (!t) return Error{Where(source, node.source()) + ": presets: expected a table of name = \"weights\""};
      for (const auto& [name, w] : *t) {
        if (Status st = add(std::string(name.str()), &w, name.source()); !st) return Error{st.error()};
      }
    } else if (k != "preset") {
      return Error{Where(source, key.source()) + ": unknown key '" + k + "' (expected [presets] or [[preset]])"};
    }
  }
  if (const toml::node* list = doc.get("preset")) {
    const toml::array* a = list->as_array();
    if (!a) return Error{Where(source, list->source()) + ": preset: expected [[preset]] tables"};
    for (const toml::node& e : *a) {
      const toml::table* t = e.as_table();
      if (!t) return Error{Where(source, e.source()) + ": preset: expected a table with name and weights"};
      for (const auto& [key, v] : *t) {
        if (key.str() != "name" && key.str() != "weights") {
          return Error{Where(source, key.source()) + ": preset." + std::string(key.str()) + ": expected name or weights"};
        }
      }
      const toml::node* name = t->get("name");
      if (!name || !name->is_string()) return Error{Where(source, e.source()) + ": preset: name must be a string"};
      if (Status st = add(name->as_string()->get(), t->get("weights"), e.source()); !st) return Error{st.error()};
    }
  }
  if (out.empty()) return Error{std::string(source) + ":1: no presets (expected [presets] or [[preset]])"};
  return out;
}

Expected<std::vector<WeightPreset>> ReadPresets(const std::string& path, std::span<const std::string> names) {
  Expected<std::string> text = base::ReadTextFile(path, 1 << 20);
  if (!text) return std::move(text).take_error();
  return ParsePresets(*text, path, names);
}

std::string JunitXml(const std::string& suite, const std::vector<WeightPreset>& presets,
                     const std::vector<PointResult>& results) {
  int failures = 0, errors = 0;
  for (const PointResult& r : results) {
    if (r.verdict == PointVerdict::kError) {
      ++errors;
    } else if (!r.plausible()) {
      ++failures;
    }
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"" + base::XmlEscape(suite) +
                  "\" tests=\"" + std::to_string(results.size()) + "\" failures=\"" + std::to_string(failures) +
                  "\" errors=\"" + std::to_string(errors) + "\">\n";
  for (size_t i = 0; i < results.size() && i < presets.size(); ++i) {
    const PointResult& r = results[i];
    x += "    <testcase classname=\"" + base::XmlEscape(suite) + "\" name=\"" + base::XmlEscape(presets[i].name) + "\">\n";
    const std::string verdict(PointVerdictName(r.verdict));
    x += "      <system-out>" + base::XmlEscape(r.key + ": " + verdict) + "</system-out>\n";
    if (!r.plausible()) {
      std::string reasons;
      for (const std::string& why : r.reasons) reasons += why + "\n";
      const char* tag = r.verdict == PointVerdict::kError ? "error" : "failure";
      x += std::string("      <") + tag + " message=\"" + base::XmlEscape(verdict) + "\">" + base::XmlEscape(reasons) + "</" + tag + ">\n";
    }
    x += "    </testcase>\n";
  }
  return x + "  </testsuite>\n</testsuites>\n";
}

}  // namespace gaitspace::experiments
