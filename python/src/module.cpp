// tdswitch._core: the C++ core under the Python package. Errors of the core become the Python
// exceptions docs/python.md lists: an unknown config key a KeyError, a bad value or policy file a
// ValueError, a failed run a RuntimeError, a stopped one a KeyboardInterrupt.
#include "binding.hpp"

#include "experiments/run_output.hpp"
#include "facl/checkpoint.hpp"
#include "facl/interrupted.hpp"
#include "facl/policy_file.hpp"

namespace tdswitch::python {
namespace {

void translate_errors() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const assembly::ConfigError& e) {
      const std::string what = e.what();
      if (what.find("unknown key") != std::string::npos) PyErr_SetString(PyExc_KeyError, e.what());
      else PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const facl::PolicyFileError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const facl::CheckpointError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const facl::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const experiments::RunError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    } catch (const std::out_of_range& e) {
      PyErr_SetString(PyExc_KeyError, e.what());
    } catch (const std::domain_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace
}  // namespace tdswitch::python

PYBIND11_MODULE(_core, m) {
  using namespace tdswitch::python;
  m.doc() = "tdswitch's C++ core (use the package tdswitch, not this module)";
  translate_errors();
  bind_config(m);
  bind_game(m);
  bind_agents(m);
  bind_switches(m);
  bind_runs(m);
}
