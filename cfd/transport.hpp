#pragma once
// Viscosity and thermal conductivity of air (O2:N2 = 1:3.76 molar), needed by the particle drag
// and heat-transfer laws only (the gas equations are inviscid). T in K; T <= 0 gives NaN.

#include <cstddef>
#include <vector>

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

/// air_transport(T) from a table with 1 K spacing and linear interpolation, for lookups at every
/// parcel and DEM step; outside 150-6000 K it calls the fits. Relative error < 1e-5 (tested; the
/// largest, 6e-6, where the fits switch range at 1000 K), far below the fits' own accuracy.
class AirTransportTable {
 public:
  AirTransportTable();
  AirTransport operator()(double T) const {
    const double position = T - kMinimum;
    if (!(position >= 0.0 && position < kSpan)) return air_transport(T);
    const auto k = static_cast<size_t>(position);
    const double w = position - static_cast<double>(k);
    return {viscosity_[k] + w * (viscosity_[k + 1] - viscosity_[k]),
            conductivity_[k] + w * (conductivity_[k + 1] - conductivity_[k])};
  }

 private:
  static constexpr double kMinimum = 150.0, kSpan = 5850.0;  // [K], 1 K per entry
  std::vector<double> viscosity_, conductivity_;
};

}  // namespace cfd
