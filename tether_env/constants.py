"""Default physical constants (SI). Both model basins of the seed paper use these values."""

RHO_WATER = 1000.0  # kg/m^3
GRAVITY = 9.81  # m/s^2
