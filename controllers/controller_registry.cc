#include "controllers/controller_registry.h"

#include "controllers/balance_feedback_controller.h"
#include "controllers/forward_metrics.h"
#include "controllers/pd_controller.h"
#include "controllers/root_assist_controller.h"
#include "controllers/stable_pd_controller.h"
#include "controllers/whole_body_controller.h"

namespace gaitspace::controllers {

namespace {

std::unique_ptr<Controller> MakeWholeBody(const ForwardOptions& o) {
  WholeBodyOptions w = o.whole_body;
  w.assist = o.assist;
  return std::make_unique<WholeBodyController>(w);
}

std::unique_ptr<Controller> MakePd(const ForwardOptions& o) { return std::make_unique<PdController>(o.pd); }

std::unique_ptr<Controller> MakeStablePd(const ForwardOptions& o) { return std::make_unique<StablePdController>(o.pd); }

std::unique_ptr<Controller> MakeRootAssist(const ForwardOptions& o, bool force) {
  RootAssistOptions r = o.root_assist;
  r.force = force;
  return std::make_unique<RootAssistController>(r);
}

std::unique_ptr<Controller> MakeBalanceFeedback(const ForwardOptions& o) {
  BalanceFeedbackOptions b = o.balance;
  b.tracker = o.whole_body;
  b.tracker.assist = o.assist;
  return std::make_unique<BalanceFeedbackController>(b);
}

constexpr ControllerEntry kRegistry[] = {
    {kDefaultController, "", MakeWholeBody},
    {"pd", "", MakePd},
    {"stable_pd", "", MakeStablePd},
    {"root_assist", "", [](const ForwardOptions& o) { return MakeRootAssist(o, true); }},
    {"root_torque_assist", "", [](const ForwardOptions& o) { return MakeRootAssist(o, false); }},
    {"balance_feedback", "SIMBICON-style foot placement around whole_body", MakeBalanceFeedback},
};

}  // namespace

std::span<const ControllerEntry> ControllerRegistry() { return kRegistry; }

const ControllerEntry* FindController(std::string_view name) {
  for (const ControllerEntry& e : kRegistry) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::vector<std::string> ControllerNames() {
  std::vector<std::string> names;
  for (const ControllerEntry& e : kRegistry) names.emplace_back(e.name);
  return names;
}

}  // namespace gaitspace::controllers
