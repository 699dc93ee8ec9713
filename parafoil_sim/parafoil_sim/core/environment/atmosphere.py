"""Truth atmosphere: ISA / US Standard Atmosphere 1976 troposphere (0-11 km).

T = T0 + L h, p = p0 (T/T0)^(-g0 M / (R* L)), rho = p / (R T). Constants: U.S. Standard
Atmosphere 1976 (NOAA-S/T 76-1562), Table 1 / Sec. 1.2. The guidance deliberately uses the
paper's power law instead (parafoil_guidance.core.atmosphere): the model mismatch is intended.
"""
import math

T0_K = 288.15            # sea-level temperature, US-1976
P0_PA = 101325.0         # sea-level pressure, US-1976
LAPSE_KPM = -0.0065      # troposphere lapse rate, US-1976
G0_MPS2 = 9.80665        # standard gravity, US-1976
R_AIR_JPKGK = 287.05287  # R*/M0 = 8314.32 / 28.9644, US-1976
R_EARTH_M = 6356766.0    # effective Earth radius for geopotential altitude, US-1976
_EXP = -G0_MPS2 / (R_AIR_JPKGK * LAPSE_KPM)  # 5.25588


def temperature_k(h_m):
    return T0_K + LAPSE_KPM * h_m


def pressure_pa(h_m):
    return P0_PA * (temperature_k(h_m) / T0_K) ** _EXP


def geopotential_m(z_m):
    return R_EARTH_M * z_m / (R_EARTH_M + z_m)


def density_kgpm3(z_m):
    """Density at geometric altitude z (m), valid -0.5..11 km (clamped to that range)."""
    h = geopotential_m(min(max(z_m, -500.0), 11000.0))
    t = temperature_k(h)
    return P0_PA * (t / T0_K) ** _EXP / (R_AIR_JPKGK * t)


def speed_of_sound_mps(h_m):
    return math.sqrt(1.4 * R_AIR_JPKGK * temperature_k(h_m))
