#pragma once
// Viscosity and thermal conductivity of air (O2:N2 = 1:3.76 molar), needed by the particle drag
// and heat-transfer laws only (the gas equations are inviscid). T in K; T <= 0 gives NaN.

namespace cfd {

/// Per-species Gordon-McBride fits (NASA CEA, McBride & Gordon, NASA RP-1311, 1996):
/// ln X = A ln T + B/T + C/T^2 + D with X in micropoise (1e-7 Pa s) or microwatt/cm/K
/// (1e-4 W/m/K); ranges 200-1000 K and 1000-5000 K, the nearest one extrapolated outside.
double n2_viscosity(double T);             // [Pa s]
double o2_viscosity(double T);             // [Pa s]
double n2_thermal_conductivity(double T);  // [W/m/K]
double o2_thermal_conductivity(double T);  // [W/m/K]

/// Mixture values by Wilke's rule (Wilke, J. Chem. Phys. 18 (1950) 517), with the viscosity
/// weights Phi_ij reused for the conductivity.
double air_viscosity(double T);             // [Pa s]
double air_thermal_conductivity(double T);  // [W/m/K]

struct AirTransport {
  double viscosity;             // [Pa s]
  double thermal_conductivity;  // [W/m/K]
};

/// Both mixture properties at once: they share ln T and the Wilke weights, so this costs about
/// the same as air_viscosity alone (which computes both). Prefer it when both are needed.
AirTransport air_transport(double T);

}  // namespace cfd
