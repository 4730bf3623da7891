#include "lvstab/propulsion/inlet_pressure.h"

namespace lvstab::propulsion {

double pumpInletPressure(const InletPressureInputs& in) {
  return in.ullage_pressure_pa +
         in.density_kg_m3 * in.axial_acceleration_m_s2 *
             (in.liquid_height_m + in.outlet_to_pump_height_m) -
         in.line_loss_pa;
}

double netPositiveSuctionHead(double inlet_pressure_pa, double vapor_pressure_pa,
                              double density_kg_m3) {
  return (inlet_pressure_pa - vapor_pressure_pa) / (density_kg_m3 * kStandardGravity_m_s2);
}

}  // namespace lvstab::propulsion
