"""Air density model of the guidance (the paper's power law).

rho(z) = c_h (1 - c_rho z)^c_e with c_h = 1.225 kg/m^3, c_rho = 2.256e-5 1/m, c_e = 4.2559
(paper Sec. 2, citing Yakimenko et al. 2015; this is the ISA troposphere written as a power law).
The truth plant uses the full ISA/US-1976 model instead: the mismatch is intended.
"""
import numpy as np

C_H_KGPM3 = 1.225      # sea-level density, paper Sec. 2 (Yakimenko 2015)
C_RHO_PER_M = 2.256e-5  # paper Sec. 2
C_E = 4.2559            # paper Sec. 2


def density_kgpm3(z_m):
    """Density at altitude z (m), vectorised."""
    return C_H_KGPM3 * (1.0 - C_RHO_PER_M * np.asarray(z_m, dtype=float)) ** C_E


def speed_scale(z_ref_m, z_m):
    """A steady glide's airspeed and sink rate at z over those at z_ref: sqrt(rho(z_ref) / rho(z))
    (the paper's model, Sec. 2: the glide keeps its dynamic pressure). Vectorised."""
    return np.sqrt(density_kgpm3(z_ref_m) / density_kgpm3(z_m))
