#pragma once
// Core: types, errors and parallel loops. Every other module depends on this and nothing else
// below it.
#include "lbdem/core/error.hpp"
#include "lbdem/core/parallel.hpp"
#include "lbdem/core/types.hpp"
#include "lbdem/version.hpp"
