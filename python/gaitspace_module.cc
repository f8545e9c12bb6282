// The Python module `gaitspace` (issue 17; pybind11 from Debian, built with GAITSPACE_PYTHON):
// read BVH, fit a gait set, blend it to numpy arrays, write BVH, check a blend (the verdict and
// metrics as a dict, through controllers::Subject as `gaitspace check`), sweep a weight shape,
// and the crowd evaluator filling numpy arrays in place. Errors raise ValueError with the
// library's one-line message. docs/python.md shows it in use; tests/python holds its pytest.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gaitspace/gaitspace.h"
#include "gaitspace/motion/body_measures.h"  // in-tree: which joint carries the root motion

namespace py = pybind11;

namespace gaitspace::python {
namespace {

// The value, or ValueError with the error's message.
template <typename T>
T Take(Expected<T> e) {
  if (!e) throw py::value_error(e.error());
  return std::move(e).value();
}
void Check(const Status& st) {
  if (!st) throw py::value_error(st.error());
}

// A clip as arrays: local joint rotations (frames x joints x 4, w x y z; joints without end
// sites) and the body root's position in gaitspace's world (Z up, metres; frames x 3).
py::dict MotionArrays(const motion::Motion& m) {
  const motion::Skeleton& s = m.skeleton;
  const int body_root = std::max(0, motion::MeasureBody(motion::Denormalize(m), m.X_WS()).body_root);
  std::vector<int> joints;
  for (int j = 0; j < s.num_joints(); ++j) {
    if (!s.joint(j).end_site) joints.push_back(j);
  }
  const py::ssize_t frames = m.clip.num_frames, nj = static_cast<py::ssize_t>(joints.size());
  py::array_t<double> rotations({frames, nj, py::ssize_t{4}});
  py::array_t<double> root({frames, py::ssize_t{3}});
  auto r = rotations.mutable_unchecked<3>();
  auto p = root.mutable_unchecked<2>();
  Eigen::Matrix3Xd p_WJ;
  for (int f = 0; f < m.clip.num_frames; ++f) {
    for (py::ssize_t k = 0; k < nj; ++k) {
      const Eigen::Isometry3d X = motion::LocalTransform(s.joint(joints[static_cast<size_t>(k)]), m.clip.frame(f));
      const Eigen::Quaterniond q(X.rotation());
      r(f, k, 0) = q.w(), r(f, k, 1) = q.x(), r(f, k, 2) = q.y(), r(f, k, 3) = q.z();
    }
    motion::ComputeWorldPositions(s, m.clip.frame(f), m.X_WS(), &p_WJ);
    for (int i = 0; i < 3; ++i) p(f, i) = p_WJ(i, body_root);
  }
  std::vector<std::string> names;
  for (int j : joints) names.push_back(s.joint(j).name);
  py::dict d;
  d["rotations"] = rotations;
  d["root_positions"] = root;
  d["joint_names"] = names;
  d["frame_time"] = m.clip.frame_time;
  d["body_root"] = s.joint(body_root).name;
  return d;
}

// Every joint's and end site's position in gaitspace's world (Z up, metres): frames x joints x 3.
py::array_t<double> WorldPositions(const motion::Motion& m) {
  const py::ssize_t frames = m.clip.num_frames, n = m.skeleton.num_joints();
  py::array_t<double> out({frames, n, py::ssize_t{3}});
  auto o = out.mutable_unchecked<3>();
  Eigen::Matrix3Xd p_WJ;
  for (int f = 0; f < m.clip.num_frames; ++f) {
    motion::ComputeWorldPositions(m.skeleton, m.clip.frame(f), m.X_WS(), &p_WJ);
    for (py::ssize_t j = 0; j < n; ++j) {
      for (int i = 0; i < 3; ++i) o(f, j, i) = p_WJ(i, j);
    }
  }
  return out;
}

// JudgeOptions from the flags `check` and `sweep` take (tools/gaitspace/judge_flags.cc).
controllers::JudgeOptions Judging(const std::string& controller, int cycles, const std::string& feet, double mass_kg) {
  controllers::JudgeOptions o;
  o.forward.reset();
  if (controller != "none") {
    if (!controllers::FindController(controller)) throw py::value_error("controller: unknown controller '" + controller + "'");
    o.forward.emplace();
    o.forward->controller = controller;
  }
  if (feet != "clean" && feet != "raw") throw py::value_error("feet: expected clean or raw, not '" + feet + "'");
  if (feet == "raw") o.check.contact_cleanup.reset();
  o.check.humanoid.total_mass_kg = mass_kg;
  o.check.reference.cycles = cycles;
  o.check.thresholds = controllers::DefaultThresholdsFor(o.forward);
  if (std::string why; !o.IsValid(&why)) throw py::value_error(why);
  return o;
}

py::dict ResultDict(const physics::CheckResult& r) {
  py::dict metrics;
  for (const auto& [name, value] : r.metrics.Values()) metrics[py::str(name)] = value;
  py::dict d;
  d["verdict"] = std::string(physics::VerdictName(r.verdict.kind));
  d["plausible"] = r.verdict.plausible();
  d["reasons"] = r.verdict.reasons;
  d["metrics"] = metrics;
  d["tiers"] = r.tiers_run;
  return d;
}

// {name: w}: one weight per gait of the set (missing names weigh 0).
std::vector<double> Weights(const gait::GaitSet& set, const std::map<std::string, double>& w) {
  std::vector<gait::GaitWeight> named;
  for (const auto& [name, value] : w) named.push_back({name, value});
  return Take(gait::WeightsInSetOrder(set, named));
}

gait::GaitSet Fit(const std::vector<std::string>& paths, const std::vector<std::string>& names, int pcs, int harmonics) {
  if (!names.empty() && names.size() != paths.size()) throw py::value_error("fit: give one name per clip");
  gait::GaitSet set;
  for (size_t i = 0; i < paths.size(); ++i) {
    motion::Motion clip = Take(motion::ReadMotion(paths[i]));
    gait::GaitFitOptions o;
    o.name = names.empty() ? "gait" + std::to_string(i) : names[i];
    o.num_components = pcs;
    o.harmonics = harmonics;
    o.space = set.space;
    gait::GaitFitSummary summary;
    Expected<gait::GaitModel> model = gait::FitGait(clip, o, &summary);
    if (!model) throw py::value_error(paths[i] + ": " + model.error());
    Check(set.Add(std::move(model).value(), summary));
  }
  return set;
}

// The numpy array's memory as T, written in place: it must be C-contiguous, writeable, of
// dtype T and hold exactly `size` elements (no conversion, which would write to a copy).
template <typename T>
std::span<T> InPlace(py::array& a, size_t size, const char* what, const char* dtype) {
  if (!a.dtype().is(py::dtype::of<T>()) || !(a.flags() & py::array::c_style) || !a.writeable() ||
      static_cast<size_t>(a.size()) != size) {
    throw py::value_error(std::string(what) + ": expected a writeable C-contiguous " + dtype + " array of " +
                          std::to_string(size) + " elements");
  }
  return {static_cast<T*>(a.mutable_data()), size};
}

}  // namespace
}  // namespace gaitspace::python

