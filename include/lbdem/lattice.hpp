#pragma once
// Lattices (velocity sets) D2Q9, D3Q19, D3Q27 and the Lattice concept.
#include "lbdem/lattice/concept.hpp"
#include "lbdem/lattice/d2q9.hpp"
#include "lbdem/lattice/d3q19.hpp"
#include "lbdem/lattice/d3q27.hpp"
