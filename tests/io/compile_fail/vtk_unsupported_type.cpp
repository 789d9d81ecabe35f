// Must NOT compile: VTK arrays are written from the listed element types only (VtkScalar).
#include "lbdem/io/vtk.hpp"

int main() {
  const bool flags[8] = {};
  lbdem::io::ImageData img(lbdem::io::Centering::point, {2, 2, 2});
  img.scalar("flags", flags);
}