PYBIND11_MODULE(gaitspace, m) {
  using namespace gaitspace;
  using namespace gaitspace::python;
  m.doc() = "gaitspace: walk variations from a handful of gaits, checked for physical plausibility";

  py::class_<motion::Motion>(m, "Motion", "A clip: skeleton and frames (metres, radians)")
      .def_property_readonly("num_frames", [](const motion::Motion& x) { return x.clip.num_frames; })
      .def_property_readonly("frame_time", [](const motion::Motion& x) { return x.clip.frame_time; })
      .def("arrays", &MotionArrays, "{'rotations': frames x joints x 4 (w, x, y, z), 'root_positions': frames x 3, ...}")
      .def("world_positions", &WorldPositions, "Every joint's and end site's position, Z up, metres: frames x joints x 3")
      .def_property_readonly("joint_names",
                             [](const motion::Motion& x) {
                               std::vector<std::string> n;
                               for (const motion::Joint& j : x.skeleton.joints()) n.push_back(j.name);
                               return n;
                             })
      .def("write_gltf",
           [](const motion::Motion& x, const std::string& path, const std::string& name) {
             const motion::GltfAnimation a{name, &x.clip};
             Check(motion::WriteGltfFile(path, x.skeleton, x.source.up, {&a, 1}));
           },
           py::arg("path"), py::arg("name") = "walk", "Writes the clip as glTF 2.0 (.glb, one animation)")
      .def("write_bvh", [](const motion::Motion& x, const std::string& path) { Check(motion::WriteMotion(path, x)); },
           py::arg("path"));
  m.def("read_bvh", [](const std::string& path) { return Take(motion::ReadMotion(path)); }, py::arg("path"),
        "Reads a BVH clip (conventions detected, metres)");

  py::class_<gait::PostureSeries>(m, "Blend", "A blended gait: one Fourier series of postures")
      .def_property_readonly("period_s", &gait::PostureSeries::period_s)
      .def_readonly("speed_mps", &gait::PostureSeries::speed_mps);

  py::class_<gait::GaitSet>(m, "GaitSet", "Gaits fitted in one posture space")
      .def_property_readonly("names",
                             [](const gait::GaitSet& s) {
                               std::vector<std::string> n;
                               for (const gait::GaitModel& g : s.gaits) n.push_back(g.name);
                               return n;
                             })
      .def("write", [](const gait::GaitSet& s, const std::string& path) { Check(gait::WriteGaitSet(path, s)); },
           py::arg("path"))
      .def(
          "blend",
          [](const gait::GaitSet& s, const std::map<std::string, double>& w) {
            return Take(gait::BlendGaits(s, Weights(s, w)));
          },
          py::arg("weights"), "The blend P = p_avg + sum w_i (p_i - p_avg) of {name: w}")
      .def(
          "sample",
          [](const gait::GaitSet& s, const gait::PostureSeries& blend, double fps, int cycles) {
            gait::GaitSamplingOptions o;
            o.fps = fps;
            o.cycles = cycles;
            return Take(gait::SampleGait(blend, *s.space, o));
          },
          py::arg("blend"), py::arg("fps") = 30.0, py::arg("cycles") = 4, "The blend as a Motion (raw feet)")
      .def(
          "check",
          [](const gait::GaitSet& s, const std::map<std::string, double>& w, const std::string& controller, int cycles,
             const std::string& feet, double mass_kg) {
            const controllers::Subject subject = Take(controllers::Subject::FromSet(s, Judging(controller, cycles, feet, mass_kg), "set"));
            py::gil_scoped_release release;
            physics::CheckResult r = Take(subject.Check(Weights(s, w)));
            py::gil_scoped_acquire acquire;
            return ResultDict(r);
          },
          py::arg("weights"), py::arg("controller") = "whole_body", py::arg("cycles") = 10, py::arg("feet") = "clean",
          py::arg("mass_kg") = 70.0, "The verdict of a blend as `gaitspace check`: {'verdict', 'reasons', 'metrics', ...}")
      .def(
          "sweep",
          [](const gait::GaitSet& s, const std::string& shape, const std::string& argument, double lo, double hi,
             double step, const std::string& controller, int cycles) {
            const experiments::WeightShapeKind* kind = experiments::FindWeightShape(shape);
            if (!kind) throw py::value_error("unknown weight shape '" + shape + "' (" + experiments::WeightShapeFlags() + ")");
            const experiments::WeightShape ws = Take(experiments::WeightShape::Parse(*kind, argument));
            std::vector<std::string> names;
            for (const gait::GaitModel& g : s.gaits) names.push_back(g.name);
            const std::vector<experiments::WeightPoint> points = Take(ws.Sample(names, {lo, hi, step}));
            const controllers::Subject subject = Take(controllers::Subject::FromSet(s, Judging(controller, cycles, "clean", 70.0), "set"));
            py::list rows;
            for (const experiments::WeightPoint& p : points) {
              std::optional<physics::CheckResult> r;
              {
                py::gil_scoped_release release;
                Expected<physics::CheckResult> e = subject.Check(p.weights);
                if (e) r = std::move(e).value();
              }
              py::dict row = r ? ResultDict(*r) : py::dict();
              if (!r) row["verdict"] = "error";
              row["key"] = p.key;
              row["weights"] = p.weights;
              rows.append(row);
            }
            return rows;
          },
          py::arg("shape"), py::arg("argument"), py::arg("lo"), py::arg("hi"), py::arg("step") = 0.5,
          py::arg("controller") = "whole_body", py::arg("cycles") = 10,
          "Checks every point of a weight shape (line 'A:B', direction 'G', grid 'A,B', samples 'N'); one dict per point");
  m.def("read_set", [](const std::string& path) { return Take(gait::ReadGaitSet(path)); }, py::arg("path"));
  m.def("fit", &Fit, py::arg("paths"), py::arg("names") = std::vector<std::string>{}, py::arg("pcs") = 8,
        py::arg("harmonics") = 3, "One gait per clip in one posture space (`gaitspace fit`'s walk form: 8 PCs, H = 3)");

  py::class_<gait::CrowdPoseEvaluator>(m, "Crowd", "The crowd evaluator: poses of many characters, float32, in place")
      .def(py::init([](const gait::GaitSet& s, int n) { return Take(gait::CrowdPoseEvaluator::Create(s, n)); }),
           py::arg("set"), py::arg("num_characters"), py::keep_alive<1, 2>())
      .def_property_readonly("num_characters", &gait::CrowdPoseEvaluator::num_characters)
      .def_property_readonly("num_rotations", &gait::CrowdPoseEvaluator::num_rotations)
      .def_property_readonly("num_angles", &gait::CrowdPoseEvaluator::num_angles)
      .def("set_weights",
           [](gait::CrowdPoseEvaluator& e, int c, const std::vector<double>& w) { Check(e.SetWeights(c, w)); },
           py::arg("character"), py::arg("weights"), "Weights in the set's order")
      .def(
          "add_shared",
          [](gait::CrowdPoseEvaluator& e, const std::vector<double>& w) { return Take(e.AddSharedWeights(w)); },
          py::arg("weights"), "A blend many characters share (one series and pose table); its index")
      .def("use_shared", [](gait::CrowdPoseEvaluator& e, int c, int t) { Check(e.UseShared(c, t)); },
           py::arg("character"), py::arg("shared"), "Gives the character a shared blend (add_shared's index)")
      .def_property_readonly("state_bytes", &gait::CrowdPoseEvaluator::state_bytes,
                             "Bytes of per-character state, own series and shared tables")
      .def(
          "evaluate",
          [](const gait::CrowdPoseEvaluator& e, py::array_t<double, py::array::c_style | py::array::forcecast> phases,
             py::array rotations, py::array root_positions, py::array angles) {
            const size_t n = static_cast<size_t>(e.num_characters());
            if (static_cast<size_t>(phases.size()) != n) throw py::value_error("phases: expected " + std::to_string(n) + " values");
            const gait::CrowdPoseOutput out{
                InPlace<float>(rotations, n * static_cast<size_t>(e.num_rotations()) * 4, "rotations", "float32"),
                InPlace<float>(root_positions, n * 3, "root_positions", "float32"),
                InPlace<float>(angles, n * static_cast<size_t>(e.num_angles()), "angles", "float32")};
            const std::span<const double> p(phases.data(), n);
            // The GIL stays held: set_weights / add_shared from another thread may grow the
            // arrays Evaluate reads.
            Check(e.Evaluate(p, out));
          },
          py::arg("phases"), py::arg("rotations"), py::arg("root_positions"), py::arg("angles"),
          "Fills rotations (n x num_rotations x 4), root_positions (n x 3), angles (n x num_angles) in place")
      .def(
          "advance",
          [](const gait::CrowdPoseEvaluator& e, double dt, py::array phases) {
            e.AdvancePhases(dt, InPlace<double>(phases, static_cast<size_t>(e.num_characters()), "phases", "float64"));
          },
          py::arg("dt"), py::arg("phases"), "phases += dt * each character's stride frequency, in place");
}
