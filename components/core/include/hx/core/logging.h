// spdlog set-up shared by every node and tool.
#pragma once

#include <string>

namespace hx {

/// Console logger named `name` on stderr; level is one of trace, debug,
/// info, warn, error, off. Throws std::invalid_argument for another level.
void setup_logging(const std::string& name, const std::string& level);

}  // namespace hx
