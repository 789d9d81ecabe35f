#pragma once
// Umbrella header of the solver module: the model struct and Solver<Model>.
#include "lbdem/solver/model.hpp"
#include "lbdem/solver/solver.hpp"
