// lvstab propulsion — the pump's cavitation compliance and gain from its inlet pressure.
//
// The cavitation compliance C_b and the dynamic gain m of a turbopump depend on how far the
// inlet is from cavitation, that is on the inlet pressure (or the net positive suction head,
// NPSH). Along the burn the inlet pressure changes: the ullage pressure is regulated, the
// liquid column falls, the axial acceleration grows. The quasi-steady inlet pressure is
// (NASA SP-8055, "Prevention of coupled structure-propulsion instability (POGO)", 1970,
// sec. 2.3; Rubin 1966):
//
//   p_in = p_u + rho a_x (h_T + dz) - dp_loss
//
// p_u: tank ullage pressure (Pa); rho: propellant density; a_x: axial acceleration of the
// vehicle (m/s^2, the scheduled `propulsion.axial_acceleration`); h_T: liquid height above the
// tank outlet; dz: axial distance from the tank outlet down to the pump inlet; dp_loss: the
// steady pressure losses of the suction line (friction and dynamic head). NPSH (m) is
// (p_in - p_v) / (rho g0) with the vapour pressure p_v and g0 = 9.80665 m/s^2. C_b and m are
// then read from tables C_b(p_in), m(p_in) (or of NPSH), interpolated linearly.
// Model file: the pump's `inlet_pressure:` key (docs/propulsion.md).
#pragma once

namespace lvstab::propulsion {

/// Standard gravity, m/s^2 (the NPSH head is referred to it).
inline constexpr double kStandardGravity_m_s2 = 9.80665;

/// What the inlet pressure is made of, at one time.
struct InletPressureInputs {
  double ullage_pressure_pa = 0.0;       ///< p_u
  double density_kg_m3 = 0.0;            ///< rho
  double axial_acceleration_m_s2 = 0.0;  ///< a_x
  double liquid_height_m = 0.0;          ///< h_T
  double outlet_to_pump_height_m = 0.0;  ///< dz
  double line_loss_pa = 0.0;             ///< dp_loss
};

/// p_in = p_u + rho a_x (h_T + dz) - dp_loss, Pa.
[[nodiscard]] double pumpInletPressure(const InletPressureInputs& in);

/// NPSH = (p_in - p_v) / (rho g0), m.
[[nodiscard]] double netPositiveSuctionHead(double inlet_pressure_pa, double vapor_pressure_pa,
                                            double density_kg_m3);

}  // namespace lvstab::propulsion
