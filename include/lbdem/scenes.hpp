#pragma once
// lbdem scenes: complete DEM set-ups built on lbdem::dem, shared by the drivers in examples/ and
// by the tests: the granular column collapse, two-body impacts (Chung & Ooi 2011) and the elastic
// frictionless gas of the energy validation. Their names live in lbdem::dem.
#include "lbdem/scenes/column_collapse.hpp"
#include "lbdem/scenes/elastic_gas.hpp"
#include "lbdem/scenes/two_body_impact.hpp"
