// icedem's Python module (`import icedem`; this is its compiled part, icedem._core): scenarios with
// the command line's validation and errors, a simulation stepped from Python with its state as
// numpy arrays, and the command line's run, analysis, report and calibration into folders. The
// step loop stays C++: the GIL is released while stepping and taken back only for progress
// callbacks and, a few times a second, to let Python see Ctrl-C.
#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "icedem/analysis/load_analysis.hpp"
#include "icedem/analysis/statistics.hpp"
#include "icedem/calibration/strength_fit.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/input_error.hpp"
#include "icedem/run/bending_run.hpp"
#include "icedem/run/ice_run.hpp"
#include "icedem/run/report.hpp"
#include "icedem/run/sweep.hpp"
#include "icedem/scenario/model.hpp"
#include "icedem/scenario/scenario.hpp"
#include "icedem/version.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

// A finite number as a Python float, anything else as None (the statistics' "not known").
py::object number_or_none(double v) {
  return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
}

using icedem::Scenario;

static_assert(sizeof(icedem::Vec3) == 3 * sizeof(double), "Vec3 arrays are viewed as (n, 3)");

// The text of a file (for the JSON results the library writes).
std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// A folder's JSON result as a dict, or None when it is missing.
py::object json_file(const fs::path& p) {
  if (!fs::exists(p)) return py::none();
  return json_loads(read_text(p));
}

std::vector<icedem::Override> to_overrides(
    const std::vector<std::pair<std::string, std::string>>& kv) {
  std::vector<icedem::Override> out;
  out.reserve(kv.size());
  for (const auto& [k, v] : kv) out.push_back(icedem::parse_override(k + "=" + v));
  return out;
}

// Python's view of a stop request while the GIL is released: asked after every step, it looks at
// Python's signal handlers (Ctrl-C raises KeyboardInterrupt there) at most every 50 ms of wall
// clock, and keeps the exception to raise once the step loop has stopped.
class PythonStop {
 public:
  int operator()() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(50)) return 0;
    last_ = now;
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      error_ = std::make_unique<py::error_already_set>();
      return SIGINT;
    }
    return 0;
  }
  // After the loop (with the GIL held): raise what stopped it, if anything did.
  void raise_if_stopped() {
    if (error_) {
      std::unique_ptr<py::error_already_set> e = std::move(error_);
      throw *e;  // NOLINT(misc-throw-by-value-catch-by-reference): pybind11 restores it
    }
  }
  // An exception from a Python callback, to be raised after the loop.
  void keep(py::error_already_set&& e) {
    if (!error_) error_ = std::make_unique<py::error_already_set>(std::move(e));
  }
  [[nodiscard]] bool stopped() const { return static_cast<bool>(error_); }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::unique_ptr<py::error_already_set> error_;
};

py::dict progress_dict(const icedem::RunProgress& p) {
  py::dict d;
  d["time"] = p.time;
  d["duration"] = p.duration;
  d["fraction"] = p.fraction;
  d["eta"] = std::isnan(p.eta) ? py::object(py::none()) : py::object(py::float_(p.eta));
  d["ice_load"] = p.ice_load ? py::object(py::float_(*p.ice_load)) : py::object(py::none());
  d["broken"] = p.broken;
  d["last"] = p.last;
  return d;
}

// Runs an IceRun with Python's progress callback and Ctrl-C; returns the outcome. The GIL is
// released while stepping.
icedem::RunOutcome run_ice(icedem::IceRun& run, const std::optional<py::function>& progress) {
  PythonStop stop;
  icedem::IceRun::Progress on_progress;
  if (progress) {
    on_progress = [&](const icedem::RunProgress& p) {
      const py::gil_scoped_acquire gil;
      if (stop.stopped()) return;
      try {
        (*progress)(progress_dict(p));
      } catch (py::error_already_set& e) {
        stop.keep(std::move(e));
      }
    };
  }
  icedem::RunOutcome outcome;
  {
    const py::gil_scoped_release nogil;
    outcome = run.run(on_progress, [&] { return stop.stopped() ? SIGINT : stop(); });
  }
  stop.raise_if_stopped();
  return outcome;
}

