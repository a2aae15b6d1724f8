#include "python_guidance.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <utility>
#include <vector>

#include "wayguide/config/yaml_util.hpp"
#include "wayguide/math/rotation.hpp"
#include "yaml_bridge.hpp"

namespace py = pybind11;

namespace wayguide::python {
namespace {

/// A C++ Guidance that calls a Python object's reset() and update().
class PythonGuidance final : public Guidance {
 public:
  PythonGuidance(py::object law, std::string name) : law_(std::move(law)), name_(std::move(name)) {}
  PythonGuidance(const PythonGuidance&) = delete;
  PythonGuidance& operator=(const PythonGuidance&) = delete;
  ~PythonGuidance() override {
    py::gil_scoped_acquire gil;
    law_ = py::object();
  }

  void reset(const GuidanceInput& initial) override {
    call("reset", initial, [](const py::object&) {});
  }

  GuidanceCommand update(const GuidanceInput& input) override {
    GuidanceCommand command;
    call("update", input, [&](const py::object& result) {
      if (!py::isinstance<py::sequence>(result) || py::len(result) != 2)
        throw py::type_error("update() must return (position_command, heading_command), got " +
                             py::repr(result).cast<std::string>());
      const auto pair = result.cast<py::sequence>();
      command.position_g = pair[0].cast<Eigen::Vector3d>();
      command.heading = pair[1].cast<double>();
    });
    return command;
  }

  std::string name() const override { return name_; }

 private:
  template <typename Use>
  void call(const char* method, const GuidanceInput& in, const Use& use) {
    std::string error;
    {
      py::gil_scoped_acquire gil;
      try {
        StateView state{in.r_g, in.v_g,     angles123_from_dcm(in.D_bg),
                        in.w_b, in.heading, in.heading_rate};
        const ReferenceSample& r = in.reference;
        ReferenceView reference{r.eta.head<3>(),
                                r.eta_dot.head<3>(),
                                r.eta_ddot.head<3>(),
                                r.eta[3],
                                r.eta_dot[3],
                                r.eta_ddot[3],
                                in.mission.active_target,
                                in.mission.active_index};
        use(law_.attr(method)(in.t, py::cast(state), py::cast(reference)));
        return;
      } catch (py::error_already_set& e) {
        error = e.what();
      } catch (const py::cast_error& e) {
        error = std::string(
                    "TypeError: update() must return (position_command, "
                    "heading_command) as (3 numbers, 1 number): ") +
                e.what();
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    std::ostringstream msg;
    msg << "guidance '" << name_ << "': " << method << "() raised at t = " << in.t
        << " s: " << error;
    throw PythonGuidanceError(msg.str());
  }

  py::object law_;
  std::string name_;
};

}  // namespace

std::unique_ptr<Guidance> python_guidance(py::object law, std::string name) {
  return std::make_unique<PythonGuidance>(std::move(law), std::move(name));
}

scenario::GuidanceBuilder python_builder(py::object factory, const std::string& name) {
  // Called with the GIL held; the builder's copy of the factory is released with it held too.
  std::shared_ptr<py::object> holder(new py::object(std::move(factory)), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
  return [holder, name](config::YamlMap& params,
                        const scenario::GuidanceContext&) -> std::unique_ptr<Guidance> {
    std::vector<std::pair<std::string, YAML::Node>> values;
    const YAML::Node& node = params.yaml();
    if (node && node.IsMap())
      for (const auto& item : node)
        values.emplace_back(item.first.Scalar(), params.node(item.first.Scalar()));
    std::string error;
    {
      py::gil_scoped_acquire gil;
      try {
        py::dict kwargs;
        for (const auto& [key, value] : values) kwargs[py::str(key)] = from_yaml(value);
        py::object law = (*holder)(**kwargs);
        return std::make_unique<PythonGuidance>(std::move(law), name);
      } catch (py::error_already_set& e) {
        error = e.what();
      }
    }
    throw config::ConfigError(params.file() + ": " + params.path() +
                              ": the Python guidance law could not be made: " + error);
  };
}

}  // namespace wayguide::python
