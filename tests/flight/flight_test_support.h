// Shared helpers of the flight tests: small model files and direct evaluations.
#pragma once

#include <complex>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "lvstab/flight.h"
#include "lvstab/model/vehicle_file.h"

namespace lvstab::flight::testing {

/// Reads the `flight` section of a model text; throws on problems.
inline FlightModel readText(const std::string& text, const std::string& name = "test.yaml") {
  const std::unique_ptr<io::Document> doc = model::openVehicleText(text, name);
  const std::optional<FlightModel> m = readFlight(doc->root().child("flight"));
  doc->throwIfProblems();
  return *m;
}

/// The message of the InputError thrown by reading `text` ("" when nothing is thrown).
inline std::string readError(const std::string& text, const std::string& name = "bad.yaml") {
  try {
    (void)readText(text, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// A rigid physical vehicle; `extra` is appended inside the flight section (2-space indent).
inline std::string rigidVehicle(const std::string& extra, const std::string& aero = "",
                                const std::string& engine = "") {
  std::string s =
      "flight:\n"
      "  vehicle: {mass: 100000.0, inertia: 4.0e6, cg_station: 20.0}\n"
      "  propulsion:\n"
      "    gimballed_thrust: 1.5e6\n"
      "    gimbal_station: 0.0\n";
  if (!engine.empty()) s += "    engine: " + engine + "\n";
  if (!aero.empty()) s += "  aero: " + aero + "\n";
  s += "  sensors: {attitude: {station: 25.0}, rate: {station: 25.0}}\n"
       "  actuator: {omega: 60.0, damping: 0.7, delay: 0.0}\n";
  if (extra.find("autopilot") == std::string::npos) {
    s += "  autopilot: {k_theta: 1.0, k_theta_dot: 0.3}\n";
  }
  s += extra;
  return s;
}

/// theta(s) per unit delta of the second-order equations, solved directly:
/// (s^2 M + s C + K) X = (b_delta + s^2 b_deltaddot).
inline Eigen::VectorXcd directResponse(const SecondOrderEquations& eq, std::complex<double> s) {
  const Eigen::MatrixXcd Z = (s * s) * eq.mass.cast<std::complex<double>>() +
                             s * eq.damping.cast<std::complex<double>>() +
                             eq.stiffness.cast<std::complex<double>>();
  const Eigen::VectorXcd rhs = eq.b_delta.cast<std::complex<double>>() +
                               (s * s) * eq.b_delta_ddot.cast<std::complex<double>>();
  return Eigen::PartialPivLU<Eigen::MatrixXcd>(Z).solve(rhs);
}

}  // namespace lvstab::flight::testing
