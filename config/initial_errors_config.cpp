// The `initial_errors:` block; see initial_errors_config.hpp.
#include "config/initial_errors_config.hpp"

namespace navmc::app {

engine::InitialErrorSpec parse_initial_errors(const std::optional<Node>& n) {
  engine::InitialErrorSpec s;
  if (!n) return s;
  n->check_keys({"attitude", "velocity", "position"});
  auto one = [&](const char* key, const Dim& d, Eigen::Vector3d& sigma, Eigen::Vector3d& value) {
    const auto k = n->get(key);
    if (!k) return;
    if (k->is_map()) {
      k->check_keys({"sigma", "value"});
      if (auto sg = k->get("sigma")) sigma = sg->vector3(d);
      if (auto v = k->get("value")) value = v->vector3(d, false);
    } else {
      sigma = k->vector3(d);
    }
    if ((sigma.array() < 0).any()) k->fail("a 1-sigma must not be negative");
  };
  one("attitude", dims::angle, s.attitude_sigma, s.attitude_value);
  one("velocity", dims::velocity, s.velocity_sigma, s.velocity_value);
  one("position", dims::length, s.position_sigma, s.position_value);
  return s;
}

}  // namespace navmc::app
