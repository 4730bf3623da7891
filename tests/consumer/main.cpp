// A consumer of the installed lvstab package: loads a vehicle and prints its POGO verdict.
//   consumer VEHICLE.yaml
#include <iostream>

#include <lvstab/model/pogo_analysis.h>
#include <lvstab/model/vehicle.h>
#include <lvstab/version.h>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer VEHICLE.yaml\n";
    return 2;
  }
  try {
    const lvstab::model::Vehicle vehicle = lvstab::model::loadVehicle(argv[1]);
    const lvstab::pogo::VehicleAnalysis analysis = lvstab::pogo::analyze(vehicle);
    std::cout << "lvstab " << lvstab::kVersion << ": " << vehicle.name << "\n";
    std::cout << "VERDICT: POGO " << (analysis.result.stable ? "STABLE" : "UNSTABLE") << " ("
              << analysis.result.bandRootCount() << " band roots, status "
              << lvstab::pogo::toString(analysis.result.status) << ")\n";
    return 0;
  } catch (const lvstab::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
