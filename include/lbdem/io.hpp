#pragma once
// io: command-line flags and exit codes, CSV time series, JSON summaries, VTK XML output
// (.vti / .vtp / .pvd) and a reader for the files it writes.
#include "lbdem/io/cli.hpp"
#include "lbdem/io/csv.hpp"
#include "lbdem/io/json.hpp"
#include "lbdem/io/vtk.hpp"
#include "lbdem/io/vtk_reader.hpp"
