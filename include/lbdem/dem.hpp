#pragma once
// lbdem::dem — discrete elements: particles (SoA), materials, contact laws, walls, neighbour
// list, velocity-Verlet integrator, guards, contact export and packing generation. The scenes
// built on it (column collapse, two-body impacts, the elastic gas) are in lbdem/scenes.hpp.
#include "lbdem/dem/contact_history.hpp"
#include "lbdem/dem/contact_law.hpp"
#include "lbdem/dem/contact_view.hpp"
#include "lbdem/dem/domain.hpp"
#include "lbdem/dem/guards.hpp"
#include "lbdem/dem/integrator.hpp"
#include "lbdem/dem/lammps_laws.hpp"
#include "lbdem/dem/material.hpp"
#include "lbdem/dem/model.hpp"
#include "lbdem/dem/neighbor_list.hpp"
#include "lbdem/dem/packing.hpp"
#include "lbdem/dem/pair_table.hpp"
#include "lbdem/dem/particles.hpp"
#include "lbdem/dem/soa_array.hpp"
#include "lbdem/dem/step_limits.hpp"
#include "lbdem/dem/system.hpp"
#include "lbdem/dem/time_step.hpp"
#include "lbdem/dem/vector_ops.hpp"
#include "lbdem/dem/wall.hpp"
