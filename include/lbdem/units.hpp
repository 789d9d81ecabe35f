#pragma once
// units: physical <-> lattice conversion, the stability guard and the DEM step from the contact
// time.
#include "lbdem/units/converter.hpp"
#include "lbdem/units/dem_step.hpp"
#include "lbdem/units/guard.hpp"
