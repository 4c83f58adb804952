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

assembly::Config make_config(const std::string& experiment, const py::dict& set, std::optional<std::int64_t> seed,
                             std::optional<std::int64_t> episodes, const std::string& config_file) {
  assembly::ConfigOptions options;
  options.config_file = config_file;
  options.seed = seed;
  options.episodes = episodes;
  assembly::Config config = options.assemble(experiment);  // the defaults, the file, seed and episodes below
  for (const auto& [k, v] : set) {
    const std::string key = py::str(k);
    config.set(key, set_text(key, v), "set");
  }
  if (seed) config.set("seed", std::to_string(*seed), "seed");
  if (episodes) config.set(assembly::episodes_key(experiment), std::to_string(*episodes), "episodes");
  return config;
}

py::object config_value(const assembly::Config& c, const std::string& key) {
  for (const auto& spec : assembly::config_schema()) {
    if (spec.name != key) continue;
    switch (spec.type) {
      case assembly::KeyType::kInt: return py::int_(c.integer(key));
      case assembly::KeyType::kReal: return py::float_(c.real(key));
      case assembly::KeyType::kBool: return py::bool_(c.flag(key));
      case assembly::KeyType::kChoice: return py::str(c.choice(key));
    }
  }
  throw py::key_error("config: unknown key '" + key + "'; tdswitch.config_keys() lists every key");
}

}  // namespace

assembly::ExperimentSettings deploy_settings(const assembly::Config& config) {
  return assembly::experiment_settings(config, assembly::parse_experiment(config.game() + "-deploy"));
}

void bind_config(py::module_& m) {
  py::class_<assembly::Config>(m, "Config", "A run's configuration (the keys of `tdswitch config`)")
      .def_property_readonly("game", &assembly::Config::game)
      .def("__getitem__", &config_value, py::arg("key"))
      .def("set", [](assembly::Config& c, const std::string& key, const py::handle& v) { c.set(key, set_text(key, v), "set"); },
           py::arg("key"), py::arg("value"), "set one key as --set does (ValueError/KeyError naming it)")
      .def("copy", [](const assembly::Config& c) { return assembly::Config(c); })
      .def("to_yaml", &assembly::Config::to_yaml, py::arg("with_docs") = false);
  m.def("make_config", &make_config, py::arg("experiment"), py::arg("set") = py::dict(), py::arg("seed") = py::none(),
        py::arg("episodes") = py::none(), py::arg("config_file") = "");
  m.def("config_keys", [] {
    std::vector<std::string> keys;
    for (const auto& s : assembly::config_schema()) keys.push_back(s.name);
    return keys;
  });
  m.def("experiment_names", &assembly::experiment_names);
}

}  // namespace tdswitch::python
