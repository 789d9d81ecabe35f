#pragma once
// Umbrella header: everything lbdem offers. Prefer the module headers in your own code so that a
// scene compiles only what it uses.
#include "lbdem/cg.hpp"
#include "lbdem/core.hpp"
#include "lbdem/coupling.hpp"
#include "lbdem/dem.hpp"
#include "lbdem/io.hpp"
#include "lbdem/lattice.hpp"
#include "lbdem/lbm.hpp"
#include "lbdem/scenes.hpp"
#include "lbdem/solver.hpp"
#include "lbdem/units.hpp"
