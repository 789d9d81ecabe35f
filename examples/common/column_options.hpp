#pragma once
// Command-line flags of the column-collapse scene, shared by the dry and the submerged drivers so
// that the same flag means the same thing in both.
#include "lbdem/io/cli.hpp"
#include "lbdem/scenes/column_collapse.hpp"

namespace lbdem::examples {

inline void add_column_options(io::CommandLine& cli, dem::ColumnCollapse<double>& c) {
  cli.option("--diameter", c.diameter, "mean grain diameter (m)");
  cli.option("--polydispersity", c.polydispersity, "radii uniform in r (1 +- p)");
  cli.option("--density", c.density, "grain density (kg/m^3)");
  cli.option("--length", c.column_length, "column length L_i (m)");
  cli.option("--aspect", c.aspect_ratio, "aspect ratio A = H_i / L_i");
  cli.option("--tank-length", c.tank_length, "tank length (m)");
  cli.option("--slab-width", c.slab_width, "3D slab width in diameters (periodic)");
  cli.option("--friction", c.friction, "sliding friction during the collapse");
  cli.option("--packing-friction", c.packing_friction,
             "friction during deposition: 0 dense, ~1 loose");
  cli.option("--restitution", c.restitution, "normal restitution");
  cli.option("--stiffness", c.stiffness, "Hooke k_n (N/m; 2D N/m per m); 0: from --overlap");
  cli.option("--overlap", c.overlap, "static overlap/d at the column base that sets k_n");
  cli.option("--gravity", c.gravity, "gravity (m/s^2)");
  cli.option("--rough-base", c.rough_base,
             "a layer of fixed grains of diameter d on the floor (else a flat wall)");
  cli.option("--side-walls", c.side_walls,
             "3D: frictional walls at y = 0 and y = W instead of the periodic slab");
}

}  // namespace lbdem::examples
