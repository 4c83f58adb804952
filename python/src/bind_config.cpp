// The run configuration from Python: the embedded defaults of an experiment's game, a YAML file,
// then each `set` entry as `--set key=value` (validated by the same schema), --seed, --episodes.
#include <cmath>
#include <optional>

#include "assembly/cli.hpp"
#include "binding.hpp"

namespace tdswitch::python {
namespace {

// A Python value as --set would spell it: true/false for a bool, repr-free numbers, strings as is.
std::string set_text(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return std::to_string(value.cast<long long>());
  if (py::isinstance<py::float_>(value)) {
    const double v = value.cast<double>();
    if (!std::isfinite(v)) throw py::value_error("config: " + key + " = " + py::str(value).cast<std::string>() + " is not finite");
    return py::str(value).cast<std::string>();
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  throw py::type_error("config: " + key + " takes a bool, int, float or str, not " +
                       std::string(py::str(py::type::of(value).attr("__name__"))));
}

app::Config make_config(const std::string& experiment, const py::dict& set, std::optional<std::int64_t> seed,
                        std::optional<std::int64_t> episodes, const std::string& config_file) {
  app::ConfigOptions options;
  options.config_file = config_file;
  options.seed = seed;
  options.episodes = episodes;
  app::Config config = options.assemble(experiment);  // the defaults, the file, seed and episodes below
  for (const auto& [k, v] : set) {
    const std::string key = py::str(k);
    config.set(key, set_text(key, v), "set");
  }
  if (seed) config.set("seed", std::to_string(*seed), "seed");
  if (episodes) config.set(app::episodes_key(experiment), std::to_string(*episodes), "episodes");
  return config;
}

py::object config_value(const app::Config& c, const std::string& key) {
  for (const auto& spec : app::config_schema()) {
    if (spec.name != key) continue;
    switch (spec.type) {
      case app::KeyType::kInt: return py::int_(c.integer(key));
      case app::KeyType::kReal: return py::float_(c.real(key));
      case app::KeyType::kBool: return py::bool_(c.flag(key));
      case app::KeyType::kChoice: return py::str(c.choice(key));
    }
  }
  throw py::key_error("config: unknown key '" + key + "'; tdswitch.config_keys() lists every key");
}

}  // namespace

app::ExperimentSettings deploy_settings(const app::Config& config) {
  return app::experiment_settings(config, app::parse_experiment(config.game() + "-deploy"));
}

void bind_config(py::module_& m) {
  py::class_<app::Config>(m, "Config", "A run's configuration (the keys of `tdswitch config`)")
      .def_property_readonly("game", &app::Config::game)
      .def("__getitem__", &config_value, py::arg("key"))
      .def("set", [](app::Config& c, const std::string& key, const py::handle& v) { c.set(key, set_text(key, v), "set"); },
           py::arg("key"), py::arg("value"), "set one key as --set does (ValueError/KeyError naming it)")
      .def("copy", [](const app::Config& c) { return app::Config(c); })
      .def("to_yaml", &app::Config::to_yaml, py::arg("with_docs") = false);
  m.def("make_config", &make_config, py::arg("experiment"), py::arg("set") = py::dict(), py::arg("seed") = py::none(),
        py::arg("episodes") = py::none(), py::arg("config_file") = "");
  m.def("config_keys", [] {
    std::vector<std::string> keys;
    for (const auto& s : app::config_schema()) keys.push_back(s.name);
    return keys;
  });
  m.def("experiment_names", &app::experiment_names);
}

}  // namespace tdswitch::python
