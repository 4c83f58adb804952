#pragma once
// The YAML files of configs/, compiled into the binary (cmake/embed_configs.cmake), so that
// `tdswitch reproduce` finds them wherever the binary is and whatever the working directory.
#include <map>
#include <string>

namespace tdswitch::assembly {

// File name ("td-switch.yaml") -> its text.
const std::map<std::string, std::string>& embedded_configs();

// The text of configs/<name>; ConfigError naming the files there are when it is not one.
const std::string& embedded_config(const std::string& name);

}  // namespace tdswitch::assembly
