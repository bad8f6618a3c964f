#pragma once
// The `law:` node of a scenario file → LawSpec. Keys: type, kappa, kappa_far, gains, c, inner,
// level, robust, P, Q, tau, label. The plant bounds (γ_m, γ_M, φ̄) are filled by the caller.
#include "laws/law_spec.hpp"
#include "scenario/yaml_util.hpp"

namespace hosm::app {

/// Parses one law node for a chain of order r; every error names file, line and key.
[[nodiscard]] LawSpec parse_law(const YamlRef& node, int r);

}  // namespace hosm::app
