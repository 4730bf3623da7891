// A uniform 40 m bar vehicle of n DOFs with the default feed line (the four-engine LOX line of
// tests/data/propulsion): the engine mount at the aft end, the pump 0.4 m forward, the tank
// bottom at 16 m (the liquid lumped there), a 6 t nose mass; Rayleigh damping. The same
// vehicle as bench/pogo_bench.cpp's bar.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "test_support.h"

namespace lvstab::model::testing {

/// The vehicle file text; `ea_n` the bar's EA (N); `extra` appended (e.g. a pogo: section).
inline std::string barVehicleText(long long dofs, double ea_n = 6.0e10,
                                  const std::string& extra = "") {
  const long long elements = dofs - 1;
  const long long e1 = 1;
  const long long e2 = static_cast<long long>(0.4 * static_cast<double>(elements)) - 1;
  const long long e3 = elements - e1 - e2;
  std::string text = fmt::format(
      "structure:\n  bars:\n    mass: lumped\n    stations:\n"
      "      - {{id: engine_mount, position: 0.0, mass_per_length: 2500.0, EA: {0:.17g}, "
      "elements: {1}, mass: 9000.0}}\n"
      "      - {{id: lox_pump, position: 0.4, mass_per_length: 2500.0, EA: {0:.17g}, "
      "elements: {2}, mass: 1800.0}}\n"
      "      - {{id: lox_tank_bottom, position: 16.0, mass_per_length: 2500.0, EA: {0:.17g}, "
      "elements: {3}, mass: 110000.0}}\n"
      "      - {{id: nose, position: 40.0, mass: 6000.0}}\n"
      "  damping: {{rayleigh: {{alpha: 0.0, beta: 1.0e-4}}}}\n",
      ea_n, e1, e2, e3);
  std::ifstream feed(lvstab::testing::testDataPath("propulsion/lox_four_engines.yaml"));
  std::ostringstream buffer;
  buffer << feed.rdbuf();
  const std::string feed_text = buffer.str();
  return text + feed_text.substr(feed_text.find("propulsion:")) + extra;
}

}  // namespace lvstab::model::testing