// What `icedem run` does after a completed ice run: the load analysis (a record too short to
// analyse is not an error of the run).
void analyse_finished(const icedem::IceRun& run) {
  if (run.sim().structures.empty()) return;
  try {
    (void)icedem::analyze_run_folder(run.folder().string(), run.scenario());
  } catch (const icedem::InputError& e) {
    py::module_::import("warnings").attr("warn")(std::string("no load analysis: ") + e.what());
  }
}

py::dict folder_results(const fs::path& out) {
  py::dict d;
  d["folder"] = out;
  d["summary"] = json_file(out / "summary.json");
  d["analysis"] = json_file(out / "analysis.json");
  return d;
}

py::dict finish_run(icedem::IceRun& run, const std::optional<py::function>& progress) {
  const icedem::RunOutcome outcome = run_ice(run, progress);
  if (outcome.status == icedem::RunStatus::failed) throw std::runtime_error(outcome.message);
  if (outcome.status == icedem::RunStatus::interrupted) {
    // stopped by a signal Python did not see (e.g. SIGTERM while stepping): as Ctrl-C
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  analyse_finished(run);
  return folder_results(run.folder());
}

// A read-only numpy view of `n` rows of `cols` doubles at `data`, alive as long as `owner`.
py::array view(const double* data, std::size_t n, std::size_t cols, const py::object& owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(n)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(cols * sizeof(double))};
  if (cols > 1) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(sizeof(double));
  }
  py::array a(py::dtype::of<double>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
py::array view(const std::vector<icedem::Vec3>& v, const py::object& owner) {
  return view(v.empty() ? nullptr : &v.front().x, v.size(), 3, owner);
}
py::array view(const std::vector<double>& v, const py::object& owner) {
  return view(v.data(), v.size(), 1, owner);
}

// A simulation built from a scenario and stepped from Python (no output folder).
class PySimulation {
 public:
  PySimulation(Scenario s, int threads) : scenario_(std::move(s)) {
    // the command line's --threads range (libgomp ends the process when it cannot make them)
    if (threads < -1 || threads > 1024) {
      throw icedem::InputError("", 0, "threads",
                               fmt::format("{} is outside [0, 1024] (0: all cores)", threads));
    }
    if (scenario_.kind != icedem::ScenarioKind::ice_structure) {
      throw icedem::InputError(scenario_.file, 0, "kind",
                               "a Simulation steps an ice_structure scenario; run a "
                               "three_point_bending test with icedem.bending_test");
    }
    const py::gil_scoped_release nogil;
    model_ = icedem::build_model(scenario_, threads);
  }

  icedem::Simulation& sim() { return *model_.sim; }
  [[nodiscard]] const icedem::Simulation& sim() const { return *model_.sim; }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const icedem::Model& model() const { return model_; }

  // Steps n times (GIL released); Ctrl-C stops after the current step with KeyboardInterrupt.
  void step(std::uint64_t n, const std::optional<py::function>& progress, double every) {
    PythonStop stop;
    const std::uint64_t first = sim().step_count();
    auto last_report = std::chrono::steady_clock::now();
    const auto report = [&](bool last) {
      const py::gil_scoped_acquire gil;
      try {
        py::dict d;
        d["time"] = sim().time();
        d["step"] = sim().step_count();
        d["fraction"] =
            n > 0 ? static_cast<double>(sim().step_count() - first) / static_cast<double>(n) : 1.0;
        d["ice_load"] =
            model_.drive.empty() ? py::object(py::none()) : py::object(py::float_(ice_load(0)));
        d["broken"] = sim().breaks.size();
        d["last"] = last;
        (*progress)(d);
      } catch (py::error_already_set& e) {
        stop.keep(std::move(e));
      }
    };
    {
      const py::gil_scoped_release nogil;
      for (std::uint64_t k = 0; k < n && !stop.stopped(); ++k) {
        sim().step();
        if (stop() != 0) break;
        if (progress &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - last_report).count() >=
                every) {
          last_report = std::chrono::steady_clock::now();
          report(false);
        }
      }
      if (progress && !stop.stopped()) report(true);
    }
    stop.raise_if_stopped();
  }

  [[nodiscard]] double ice_load(std::size_t k) const {
    if (k >= sim().structures.size()) throw py::index_error("no structure " + std::to_string(k));
    return icedem::ice_load(sim(), model_, k);
  }

 private:
  Scenario scenario_;
  icedem::Model model_;
};

