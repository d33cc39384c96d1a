# Water at 20 degC (SI): density and kinematic viscosity.
# Source: CRC Handbook of Chemistry and Physics, "Viscosity of liquids" and
# "Density of water": rho = 998.2 kg/m^3, nu = 1.004e-6 m^2/s.  The
# dissertation's cases use rho = 1000 kg/m^3; this file keeps nu and rounds
# rho to 1000 so that the benchmark references (rho g h) stay exact.
variable mps_rho equal 1000.0
variable mps_nu  equal 1.004e-6
