#include "assembly/embedded_configs.hpp"

#include "assembly/config.hpp"

namespace tdswitch::assembly {

const std::string& embedded_config(const std::string& name) {
  const auto& configs = embedded_configs();
  const auto it = configs.find(name);
  if (it != configs.end()) return it->second;
  std::string known;
  for (const auto& [n, text] : configs) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("config: no embedded configs/" + name + " (there are: " + known + ")");
}

}  // namespace tdswitch::assembly
