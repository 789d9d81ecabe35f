#pragma once
// Umbrella header: everything lbdem offers. Prefer the module headers in your own code so that a
// scene compiles only what it uses.
#include "lbdem/core.hpp"