std::uint64_t steps_for(const PySimulation& s, double duration) {
  if (!(duration >= 0.0) || !std::isfinite(duration)) {
    throw icedem::InputError("", 0, "duration", "must be a non-negative number of seconds");
  }
  return static_cast<std::uint64_t>(std::llround(duration / s.sim().dt()));
}

// A read-only property `name` of the Simulation class: the array get(simulation) as a view.
template <class Get>
void def_view(py::class_<PySimulation>& cls, const char* name, Get get) {
  cls.def_property_readonly(name, [get](const py::object& self) {
    return view(get(self.cast<PySimulation&>().sim()), self);
  });
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "icedem's compiled core (use the icedem package)";
  m.attr("__version__") = icedem::version;

  static py::exception<icedem::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const icedem::InputError& e) {
      py::object err = py::handle(input_error.ptr())(e.what());  // an instance of the type
      err.attr("file") = e.file().empty() ? py::object(py::none()) : py::object(py::str(e.file()));
      err.attr("line") = e.line() > 0 ? py::object(py::int_(e.line())) : py::object(py::none());
      err.attr("key") = e.key().empty() ? py::object(py::none()) : py::object(py::str(e.key()));
      PyErr_SetObject(input_error.ptr(), err.ptr());
    } catch (const icedem::CheckpointError& e) {
      // a damaged or mismatching checkpoint is bad input, as on the command line (exit 2)
      py::object err = py::handle(input_error.ptr())(e.what());
      err.attr("file") = py::none();
      err.attr("line") = py::none();
      err.attr("key") = py::none();
      PyErr_SetObject(input_error.ptr(), err.ptr());
    }
  });

  // dynamic attributes: the package records where a scenario came from (its _origin)
  py::class_<Scenario>(m, "Scenario", py::dynamic_attr())
      .def_static(
          "load",
          [](const fs::path& file, const std::vector<std::pair<std::string, std::string>>& kv) {
            return icedem::load_scenario(file.string(), to_overrides(kv));
          },
          py::arg("file"),
          py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{})
      .def_static(
          "parse",
          [](const std::string& text, const std::string& name,
             const std::vector<std::pair<std::string, std::string>>& kv) {
            return icedem::parse_scenario(text, name, to_overrides(kv));
          },
          py::arg("text"), py::arg("name"),
          py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{})
      .def_property_readonly("file", [](const Scenario& s) { return s.file; })
      .def_property_readonly("title", [](const Scenario& s) { return s.title; })
      .def_property_readonly("kind",
                             [](const Scenario& s) {
                               return s.kind == icedem::ScenarioKind::ice_structure
                                          ? "ice_structure"
                                          : "three_point_bending";
                             })
      .def_property_readonly("seed", [](const Scenario& s) { return s.run.seed; })
      .def_property_readonly("duration", [](const Scenario& s) { return s.run.duration; })
      .def_property_readonly(
          "toml", [](const Scenario& s) { return icedem::resolved_toml(s, icedem::version); });

  py::class_<PySimulation> simulation(m, "Simulation");
  simulation.def(py::init<Scenario, int>(), py::arg("scenario"), py::arg("threads") = -1)
      .def_property_readonly("scenario", &PySimulation::scenario)
      .def_property_readonly("time", [](const PySimulation& s) { return s.sim().time(); })
      .def_property_readonly("dt", [](const PySimulation& s) { return s.sim().dt(); })
      .def_property_readonly("step_count",
                             [](const PySimulation& s) { return s.sim().step_count(); })
      .def_property_readonly("particle_count",
                             [](const PySimulation& s) { return s.sim().particles.size(); })
      .def_property_readonly("bond_count",
                             [](const PySimulation& s) { return s.sim().bonds.size(); })
      .def("step", &PySimulation::step, py::arg("n") = 1, py::arg("progress") = py::none(),
           py::arg("every") = 1.0)
      .def(
          "steps_for", [](const PySimulation& s, double d) { return steps_for(s, d); },
          py::arg("duration"))
      .def("ice_load", &PySimulation::ice_load, py::arg("structure") = 0)
      .def(
          "load_checkpoint",
          [](PySimulation& s, const fs::path& file) {
            const py::gil_scoped_release nogil;
            (void)icedem::load_checkpoint(file, s.sim());
          },
          py::arg("file"))
      .def("state_hash", [](const PySimulation& s) { return s.sim().state_hash(); })
      .def("energies",
           [](const PySimulation& s) {
             const icedem::Energies e = s.sim().energies();
             py::dict d;
             d["kinetic"] = e.kinetic;
             d["gravity"] = e.gravity;
             d["bond"] = e.bond;
             d["contact"] = e.contact;
             d["total"] = e.total();
             return d;
           })
      .def_property_readonly("ids",
                             [](const PySimulation& s) {
                               const auto& id = s.sim().particles.id;
                               return py::array_t<std::uint32_t>(
                                   static_cast<py::ssize_t>(id.size()), id.data());
                             })
      .def_property_readonly(
          "broken_bonds",
          [](const PySimulation& s) {
            const icedem::BondStore& b = s.sim().bonds;
            py::array_t<std::int32_t> out(static_cast<py::ssize_t>(s.sim().particles.size()));
            auto o = out.mutable_unchecked<1>();
            for (py::ssize_t k = 0; k < o.shape(0); ++k) o(k) = 0;
            for (std::size_t k = 0; k < b.size(); ++k) {
              if (b.state[k] == icedem::BondState::broken) {
                ++o(b.i[k]);
                ++o(b.j[k]);
              }
            }
            return out;
          })
      .def_property_readonly(
          "bond_pairs",
          [](const PySimulation& s) {
            const icedem::BondStore& b = s.sim().bonds;
            py::array_t<std::uint32_t> out({static_cast<py::ssize_t>(b.size()), py::ssize_t{2}});
            auto o = out.mutable_unchecked<2>();
            for (std::size_t k = 0; k < b.size(); ++k) {
              o(k, 0) = b.i[k];
              o(k, 1) = b.j[k];
            }
            return out;
          })
      .def_property_readonly("bond_intact",
                             [](const PySimulation& s) {
                               const icedem::BondStore& b = s.sim().bonds;
                               py::array_t<bool> out(static_cast<py::ssize_t>(b.size()));
                               auto o = out.mutable_unchecked<1>();
                               for (std::size_t k = 0; k < b.size(); ++k) {
                                 o(k) = b.state[k] == icedem::BondState::intact;
                               }
                               return out;
                             })
      .def_property_readonly("structures", [](const PySimulation& s) {
        py::list out;
        for (std::size_t k = 0; k < s.sim().structures.size(); ++k) {
          const icedem::Structure& st = s.sim().structures[k];
          py::dict d;
          d["name"] = st.name;
          d["position"] = std::vector<double>{st.position.x, st.position.y, st.position.z};
          d["velocity"] = std::vector<double>{st.velocity.x, st.velocity.y, st.velocity.z};
          d["force"] = std::vector<double>{st.force.x, st.force.y, st.force.z};
          d["moment"] = std::vector<double>{st.moment.x, st.moment.y, st.moment.z};
          d["ice_load"] = s.ice_load(k);
          out.append(d);
        }
        return out;
      });

  // views of the state (read-only numpy arrays of the simulation's own memory)
  def_view(
      simulation, "positions",
      [](const icedem::Simulation& s) -> const auto& { return s.particles.x; });
  def_view(
      simulation, "velocities",
      [](const icedem::Simulation& s) -> const auto& { return s.particles.v; });
  def_view(
      simulation, "angular_velocities",
      [](const icedem::Simulation& s) -> const auto& { return s.particles.w; });
  def_view(
      simulation, "radii",
      [](const icedem::Simulation& s) -> const auto& { return s.particles.r; });
  def_view(
      simulation, "masses",
      [](const icedem::Simulation& s) -> const auto& { return s.particles.m; });
  def_view(
      simulation, "bond_radii",
      [](const icedem::Simulation& s) -> const auto& { return s.bonds.radius; });
  def_view(
      simulation, "bond_normal_forces",
      [](const icedem::Simulation& s) -> const auto& { return s.bonds.fn; });
  def_view(
      simulation, "bond_shear_forces",
      [](const icedem::Simulation& s) -> const auto& { return s.bonds.fs; });
  def_view(
      simulation, "bond_bending_moments",
      [](const icedem::Simulation& s) -> const auto& { return s.bonds.ms; });
  def_view(
      simulation, "bond_strength_factors",
      [](const icedem::Simulation& s) -> const auto& { return s.bonds.strength; });

  m.def(
      "run",
      [](Scenario s, const fs::path& out, bool force, const std::optional<py::function>& progress,
         bool profile) {
        if (s.kind == icedem::ScenarioKind::three_point_bending) {
          (void)icedem::make_bending_test(s);  // before touching the folder
          icedem::prepare_run_folder(out, force, s);
          {
            const py::gil_scoped_release nogil;
            (void)icedem::run_bending_test(s, out, icedem::BendingRunOptions{});
          }
          py::dict d;
          d["folder"] = out;
          d["bending"] = json_file(out / "bending.json");
          return d;
        }
        icedem::IceRun run = icedem::IceRun::start(std::move(s), out, force);
        if (profile) run.enable_profile();
        return finish_run(run, progress);
      },
      py::arg("scenario"), py::arg("out"), py::arg("force") = false,
      py::arg("progress") = py::none(), py::arg("profile") = false);

  m.def(
      "resume",
      [](const fs::path& out, const std::vector<std::pair<std::string, std::string>>& kv,
         const std::optional<py::function>& progress) {
        const std::vector<icedem::Override> overrides = to_overrides(kv);
        bool new_duration = false;
        for (const icedem::Override& o : overrides) new_duration |= o.key == "run.duration";
        Scenario s = icedem::IceRun::resumed_scenario(out, overrides);
        icedem::IceRun run = icedem::IceRun::resume(std::move(s), out, new_duration);
        return finish_run(run, progress);
      },
      py::arg("out"), py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{},
      py::arg("progress") = py::none());

  m.def(
      "analyze",
      [](const fs::path& dir, const std::vector<std::pair<std::string, std::string>>& kv,
         const std::optional<fs::path>& reference, bool write) {
        const Scenario s = icedem::folder_analysis_scenario(
            dir.string(), to_overrides(kv), reference ? reference->string() : std::string(), "dir");
        if (!write) {
          icedem::LoadAnalysis a;
          {
            const py::gil_scoped_release nogil;
            a = icedem::analyze_folder_record(dir.string(), s);
          }
          return json_loads(icedem::load_analysis_json(a, s).dump());
        }
        {
          const py::gil_scoped_release nogil;
          (void)icedem::analyze_run_folder(dir.string(), s);
        }
        return json_file(dir / "analysis.json");
      },
      py::arg("dir"), py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{},
      py::arg("reference") = py::none(), py::arg("write") = true);

  m.def(
      "mean_interval",
      [](const std::vector<double>& values, double level) {
        const icedem::SampleSummary r = icedem::summarize_sample(values, level);
        py::dict d;
        d["n"] = r.n;
        d["missing"] = r.missing;
        d["mean"] = number_or_none(r.mean);
        d["sd"] = number_or_none(r.std_dev);
        d["level"] = r.level;
        d["half_width"] = number_or_none(r.half_width);
        d["low"] = number_or_none(r.low);
        d["high"] = number_or_none(r.high);
        return d;
      },
      py::arg("values"), py::arg("level") = 0.95);

  m.def("student_t_quantile", &icedem::student_t_quantile, py::arg("p"), py::arg("df"),
        "The t of Student's distribution with P(T <= t) = p, df > 0 degrees of freedom");
  m.def("student_t_cdf", &icedem::student_t_cdf, py::arg("t"), py::arg("df"),
        "P(T <= t) for Student's t with df > 0 degrees of freedom");
  m.def(
      "welch_difference",
      [](const std::vector<double>& a, const std::vector<double>& b, double level) {
        const icedem::WelchDifference w = icedem::welch_difference(a, b, level);
        py::dict d;
        d["n_a"] = w.n_a;
        d["n_b"] = w.n_b;
        d["difference"] = number_or_none(w.difference);
        d["half_width"] = number_or_none(w.half_width);
        d["df"] = number_or_none(w.df);
        d["level"] = w.level;
        return d;
      },
      py::arg("a"), py::arg("b"), py::arg("level") = 0.95);

  m.def(
      "report",
      [](const fs::path& dir, const std::optional<fs::path>& out, bool force,
         const std::string& python) {
        icedem::ReportOptions o;
        o.dir = dir.string();
        o.out = out ? out->string() : std::string();
        o.python = python;
        o.force = force;
        icedem::ReportResult r;
        {
          const py::gil_scoped_release nogil;
          r = icedem::write_report(o);
        }
        if (r.status != 0) {
          throw std::runtime_error("the report script failed with exit status " +
                                   std::to_string(r.status));
        }
        return r.index;
      },
      py::arg("dir"), py::arg("out") = py::none(), py::arg("force") = false,
      py::arg("python") = "");

  m.def(
      "bending_test",
      [](const Scenario& s, const fs::path& out, bool force) {
        if (s.kind != icedem::ScenarioKind::three_point_bending) {
          throw icedem::InputError(s.file, 0, "kind",
                                   "bending_test needs a three_point_bending scenario");
        }
        (void)icedem::make_bending_test(s);
        icedem::prepare_run_folder(out, force, s);
        icedem::BendingRun r;
        {
          const py::gil_scoped_release nogil;
          r = icedem::run_bending_test(s, out, icedem::BendingRunOptions{});
        }
        return json_loads(icedem::bending_result_json(s, r.result, r.wall).dump());
      },
      py::arg("scenario"), py::arg("out"), py::arg("force") = false);

  m.def(
      "bond_strength",
      [](double flexural_strength, double diameter_ratio, const std::string& packing,
         double size_dispersion, double weibull_modulus, const std::optional<fs::path>& fit) {
        icedem::BondStrengthQuery q;
        q.flexural_strength = flexural_strength;
        q.diameter_ratio = diameter_ratio;
        q.packing = packing;
        q.size_dispersion = size_dispersion;
        q.weibull_modulus = weibull_modulus;
        q.fit_file = fit ? fit->string() : std::string();
        q.ratio_key = "diameter_ratio";
        q.packing_key = "packing";
        q.fit_key = "fit";
        q.flexural_key = "flexural_strength";
        q.dispersion_key = "size_dispersion";
        q.weibull_key = "weibull_modulus";
        return json_loads(icedem::bond_strength_answer(q).dump());
      },
      py::arg("flexural_strength"), py::arg("diameter_ratio"), py::arg("packing") = "square",
      py::arg("size_dispersion") = 0.0, py::arg("weibull_modulus") = 0.0,
      py::arg("fit") = py::none());

  m.def(
      "calibrate_sweep",
      [](const fs::path& out, const std::vector<double>& sizes, const std::vector<double>& ratios,
         const std::vector<std::uint64_t>& seeds,
         const std::vector<std::pair<std::string, std::string>>& kv, int jobs, bool force) {
        icedem::SweepOptions o;
        if (!sizes.empty()) o.sizes = sizes;
        if (!ratios.empty()) o.ratios = ratios;
        if (!seeds.empty()) o.seeds = seeds;
        for (const auto& [k, v] : kv) o.sets.push_back(k + "=" + v);
        o.jobs = jobs;
        icedem::Sweep sweep = icedem::plan_sweep(o);
        icedem::prepare_sweep_folder(out, force);
        {
          const py::gil_scoped_release nogil;
          (void)icedem::run_sweep(sweep, out, {}, {});
        }
        return json_file(out / "fit.json");
      },
      py::arg("out"), py::arg("sizes") = std::vector<double>{},
      py::arg("ratios") = std::vector<double>{}, py::arg("seeds") = std::vector<std::uint64_t>{},
      py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{},
      py::arg("jobs") = 0, py::arg("force") = false);
}
