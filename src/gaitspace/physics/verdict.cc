#include "gaitspace/physics/verdict.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <toml++/toml.h>

#include "gaitspace/motion/bvh_reader.h"

namespace gaitspace::physics {

const Threshold* ThresholdTable::Find(std::string_view metric) const {
  for (const Threshold& t : rows) {
    if (t.metric == metric) return &t;
  }
  return nullptr;
}

Threshold* ThresholdTable::Find(std::string_view metric) {
  return const_cast<Threshold*>(static_cast<const ThresholdTable*>(this)->Find(metric));
}

ThresholdTable DefaultThresholds() {
  ThresholdTable t;
  // Calibrated on the 28 + 14 shared Bandai clips, the CMU take, the walker re-rigged and six
  // edits of each (docs/calibration.md, from scripts/calibrate.py): each bound sits between the
  // worst real clip and the edits it must catch. Worst real / edits: penetration 0.034 / lowered
  // 10 cm >= 0.073; float 0.002 / raised 15 cm >= 0.073; airborne 0 / raised >= 0.93; residual
  // mean 0.046 / 2x faster >= 0.12 (dataset-2), raised and travel 1.6x >= 0.23; p95 0.15 /
  // raised and travel >= 0.75; loaded slide 0.07 (Bandai; CMU 0.16, the walker re-rigged 0.20,
  // fitted inputs <= 0.22) / travel 1.6x >= 0.30. The torque metrics are reported, not judged:
  // real walks reach 6.2 N m/kg peak and 2x faster starts at 2.5, so they do not separate. Skate
  // (kinematic: any sole travel near the floor) is reported, not judged: a swing foot skimming
  // the floor or a dragged foot counts in it without carrying the body (sad's fitted model 0.47,
  // real limps of another rig 0.51-0.53), and the loaded slide judges what slides under load.
  // The forward tier's rows bound the calibrated tracker (controllers/forward_check.h; other
  // controllers are reported) and count only where it ran: the root assist it needs, mean 0.19
  // at worst on real walks, fitted inputs and pair blends (real clips 0.18), 0.31 on the walker's
  // fitted run (flight pays assist for any non-ballistic reference; raw run 0.27) / in phase,
  // frozen legs and raised 0.28-1.2 (raised 1.0), most 2x-faster, lowered and travel edits
  // 0.4-1.6; p95 0.75 (walks), 0.59 (run) / 1.1 and more; and it never fell on a real walk with
  // assist on.
  t.rows = {
      {"penetration_m", std::nullopt, 0.05},
      {"float_m", std::nullopt, 0.05},
      {"airborne_frac", std::nullopt, 0.1},
      {"id_residual_mean_bw", std::nullopt, 0.1},
      {"id_residual_p95_bw", std::nullopt, 0.3},
      {"id_loaded_slide_m_per_m", std::nullopt, 0.3},
      {"fell", std::nullopt, 0.0},
      {"assist_force_mean_bw", std::nullopt, 0.4},
      {"assist_force_p95_bw", std::nullopt, 1.0},
  };
  return t;
}

namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string Where(std::string_view source, const toml::source_region& r) {
  return std::string(source) + ":" + std::to_string(r.begin.line);
}

}  // namespace

Expected<ThresholdTable> ParseThresholds(std::string_view text, std::string_view source_name, ThresholdTable base) {
  toml::table doc;
  try {
    doc = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    return Error{Where(source_name, e.source()) + ": " + std::string(e.description())};
  }
  for (const auto& [key, node] : doc) {
    const std::string metric(key.str());
    if (!FindMetric(metric)) return Error{Where(source_name, key.source()) + ": unknown metric '" + metric + "'"};
    const toml::table* bounds = node.as_table();
    if (!bounds) return Error{Where(source_name, node.source()) + ": " + metric + ": expected a table with min and/or max"};
    Threshold* row = base.Find(metric);
    if (!row) {
      base.rows.push_back({metric, std::nullopt, std::nullopt});
      row = &base.rows.back();
    }
    for (const auto& [bkey, bnode] : *bounds) {
      const std::string b(bkey.str());
      if (b != "min" && b != "max") {
        return Error{Where(source_name, bkey.source()) + ": " + metric + "." + b + ": expected min or max"};
      }
      std::optional<double>& slot = b == "min" ? row->min : row->max;
      if (const auto* s = bnode.as_string(); s && s->get() == "off") {
        slot.reset();
      } else if (std::optional<double> v = bnode.value<double>(); v && std::isfinite(*v) && !bnode.is_boolean()) {
        slot = *v;
      } else {
        return Error{Where(source_name, bnode.source()) + ": " + metric + "." + b + ": expected a number or \"off\""};
      }
    }
  }
  return base;
}

Expected<ThresholdTable> ReadThresholds(const std::string& path, ThresholdTable base) {
  Expected<std::string> text = base::ReadTextFile(path, 1 << 20);
  if (!text) return std::move(text).take_error();
  return ParseThresholds(*text, path, std::move(base));
}

std::string FormatThresholds(const ThresholdTable& table) {
  // The shortest text that reads back to the same double (4 digits lost a user's 0.123456),
  // always a TOML float: a whole number written as an integer is read back only up to 2^53
  // (found by fuzzing: -1.1111111111111008e17 was written -111111111111110080 and rejected).
  auto exact = [](double v) {
    char buf[64];
    const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
    std::string text(buf, r.ptr);
    if (text.find_first_of(".en") == std::string::npos) text += ".0";
    return text;
  };
  std::ostringstream out;
  for (const Threshold& t : table.rows) {
    if (!t.min && !t.max) continue;
    out << "[" << t.metric << "]\n";
    if (t.min) out << "min = " << exact(*t.min) << "\n";
    if (t.max) out << "max = " << exact(*t.max) << "\n";
  }
  return out.str();
}

std::string_view VerdictName(VerdictKind kind) {
  switch (kind) {
    case VerdictKind::kPlausible: return "plausible";
    case VerdictKind::kImplausible: return "implausible";
    case VerdictKind::kUnstable: return "unstable";
  }
  return "?";
}

Verdict Judge(const MetricSet& metrics, const ThresholdTable& thresholds, const std::vector<std::string>& instabilities) {
  Verdict v;
  for (const std::string& why : instabilities) v.reasons.push_back(why);
  for (const std::string& name : metrics.NonFinite()) v.reasons.push_back(name + " is not finite");
  if (!v.reasons.empty()) {
    v.kind = VerdictKind::kUnstable;
    return v;
  }
  for (const auto& [name, value] : metrics.Values()) {
    const Threshold* t = thresholds.Find(name);
    if (!t) continue;
    if (t->max && value > *t->max) v.reasons.push_back(name + " " + Num(value) + " > max " + Num(*t->max));
    if (t->min && value < *t->min) v.reasons.push_back(name + " " + Num(value) + " < min " + Num(*t->min));
  }
  v.kind = v.reasons.empty() ? VerdictKind::kPlausible : VerdictKind::kImplausible;
  return v;
}

}  // namespace gaitspace::physics
